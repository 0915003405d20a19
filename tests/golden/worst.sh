# portnet worst (docs/ROBUST.md): the CSV contract, the bounds against a closed form (lower never
# above it, the certified upper never below it, lower <= upper), and the lower bound given back
# by compiling the netlist at the params it prints.
# 1. tests/unit/data/lfr_msd.pn, channel x -> x: |acc.x / F.Fx| = w^2 / |k - m w^2 + j c w| with
#    k in [640, 960] N/m, c in [0.2, 1] N*s/m, m in [1.8, 2.2] kg. Its maximum over the box at a
#    given w is w / c_lo where k = m w^2 is reachable (w^2 in [640/2.2, 960/1.8]), else at the
#    vertex (c_lo, and k_lo m_hi below the band, k_hi m_lo above). lower is attained, so never
#    above it (to 1e-9: the CSV has 13 digits, the frequency too); the search finds it to 1e-6 at
#    the resonances and to 1e-10 at the vertices.
# 2. Every row of lfr_msd (channel) and of rwa_isolator_uncertain.pn (sigma-max of d -> F, seven
#    params, Omega varying) compiled with the printed params: sweep gives lower back (1e-9).
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
fail() { echo "worst: $*"; exit 1; }
msd=tests/unit/data/lfr_msd.pn
"$PORTNET" worst $msd --from F --to acc --freq 0.5:10:24 --channel 1,1 -o "$dir/grid.csv" 2> "$dir/err" || fail "worst msd: $(cat "$dir/err")"
[ "$(wc -l < "$dir/grid.csv")" -eq 25 ] || fail "expected exactly the 24 grid rows without --refine"
"$PORTNET" worst $msd --from F --to acc --freq 0.5:10:24 --channel 1,1 --refine -o "$dir/msd.csv" 2> "$dir/err" ||
	fail "worst msd --refine: $(cat "$dir/err")"
[ "$(head -1 "$dir/msd.csv")" = "freq_hz,nominal,lower,upper,k,c,m1" ] || fail "header: $(head -1 "$dir/msd.csv")"
[ "$(wc -l < "$dir/msd.csv")" -ge 26 ] || fail "expected 24 rows and the refined ones"
# --refine keeps every grid row and adds rows in frequency order, never twice the same frequency
awk -F, 'NR == FNR { if (FNR > 1) grid[$1] = 1; next } FNR > 2 && !($1 > prev) { bad = 1 } FNR > 1 { prev = $1; delete grid[$1] }
	END { for (f in grid) bad = 1; exit bad }' "$dir/grid.csv" "$dir/msd.csv" || fail "--refine: rows not the grid's plus sorted extras"
# The band summary: the worst gain over 0.5 .. 10 Hz, the closed form maximised over w on a fine
# grid (1e-7 Hz steps over 3.5 .. 3.8 Hz, where the k_hi m_lo vertex peaks just past m w^2 = k):
# found between the grid's frequencies to 1e-7, never above it by more than 1e-9.
grep -q "^portnet: worst: band 0.5 .. 10 Hz: worst gain attained" "$dir/err" || fail "no band summary: $(cat "$dir/err")"
sed -n 's/.*worst gain attained \([^ ]*\) at \([^ ]*\) Hz.*/\1 \2/p' "$dir/err" | awk '
	function g(w, k, c, m) { return w * w / sqrt((k - m * w * w)^2 + (c * w)^2) }
	function worst(w,  w2) { w2 = w * w
		if (w2 >= 640 / 2.2 && w2 <= 960 / 1.8) return w / 0.2
		return w2 < 640 / 2.2 ? g(w, 640, 0.2, 2.2) : g(w, 960, 0.2, 1.8) }
	{ best = 0; for (f = 3.5; f <= 3.8; f += 1e-7) { v = worst(2 * 3.141592653589793 * f); if (v > best) { best = v; at = f } }
	  if ($1 > best * (1 + 1e-9) || $1 < best * (1 - 1e-7)) { printf "band worst %s against %.10g at %.7f Hz\n", $1, best, at; exit 1 }
	  if ($2 < at * (1 - 1e-4) || $2 > at * (1 + 1e-4)) { print "band worst at " $2 " Hz, the maximum at " at; exit 1 } }' ||
	fail "band summary against the closed form"
grep -q "certified upper bound at each of the [0-9]* rows' frequencies.*proven at those frequencies only" "$dir/err" ||
	fail "the summary does not say what the upper bound covers: $(cat "$dir/err")"
awk -F, 'function abs(x) { return x < 0 ? -x : x }
	function g(w, k, c, m) { return w * w / sqrt((k - m * w * w)^2 + (c * w)^2) }
	NR == 1 { next }
	{ w = 2 * 3.141592653589793 * $1; w2 = w * w
	  if (w2 >= 640 / 2.2 && w2 <= 960 / 1.8) { exact = w / 0.2; tol = 1e-6 }
	  else { exact = w2 < 640 / 2.2 ? g(w, 640, 0.2, 2.2) : g(w, 960, 0.2, 1.8); tol = 1e-10 }
	  if ($3 > exact * (1 + 1e-9)) { print "row " NR ": lower " $3 " above the maximum " exact; bad = 1 }
	  if ($3 < exact * (1 - tol)) { print "row " NR ": lower " $3 " below the maximum " exact " by more than " tol; bad = 1 }
	  if ($3 < $2 * (1 - 1e-12)) { print "row " NR ": lower below nominal"; bad = 1 }
	  if ($4 != "inf" && $3 > $4 * (1 + 1e-12)) { print "row " NR ": lower " $3 " above the certified upper " $4; bad = 1 }
	  if ($4 != "inf" && $4 < exact * (1 - 1e-9)) { print "row " NR ": upper " $4 " below the maximum " exact; bad = 1 } }
	END { exit bad }' "$dir/msd.csv" || fail "msd against the closed form"
# Recompile at each printed point (the first column of a 2-point sweep is exactly the start).
back() {   # $1 csv, $2 netlist, $3 from, $4 to, $5 sweep option, $6 awk column, $7 units (one per param)
	tail -n +2 "$1" | while IFS=, read -r f nom low up rest; do
		set -- "$@"
		args=""; i=1
		for v in $(echo "$rest" | tr ',' ' '); do
			name=$(head -1 "$1" | cut -d, -f$((4 + i)))
			unit=$(echo "$7" | cut -d' ' -f$i)
			args="$args --param $name=$v$unit"; i=$((i + 1))
		done
		got=$("$PORTNET" sweep "$2" --from "$3" --to "$4" --freq "$f:$f:1" $5 $args 2>/dev/null | awk -F, -v c="$6" 'NR == 2 {print $c}')
		[ -n "$got" ] || { echo "sweep failed at $f Hz: $args"; exit 1; }
		awk -v a="$got" -v b="$low" -v f="$f" 'BEGIN { d = a - b; if (d < 0) d = -d; if (d > 1e-9 * b) { print f " Hz: sweep gives " a ", worst printed " b; exit 1 } }' || exit 1
	done
}
back "$dir/msd.csv" $msd F acc "--channel 1,1" 4 "N/m N*s/m kg" || fail "msd: lower not given back"
# 3. One uncertain param, k in [640, 960] (c = 0.2, m = 2 fixed): one real block and the
#    performance block, where the D-G bound is exact (Fan, Tits & Doyle). Inside the resonance
#    band the worst k is interior (k = m w^2): the optimal scaling has d -> 0 at fixed g, which the
#    check proves under the congruence that equilibrates the LMI (runtime/mu.c). Every row's upper
#    is certified and within 1e-5 of the closed form w^2 / |k* - m w^2 + j c w|.
"$PORTNET" worst $msd --from F --to acc --freq 2:5:16 --channel 1,1 --param c=0.2 --param m1=2 -o "$dir/k.csv" 2> "$dir/err" ||
	fail "worst k alone: $(cat "$dir/err")"
awk -F, 'NR == 1 { next }
	{ w = 2 * 3.141592653589793 * $1; w2 = w * w; k = 2 * w2; if (k < 640) k = 640; if (k > 960) k = 960
	  exact = w2 / sqrt((k - 2 * w2)^2 + (0.2 * w)^2)
	  if ($4 == "inf" || $4 > exact * (1 + 1e-5) || $4 < exact * (1 - 1e-9)) { print "row " NR ": upper " $4 " against " exact; bad = 1 }
	  if ($3 > exact * (1 + 1e-9) || $3 < exact * (1 - 1e-9)) { print "row " NR ": lower " $3 " against " exact; bad = 1 } }
	END { exit bad }' "$dir/k.csv" || fail "k alone: the bounds against the closed form"
u=netlists/rwa_isolator_uncertain.pn
"$PORTNET" worst $u --from d --to F --freq 5:500:12 -o "$dir/rwa.csv" 2> "$dir/err" || fail "worst rwa: $(cat "$dir/err")"
[ "$(head -1 "$dir/rwa.csv")" = "freq_hz,nominal,lower,upper,Omega,k_iso,c_iso,k_bearing,c_bearing,m_wheel,Jr_wheel" ] ||
	fail "header: $(head -1 "$dir/rwa.csv")"
back "$dir/rwa.csv" $u d F "--sigma" 2 "rad/s N/m N*s/m N/m N*s/m kg kg*m^2" || fail "rwa: lower not given back"
# --nominal: nothing uncertain is left, and the bounds are the nominal gain.
"$PORTNET" worst $u --from d --to F --freq 5:500:3 --nominal > "$dir/nom.csv" 2> /dev/null || fail "worst --nominal"
[ "$(head -1 "$dir/nom.csv")" = "freq_hz,nominal,lower,upper" ] || fail "--nominal header: $(head -1 "$dir/nom.csv")"
awk -F, 'NR > 1 && !($2 == $3 && $3 == $4) { bad = 1 } END { exit bad }' "$dir/nom.csv" || fail "--nominal: bounds differ"
exit 0
