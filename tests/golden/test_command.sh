# portnet test on the example project (examples/regression): its CI snippet run as CI runs it
# passes and writes well-formed JUnit; a change of 1e-6 in a stiffness is a named FAIL whose two
# numbers are the closed form before and after (the axial mode of mount.pn: f = sqrt(2k/m)/2pi,
# zeta = c/sqrt(2km), both moving by 5e-7 of themselves, rtol 1e-9 on the closed form);
# --update writes only what failed, and then it passes; --only, a missing golden, two results
# with one golden, a golden that is the netlist (refused), and JUnit of hostile names.
case $PORTNET in /*) ;; *) PORTNET=$(pwd)/$PORTNET ;; esac
root=$(pwd)
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
fail() { echo "test_command: $*"; exit 1; }
cp -r examples/regression "$dir/project"
mkdir "$dir/bin" && ln -s "$PORTNET" "$dir/bin/portnet"
cd "$dir/project" || exit 1
# The CI snippet is three lines, and its script line runs as the CI server would run it.
[ "$(grep -vc '^#' gitlab-ci.yml)" = 3 ] || fail "the CI snippet is not three lines: $(cat gitlab-ci.yml)"
script=$(sed -n 's/^ *script: //p' gitlab-ci.yml)
[ -n "$script" ] || fail "gitlab-ci.yml has no script line"
PATH="$dir/bin:$PATH" sh -c "$script" > "$dir/out" 2>&1 || fail "the CI snippet fails on the example: $(cat "$dir/out")"
grep -q "^portnet test: 5 results, 5 passed, 0 failed$" "$dir/out" || fail "5 results must pass: $(cat "$dir/out")"
xmllint --noout portnet-test.xml || fail "the JUnit report is not well-formed XML"
[ "$(xmllint --xpath 'count(//testcase)' portnet-test.xml)" = 5 ] && [ "$(xmllint --xpath 'count(//failure)' portnet-test.xml)" = 0 ] ||
	fail "the JUnit report must hold 5 test cases and no failure: $(cat portnet-test.xml)"
# The golden's axial mode is the closed form.
awk -F, 'NR > 1 && $2 > 29 && $2 < 29.1 {
	k = 2.0e5; m = 12; c = 40; pi = 3.14159265358979324
	f = sqrt(2 * k / m) / (2 * pi); z = 2 * c / (2 * sqrt(2 * k * m))
	if ((($2 - f) / f) ^ 2 > 1e-18 || (($3 - z) / z) ^ 2 > 1e-18) { print "axial mode " $2 ", " $3 " against " f ", " z; exit 1 }
	found = 1 }
	END { exit !found }' golden/mount.modes.csv || fail "golden/mount.modes.csv has no axial mode at its closed form"
# k moves by 1e-6.
cp -r golden "$dir/golden.before"
sed 's/^param k = 2.0e5 N\/m;/param k = 2.000002e5 N\/m;/' mount.pn > "$dir/m" && mv "$dir/m" mount.pn
grep -q "2.000002e5" mount.pn || fail "the stiffness was not changed"
"$PORTNET" test mount.pn wheel.pn --junit "$dir/fail.xml" > "$dir/out" 2>&1
[ $? -eq 1 ] || fail "a moved stiffness must exit 1: $(cat "$dir/out")"
grep -q "^portnet test: 5 results, 3 passed, 2 failed$" "$dir/out" || fail "2 of 5 must fail: $(cat "$dir/out")"
for r in "mount.pn modes" "mount.pn base_x"; do
	grep -q "^FAIL $r: " "$dir/out" || fail "no FAIL line for $r: $(cat "$dir/out")"
done
for r in "wheel.pn modes" "wheel.pn wrench" "wheel.pn bearing_modes"; do
	grep -q "^PASS $r: " "$dir/out" || fail "no PASS line for $r: $(cat "$dir/out")"
done
grep "^FAIL mount.pn modes: " "$dir/out" | awk '{
	if (!match($0, /\((freq_hz|damping)\), mode 6: [0-9.e+-]+ now, [0-9.e+-]+ in/)) { print "not mode 6: " $0; exit 1 }
	split(substr($0, RSTART, RLENGTH), w, /[ ,()]+/)
	now = w[5]; was = w[7]; m = 12; c = 40; pi = 3.14159265358979324
	for (i = 0; i < 2; i++) {
		k = i ? 2.000002e5 : 2.0e5
		v[i] = w[2] == "freq_hz" ? sqrt(2 * k / m) / (2 * pi) : 2 * c / (2 * sqrt(2 * k * m))
	}
	if (((now - v[1]) / v[1]) ^ 2 > 1e-18 || ((was - v[0]) / v[0]) ^ 2 > 1e-18) { print w[2] ": " now " now, " was " before; closed form " v[1] ", " v[0]; exit 1 }
	# every mode but the torsion about z (its stiffness is not k) moves, in both columns
	if (!match($0, /10 of 12 cells differ \[freq_hz 5, damping 5\] as modes/)) { print "the counts: " $0; exit 1 }
}' || fail "the moved numbers are not those of the closed form"
xmllint --noout "$dir/fail.xml" && [ "$(xmllint --xpath 'count(//failure)' "$dir/fail.xml")" = 2 ] ||
	fail "the JUnit report must hold 2 failures: $(cat "$dir/fail.xml")"
# --update writes the two that failed, not the three that pass; then everything passes.
"$PORTNET" test mount.pn wheel.pn --update > "$dir/out" 2>&1 || fail "--update must exit 0: $(cat "$dir/out")"
grep -q "^UPDATED mount.pn modes: wrote 'golden/mount.modes.csv' (10 cells changed)$" "$dir/out" &&
	[ "$(grep -c '^UPDATED' "$dir/out")" = 2 ] || fail "--update must write the 2 failing goldens: $(cat "$dir/out")"
for f in wheel.modes.csv wrench.csv bearing_modes.csv; do
	cmp -s "golden/$f" "$dir/golden.before/$f" || fail "--update rewrote golden/$f, which passed"
done
"$PORTNET" test mount.pn wheel.pn > "$dir/out" 2>&1 || fail "after --update everything passes: $(cat "$dir/out")"
# --only; a result that is nowhere.
"$PORTNET" test mount.pn wheel.pn --only modes,wrench > "$dir/out" 2>&1 &&
	grep -q "^portnet test: 3 results, 3 passed, 0 failed$" "$dir/out" || fail "--only modes,wrench: $(cat "$dir/out")"
"$PORTNET" test mount.pn --only nosuch > "$dir/out" 2>&1
[ $? -eq 1 ] && grep -q "^portnet: error: --only nosuch: no such result" "$dir/out" || fail "--only nosuch: $(cat "$dir/out")"
# No golden folder: each result fails, naming the file --update would write.
"$PORTNET" test mount.pn --golden "$dir/none" > "$dir/out" 2>&1
[ $? -eq 1 ] && grep -q "^FAIL mount.pn base_x: no golden '$dir/none/base_x.csv' (portnet test --update writes it)$" "$dir/out" ||
	fail "a missing golden must fail: $(cat "$dir/out")"
# Two results with one golden: the second fails instead of being compared with the first's.
sed 's/analysis sweep base_x/analysis sweep wrench/' mount.pn > clash.pn
"$PORTNET" test wheel.pn clash.pn --only wrench > "$dir/out" 2>&1
[ $? -eq 1 ] && grep -q "have the same golden 'golden/wrench.csv'" "$dir/out" || fail "a shared golden must fail: $(cat "$dir/out")"
# A golden that is an input is not written over (the output guard).
sed 's/  rtol = 1e-8;/  rtol = 1e-8; golden = "..\/self.pn";/' mount.pn > self.pn
cp self.pn "$dir/self.before"
"$PORTNET" test self.pn --only base_x --update > "$dir/out" 2>&1
[ $? -eq 1 ] && cmp -s self.pn "$dir/self.before" || fail "--update must not write over the netlist: $(cat "$dir/out")"
# A pointing block: its CSV is the one portnet run writes, and no budget report is printed.
cd "$root" || exit 1
"$PORTNET" test tests/golden/data/pointing_zero_coefficients.pn --golden "$dir/pz" --update > "$dir/out" 2>&1 &&
	"$PORTNET" test tests/golden/data/pointing_zero_coefficients.pn --golden "$dir/pz" > "$dir/out" 2>&1 ||
	fail "a pointing block: $(cat "$dir/out")"
grep -q "^PASS tests/golden/data/pointing_zero_coefficients.pn rpe: " "$dir/out" && ! grep -q "axis\|^pointing" "$dir/out" ||
	fail "a pointing block passes, quietly: $(cat "$dir/out")"
"$PORTNET" run tests/golden/data/pointing_zero_coefficients.pn --analysis rpe -o "$dir/rpe.csv" > /dev/null 2>&1 &&
	cmp -s "$dir/rpe.csv" "$dir/pz/rpe.csv" || fail "the pointing golden is not what portnet run writes"
cd "$dir/project" || exit 1
# JUnit escapes what a name holds: & < > " ' and a control character.
hostile=$(printf 'a&b<c>"d'"'"'\001.pn')
sed 's/^param c = 40 N\*s\/m;/param c = 41 N*s\/m;/' mount.pn > "$hostile"
"$PORTNET" test "$hostile" --only base_x --golden golden --junit "$dir/hostile.xml" > "$dir/out" 2>&1
[ $? -eq 1 ] && grep -q "^FAIL .*base_x" "$dir/out" || fail "another damping must fail: $(cat "$dir/out")"
xmllint --noout "$dir/hostile.xml" || fail "JUnit of a hostile name is not well-formed: $(cat "$dir/hostile.xml")"
[ "$(xmllint --xpath 'string(//testcase/@classname)' "$dir/hostile.xml")" = 'a&b<c>"d'"'"'\001.pn' ] ||
	fail "the hostile name must read back (control character as \\001): $(xmllint --xpath 'string(//testcase/@classname)' "$dir/hostile.xml")"
exit 0
