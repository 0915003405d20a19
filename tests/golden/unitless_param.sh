# A param declared without a unit (tests/golden/data/msd_unitless.pn: c = c0, a damping) takes
# a value with a unit from the command line, never a bare number (the refusals are in
# tests/errors/*bare_number*); the values portnet writes out itself for such a param must reach
# it with their unit: a --vary step, an analysis block's set and vary, emit-c's samples. Each
# checked against the closed form of the mass-spring-damper (m = 2 kg, k = 800 N/m):
# zeta = c / 80, peak of |acc.x / F.Fx| = 1 / (2 m zeta sqrt(1 - zeta^2)), within 1e-9.
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
fail() { echo "unitless_param: $*"; exit 1; }
net=$(pwd)/tests/golden/data/msd_unitless.pn
portnet=$(cd "$(dirname "$PORTNET")" && pwd)/$(basename "$PORTNET")
peaks() {   # CSV [c,]peak_freq_hz,peak_gain with c in N*s/m (or fixed c $2): each gain its closed form
	awk -F, -v c_fixed="$2" 'function abs(x) { return x < 0 ? -x : x }
	NR == 1 { next }
	{ c = c_fixed != "" ? c_fixed : $1; g = $NF; z = c / 80; want = 1 / (4 * z * sqrt(1 - z * z))
	  if (abs(g - want) > 1e-9 * want) { print "row " NR ": " $0 ", expected gain " want; bad = 1 }; rows++ }
	END { if (!rows) { print "no rows"; bad = 1 }; exit bad }' "$1"
}
(cd "$dir" && "$portnet" run "$net" > /dev/null) || fail "run failed"
peaks "$dir/set_c.csv" 0.8 || fail "set c = 0.8 N*s/m"
[ "$(wc -l < "$dir/vary_c.csv")" -eq 5 ] || fail "vary c: $(cat "$dir/vary_c.csv")"
peaks "$dir/vary_c.csv" || fail "vary c"
# modes --vary: the x mode (3.18 Hz) has damping c / 80 at every step.
"$PORTNET" modes "$net" --vary 'c=0.2N*s/m:0.2N*s/m:0.6N*s/m' --format csv > "$dir/modes.csv" || fail "modes --vary c"
awk -F, 'function abs(x) { return x < 0 ? -x : x }
	NR > 1 && abs($3 - 3.1831) < 1e-3 { want = $1 / 80; n++
	  if (abs($4 - want) > 1e-9 * want) { print "row " NR ": " $0 ", expected damping " want; bad = 1 } }
	END { if (n != 3) { print n " x modes, expected 3"; bad = 1 }; exit bad }' "$dir/modes.csv" || fail "modes --vary c"
# The command line: with its unit, 0, and a dimensionless param's bare number are accepted.
"$PORTNET" check "$net" --param 'c=0.8N*s/m' --param scale=2 > "$dir/check" || fail "check --param c=0.8N*s/m"
grep -qx "param  c = 0.8 kg/s" "$dir/check" || fail "check prints c in its SI unit: $(grep 'param  c' "$dir/check")"
grep -qx "param  scale = 2" "$dir/check" || fail "a dimensionless param: $(grep 'param  scale' "$dir/check")"
"$PORTNET" check "$net" --param c=0 > /dev/null || fail "--param c=0 (zero in every unit) must be accepted"
"$PORTNET" check netlists/rwa.pn --param Omega=40 | grep -qx "param  Omega = 40 Hz" ||
	fail "a bare number for a param declared with a unit is in that unit"
# emit-c samples c to check that it enters affinely.
"$PORTNET" emit-c "$net" -o "$dir/msd" --runtime-param c > /dev/null || fail "emit-c --runtime-param c"
grep -q "c (kg/s): netlist value 0.4" "$dir/msd.h" || fail "emit-c header: $(grep -n ' c ' "$dir/msd.h")"
exit 0
