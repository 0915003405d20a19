# Uncertain params (docs/LANGUAGE.md, Uncertain parameters): check prints each range, the
# uncertain netlists give the nominal netlists' model at their nominal values, a one-model
# command warns once (and only once, --vary resolving again and again), --nominal silences
# it, --param fixes one param and --nominal all.
GOLDEN_UPDATE=$1
. tests/golden/lib.sh
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
fail() { echo "uncertain_params: $*"; exit 1; }
golden_exact uncertain_check "$PORTNET" check netlists/rwa_isolator_on_spacecraft_uncertain.pn --param m_hub=5000 || exit 1
u=netlists/rwa_isolator_on_spacecraft_uncertain.pn
# The same model at the nominal values as the paper's netlist (the modules are re-written
# with parameters; the bearing's torsion is k * (3.7e4 / 7.861e6), equal to 1e-12).
"$PORTNET" sweep $u --from d --to acc --freq 1:1000:40 --nominal > "$dir/u.csv" 2> "$dir/u.err" || fail "sweep --nominal"
[ -s "$dir/u.err" ] && fail "--nominal still warns: $(cat "$dir/u.err")"
"$PORTNET" sweep netlists/rwa_isolator_on_spacecraft.pn --from d --to acc --freq 1:1000:40 > "$dir/n.csv" || fail "sweep"
"$PORTNET" compare "$dir/u.csv" "$dir/n.csv" --rtol 1e-12 > /dev/null 2>&1 || fail "the uncertain netlist's nominal model differs"
# One warning per run, naming the params, even over five --vary steps.
"$PORTNET" modes netlists/rwa_isolator_uncertain.pn --vary Omega=10:10:50 --format csv > /dev/null 2> "$dir/w.err" || fail "modes --vary"
[ "$(grep -c 'warning: 7 uncertain params (Omega, k_iso, c_iso, k_bearing, ...) taken at their nominal values' "$dir/w.err")" -eq 1 ] ||
	fail "expected one warning: $(cat "$dir/w.err")"
[ "$(wc -l < "$dir/w.err")" -eq 1 ] || fail "more than the warning on stderr: $(cat "$dir/w.err")"
# --param fixes the params it names: with all seven fixed, no warning.
"$PORTNET" modes netlists/rwa_isolator_uncertain.pn --param Omega=20 --param k_iso=1e5 --param c_iso=500 \
	--param k_bearing=7e6 --param c_bearing=40 --param m_wheel=5.9 --param Jr_wheel=0.063 > /dev/null 2> "$dir/p.err" || fail "modes --param"
[ -s "$dir/p.err" ] && fail "warning with every param fixed: $(cat "$dir/p.err")"
"$PORTNET" check netlists/rwa_isolator_uncertain.pn --nominal | grep -c 'fixed at its nominal value by --nominal' > "$dir/c"
[ "$(cat "$dir/c")" -eq 7 ] || fail "check --nominal: $(cat "$dir/c") params marked fixed, expected 7"
exit 0
