# Mode tables of a model rotated as a whole compare equal (portnet compare and portnet test):
# the spacecraft with its RWA (netlists/rwa_on_spacecraft.pn, both top-level instances turned
# by one rotation about the origin, the RWA still mated on the turned sc.O) and the pyramid
# (netlists/pyramid.pn: the hub's body in a turned frame, each RWA's rotation stacked with the
# same one), at rest and at speed, where the pyramid's rigid-body lines are 4 and 6; the shapes
# agree (moving modes, the spacecraft: line for line). Against that, turning the RWA alone on the
# spacecraft is another model, and compare says so. Tolerance: compare's defaults, rtol 1e-9.
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
fail() { echo "rotated_model: $*"; exit 1; }
P=$PORTNET
R='rot((1, 2, 3), 50 deg)'
abs='s#include "\(.*\)"#include "'$PWD'/netlists/\1"#'
sed "s/^instance sc = spacecraft();/instance sc = spacecraft() rotate $R;/; s/^instance rw = rwa(Omega) mate/instance rw = rwa(Omega) rotate $R mate/; $abs" \
	netlists/rwa_on_spacecraft.pn > "$dir/sc.pn"
[ "$(grep -c "rotate $R" "$dir/sc.pn")" = 2 ] || fail "the turned spacecraft was not written"
sed "s/^body sc {/frame turned { rotation = $R; }\nbody sc {\n  frame = turned;/; s/rotate rot(z, azimuth) \* rot(y, tilt)/& rotate $R/; $abs" \
	netlists/pyramid.pn > "$dir/pyramid.pn"
[ "$(grep -c "turned\|rotate $R" "$dir/pyramid.pn")" = 3 ] || fail "the turned pyramid was not written"
same() {   # same NAME SOURCE TURNED [ARGS]: the two mode tables compare equal
	name=$1 a=$2 b=$3
	shift 3
	$P modes "$a" --format csv "$@" > "$dir/$name.a.csv" && $P modes "$b" --format csv "$@" > "$dir/$name.b.csv" || fail "$name: modes failed"
	$P compare "$dir/$name.a.csv" "$dir/$name.b.csv" > "$dir/$name.out" 2>&1 || fail "$name: the turned model's modes differ: $(cat "$dir/$name.out")"
}
same sc netlists/rwa_on_spacecraft.pn "$dir/sc.pn"
grep -q "0 cells of 30 numbers differ" "$dir/sc.out" || fail "sc: 15 modes: $(cat "$dir/sc.out")"
[ "$(cut -d, -f6 "$dir/sc.a.csv")" = "$(cut -d, -f6 "$dir/sc.b.csv")" ] || fail "sc: the shapes differ line for line"
same sc_rest netlists/rwa_on_spacecraft.pn "$dir/sc.pn" --param Omega=0
same pyramid netlists/pyramid.pn "$dir/pyramid.pn"
grep -q "0 cells of 40 numbers differ" "$dir/pyramid.out" && grep -q "left out: 8 here, 8 in" "$dir/pyramid.out" ||
	fail "pyramid at rest: $(cat "$dir/pyramid.out")"
same pyramid_30 netlists/pyramid.pn "$dir/pyramid.pn" --param Omega=30
grep -q "0 cells of 42 numbers differ" "$dir/pyramid_30.out" && grep -q "left out: 4 here, 6 in" "$dir/pyramid_30.out" ||
	fail "pyramid at 30 Hz: the rigid-body lines must differ (4 and 6) and the rest agree: $(cat "$dir/pyramid_30.out")"
# portnet test: the turned spacecraft against the golden of the source
mkdir "$dir/golden" && cp "$dir/sc.a.csv" "$dir/golden/sc.modes.csv"
$P test "$dir/sc.pn" --only modes --golden "$dir/golden" > "$dir/test" 2>&1 &&
	grep -q "^PASS .*sc.pn modes: 30 numbers as modes agree (rtol 1e-09, atol 0)" "$dir/test" || fail "portnet test of the turned spacecraft: $(cat "$dir/test")"
# the RWA alone turned on the same spacecraft is another model
sed "s/^instance rw = rwa(Omega) mate/instance rw = rwa(Omega) rotate $R mate/; $abs" netlists/rwa_on_spacecraft.pn > "$dir/rw_only.pn"
$P modes "$dir/rw_only.pn" --format csv > "$dir/rw_only.csv" || fail "modes of rw_only"
$P compare "$dir/sc.a.csv" "$dir/rw_only.csv" > "$dir/out" 2>&1 && fail "turning the RWA alone must change the modes: $(cat "$dir/out")"
exit 0
