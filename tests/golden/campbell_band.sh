# Campbell with --band on a model big enough for the band path (cli_campbell.c: from
# PN_MODES_ARNOLDI_MIN = 800 states the modes of the band by shift-invert Arnoldi, tracked in a
# workspace for at most 256 modes): a clamped chain of 68 bodies and 67 springs (804 states,
# bench/gen_netlists.sh --chain's, x and y alike: every bending frequency double) whose tip
# mass (tipmass) is swept. Against dgeev on the whole model (`modes --vary --format csv`, every mode):
# at each value the same number of modes in 5 .. 6 Hz and the same frequencies (rtol 1e-9) and
# dampings (rtol 1e-6, atol 1e-12); along the sweep each line falls (a heavier tip lowers every
# frequency), so no track jumps to another mode.
dir=$(mktemp -d) || exit 1
[ -n "$KEEP" ] || trap 'rm -rf "$dir"' EXIT
fail() { echo "campbell_band: $*"; exit 1; }
K=67
awk -v K=$K 'BEGIN {
	print "param tipmass = 1 kg;"
	for (i = 0; i <= K; i++)
		printf "body b%d { mass = %s; inertia = diag(0.01, 0.01, 0.02) kg*m^2; com = (0, 0, %d) m; port P = com; port C = com; }\n", i, i == K ? "tipmass" : "1 kg", i
	for (i = 1; i <= K; i++) {
		printf "spring s%d { stiffness = diag(1e5 N/m, 1e5 N/m, 2e5 N/m, 1e3 N*m/rad, 1e3 N*m/rad, 2e3 N*m/rad); damping = diag(1 N*s/m, 1 N*s/m, 1 N*s/m, 0.01 N*m*s/rad, 0.01 N*m*s/rad, 0.01 N*m*s/rad); at = (0, 0, %d.5) m; port P = (0, 0, %d) m; port C = (0, 0, %d) m; }\n", i, i - 1, i - 1, i
		printf "connect b%d.C -- s%d.P;\nconnect s%d.C -- b%d.P;\n", i - 1, i, i, i
	}
	print "clamp b0.P;"
	printf "output tip = b%d.C.acc;\n", K
}' > "$dir/chain.pn"
"$PORTNET" campbell "$dir/chain.pn" --vary tipmass=1kg:0.5kg:2kg --band 5:6 -o "$dir/band.csv" 2> "$dir/err" ||
	fail "campbell failed: $(cat "$dir/err")"
"$PORTNET" modes "$dir/chain.pn" --vary tipmass=1kg:0.5kg:2kg --format csv -o "$dir/all.csv" 2> "$dir/err" ||
	fail "modes failed: $(cat "$dir/err")"
head -1 "$dir/all.csv" | grep -q "freq_hz" || fail "modes --format csv has no freq_hz column: $(head -1 "$dir/all.csv")"
awk -F, -v lo=5 -v hi=6 '
	NR == FNR {   # modes: the columns by name, the band kept
		if (FNR == 1) { for (i = 1; i <= NF; i++) col[$i] = i; next }
		fr = $col["freq_hz"]; if (fr < lo || fr > hi) next
		k = $1; n[k]++; F[k, n[k]] = fr; Z[k, n[k]] = $col["damping"]; next
	}
	FNR == 1 { next }
	{   # campbell: m, mode_id, freq_hz, damping, whirl
		k = $1; c[k]++; G[k, c[k]] = $3; z[k, c[k]] = $4
		if (($2 in last) && $3 > last[$2] * (1 + 1e-12)) { print "line " $2 " rises at m = " k; bad = 1 }
		last[$2] = $3
	}
	END {
		steps = 0
		for (k in n) {
			steps++
			if (c[k] != n[k]) { print "m = " k ": " c[k] " modes in the band, dgeev has " n[k]; bad = 1; continue }
			# the same multiset: sort both
			for (i = 1; i <= n[k]; i++) { a[i] = F[k, i]; b[i] = G[k, i]; za[i] = Z[k, i]; zb[i] = z[k, i] }
			for (i = 1; i <= n[k]; i++) for (j = i + 1; j <= n[k]; j++) {
				if (a[j] < a[i]) { t = a[i]; a[i] = a[j]; a[j] = t; t = za[i]; za[i] = za[j]; za[j] = t }
				if (b[j] < b[i]) { t = b[i]; b[i] = b[j]; b[j] = t; t = zb[i]; zb[i] = zb[j]; zb[j] = t }
			}
			for (i = 1; i <= n[k]; i++) {
				if ((a[i] - b[i]) ^ 2 > (1e-9 * a[i]) ^ 2) { print "m = " k ": frequency " b[i] " against dgeev " a[i]; bad = 1 }
				d = za[i] - zb[i]; if (d * d > (1e-6 * za[i] + 1e-12) ^ 2) { print "m = " k ": damping " zb[i] " against " za[i]; bad = 1 }
			}
		}
		if (steps != 3) { print steps " values of m, 3 expected"; bad = 1 }
		exit bad
	}' "$dir/all.csv" "$dir/band.csv" || fail "the band path differs from dgeev"
[ "$(tail -n +2 "$dir/band.csv" | wc -l)" -ge 6 ] || fail "too few rows: $(cat "$dir/band.csv")"
exit 0
