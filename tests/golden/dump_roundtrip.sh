# check --dump=resolved writes a netlist that parses back and compiles to the same model, for
# every netlist in the tree that check accepts (netlists/, examples/, tests/, the bad ones of
# tests/errors included where check passes them). For each: the dump is accepted with no more
# warnings than the source; export --format json of both has the same sizes, the same state,
# input and output names, and A, B, C, D equal to 1e-15 of each matrix's largest entry (exact
# but for a wheel written in a frame of its own, whose ports go into that frame and back: one
# rounding of a position, 1.1e-16 on tests/golden/data/rwa_rotated.pn); the dump of the dump is
# the dump (comments aside). A file of modules and params only dumps as empty, saying so.
# Analysis blocks that the dump keeps give the same CSV, byte for byte; those that vary or set
# a param are named in a comment. A param of the source is not one of the dump: --param on it
# is refused, not ignored. A pointing block of a netlist with uncertain params is left out too
# (it runs over their ranges). tests/golden/data/dump_everything.pn holds every construct at once.
. tests/golden/lib_model.sh
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
fail() { echo "dump_roundtrip: $*"; exit 1; }
case $PORTNET in /*) P=$PORTNET ;; *) P=$(pwd)/$PORTNET ;; esac
root=$(pwd)
n=0
empty=0
for f in $(find netlists examples tests -name '*.pn' | LC_ALL=C sort); do
	"$P" check "$f" > "$dir/inventory" 2> "$dir/warn0" || continue
	n=$((n + 1))
	"$P" check --dump=resolved "$f" -o "$dir/a.pn" 2> /dev/null || fail "$f: the dump failed"
	if grep -q ": 0 elements, " "$dir/inventory" && ! grep -q "^block " "$dir/inventory"; then
		grep -q "^# the file declares no element and no block: its resolved netlist is empty$" "$dir/a.pn" ||
			fail "$f: an empty dump must say so: $(cat "$dir/a.pn")"
		empty=$((empty + 1))
		continue
	fi
	"$P" check "$dir/a.pn" > /dev/null 2> "$dir/warn1" || fail "$f: its dump is refused: $(head -5 "$dir/warn1")"
	[ "$(grep -c ': warning: ' "$dir/warn1")" -le "$(grep -c ': warning: ' "$dir/warn0")" ] ||
		fail "$f: its dump warns more than the source: $(cat "$dir/warn1")"
	"$P" check --dump=resolved "$dir/a.pn" -o "$dir/b.pn" 2> /dev/null || fail "$f: the dump of the dump failed"
	grep -v '^#' "$dir/a.pn" > "$dir/a.body" && grep -v '^#' "$dir/b.pn" > "$dir/b.body"
	cmp -s "$dir/a.body" "$dir/b.body" || fail "$f: the dump of the dump differs: $(diff "$dir/a.body" "$dir/b.body" | head -6)"
	if ! "$P" export "$f" --nominal --format json -o "$dir/a.json" 2> /dev/null; then
		"$P" export "$dir/a.pn" --format json -o "$dir/b.json" 2> /dev/null && fail "$f: export fails, and passes on its dump"
		continue
	fi
	"$P" export "$dir/a.pn" --format json -o "$dir/b.json" 2> "$dir/err" || fail "$f: export of its dump: $(head -3 "$dir/err")"
	models_equal "$dir/a.json" "$dir/b.json" 1e-15 > "$dir/diff" || fail "$f: the dump's model differs: $(cat "$dir/diff")"
	names() { grep '"[A-Za-z]*Name"\|"inputs"\|"outputs"\|"n[xuy]"' "$1"; }
	[ "$(names "$dir/a.json")" = "$(names "$dir/b.json")" ] || fail "$f: the dump's names differ"
	for a in $(sed -n 's/^analysis [a-z]* \([A-Za-z_0-9]*\) {$/\1/p' "$dir/a.pn"); do
		if ! ( cd "$dir" && "$P" run "$root/$f" --analysis "$a" -o "$dir/run_a.csv" ) > /dev/null 2>&1; then
			( cd "$dir" && "$P" run a.pn --analysis "$a" -o "$dir/run_b.csv" ) > /dev/null 2>&1 &&
				fail "$f: analysis $a fails on the source and runs on its dump"
			continue
		fi
		( cd "$dir" && "$P" run a.pn --analysis "$a" -o "$dir/run_b.csv" ) > /dev/null 2>&1 || fail "$f: analysis $a fails on its dump"
		cmp -s "$dir/run_a.csv" "$dir/run_b.csv" || fail "$f: analysis $a differs on the dump"
		kept=$((kept + 1))
	done
done
[ "$n" -ge 100 ] && [ "$empty" -ge 4 ] || fail "only $n netlists ($empty empty) were dumped"
[ "${kept:-0}" -ge 4 ] || fail "only ${kept:-0} analysis blocks were run on a dump"
# The one with everything: what the dump must show.
"$P" check --dump=resolved tests/golden/data/dump_everything.pn -o "$dir/e.pn" || fail "dump_everything"
for line in 'module resolved_1_p_1_() {   # instance p[1]' 'instance p[2] = resolved_2_p_2_();' \
	'frame wheel_spin_axes {' '  frame = wheel_spin_axes;' 'clamp foot = stand.C;' 'motor Tm: wheel on plate;' \
	'output stand_load = b.foot.wrench;' 'wire mix.out -> b.wheel_unit.Tm;' 'wire ctl.u[3] -> roll.in;' \
	'wire hub.O.acc[4:6] -> rate.in;' "# tf 'roll', as its state space" "# rpe_filter 'win', as its state space" 'sum mix {' 'gain g2 {' \
	'pd ctl {' 'integrator rate { channels = 3; }' '  output = "hub \"odd\".csv";' '  show = peak(channel(1, 2));' \
	'  golden_every = 2;' "# analysis campbell wheel_modes varies 'Omega': the numbers above hold one value of it; run it on the source netlist" \
	'#   Omega = 30 Hz (varying: its nominal value)' '#   k_stand = 200000 N/m (uncertain: its nominal value)'; do
	grep -qxF "$line" "$dir/e.pn" || fail "the dump of dump_everything.pn has no line '$line'"
done
[ "$(grep -c '^connect p\[[12]\].frame_body.root -- hub.O;$' "$dir/e.pn")" = 2 ] && [ "$(grep -c '^  port O = ' "$dir/e.pn")" = 1 ] ||
	fail "the shared port hub.O is written once, with its two connections"
"$P" modes "$dir/e.pn" --param Omega=40 > /dev/null 2> "$dir/err"
[ $? -ne 0 ] && grep -q "Omega" "$dir/err" || fail "--param Omega on the dump must be refused: $(cat "$dir/err")"
exit 0
