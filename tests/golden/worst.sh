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
"$PORTNET" worst $msd --from F --to acc --freq 0.5:10:24 --channel 1,1 -o "$dir/msd.csv" 2> "$dir/err" || fail "worst msd: $(cat "$dir/err")"
[ "$(head -1 "$dir/msd.csv")" = "freq_hz,nominal,lower,upper,k,c,m1" ] || fail "header: $(head -1 "$dir/msd.csv")"
[ "$(wc -l < "$dir/msd.csv")" -ge 25 ] || fail "expected 24 rows and the refined peaks"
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
u=netlists/rwa_isolator_uncertain.pn
"$PORTNET" worst $u --from d --to F --freq 5:500:12 -o "$dir/rwa.csv" 2> "$dir/err" || fail "worst rwa: $(cat "$dir/err")"
[ "$(head -1 "$dir/rwa.csv")" = "freq_hz,nominal,lower,upper,Omega,k_iso,c_iso,k_bearing,c_bearing,m_wheel,Jr_wheel" ] ||
	fail "header: $(head -1 "$dir/rwa.csv")"
back "$dir/rwa.csv" $u d F "--sigma" 2 "rad/s N/m N*s/m N/m N*s/m kg kg*m^2" || fail "rwa: lower not given back"
# --nominal: nothing uncertain is left, and the bounds are the nominal gain.
"$PORTNET" worst $u --from d --to F --freq 5:500:3 --nominal > "$dir/nom.csv" || fail "worst --nominal"
[ "$(head -1 "$dir/nom.csv")" = "freq_hz,nominal,lower,upper" ] || fail "--nominal header: $(head -1 "$dir/nom.csv")"
awk -F, 'NR > 1 && !($2 == $3 && $3 == $4) { bad = 1 } END { exit bad }' "$dir/nom.csv" || fail "--nominal: bounds differ"
exit 0
