# Mode tables compared as modes, and rows by key (portnet compare and portnet test, csvdiff.c).
# Shapes: the shape column of the rotated model is that of the unrotated one, cell for cell
# (moving modes), and the wheel's axial mode, at its closed form sqrt(k/m)/2pi, is the
# bearing's z alone; modes that crossed in frequency pair by shape and the moved one is named;
# a mode whose shape moved to other coordinates fails in the shape column; a degenerate pair
# in another basis of its space passes; --columns freq_hz,damping pairs by shape but compares none.
# rwa.pn and rwa_rotated.pn (the same model turned as a whole) have the same modes, but their
# tables differ in the number of zero-frequency lines (2 and 1) and in the dominant states, so a
# line-by-line comparison fails; as modes (zero lines left out, frequency and damping compared at
# rtol 1e-9) they agree, at rest as at speed and for every value of a --vary. A near-degenerate
# pair listed in the other order still pairs; a damping moved by 1e-6 fails at that mode. Keyed
# rows: shuffled rows agree by --key, a moved cell is named with its key, a duplicate key and a
# missing row fail, --columns leaves the other columns alone.
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
fail() { echo "compare_modes: $*"; exit 1; }
P=$PORTNET
$P modes netlists/rwa.pn --format csv > "$dir/a.csv" && $P modes tests/golden/data/rwa_rotated.pn --format csv > "$dir/b.csv" ||
	fail "portnet modes failed"
[ "$(wc -l < "$dir/a.csv")" -eq 8 ] && [ "$(wc -l < "$dir/b.csv")" -eq 7 ] ||
	fail "the tables must differ in their zero lines (8 and 7 lines): $(wc -l "$dir/a.csv" "$dir/b.csv")"
$P compare "$dir/a.csv" "$dir/b.csv" > "$dir/out" 2>&1 || fail "the rotated model's modes must compare equal: $(cat "$dir/out")"
grep -q "0 cells of 10 numbers differ: none (rtol 1e-09, atol 0); compared as modes" "$dir/out" &&
	grep -q "rigid-body lines (frequency within atol of 0) left out: 2 here, 1 in" "$dir/out" ||
	fail "as modes, 10 numbers and the zero lines counted: $(cat "$dir/out")"
$P compare "$dir/a.csv" "$dir/b.csv" --key mode > /dev/null 2>&1 && fail "line by line (--key mode) the tables must differ"
head -1 "$dir/a.csv" | grep -q '^mode,freq_hz,damping,dominant,cond,shape$' || fail "the modes CSV has no shape column: $(head -1 "$dir/a.csv")"
# shape: the 6th column (CSV-quoted only when it holds a comma, which it cannot)
[ "$(awk -F, 'NR > 1 && $2 > 0 { print $2, $6 }' "$dir/a.csv")" = "$(awk -F, 'NR > 1 && $2 > 0 { print $2, $6 }' "$dir/b.csv")" ] ||
	fail "the rotated model's shapes differ: $(cut -d, -f2,6 "$dir/a.csv" "$dir/b.csv")"
awk -F, 'BEGIN { f = sqrt(7.861e6 / 5.9) / (2 * atan2(0, -1)) }
	NR > 1 && (($2 - f) / f) ^ 2 < 1e-6 { found = 1; if ($6 != "rw.bearing.z:1.000") { print "axial mode " $2 ": " $6; exit 1 } }
	END { exit !found }' "$dir/a.csv" || fail "the axial mode (closed form) is not the bearing's z alone"
# Two modes 1e-6 apart of different shapes: the panel's moved past the bearing's; paired by
# shape, the panel's is named with its own numbers (1e2 against 1.000002e2).
cat > "$dir/x_a.csv" <<'CSV'
mode,freq_hz,damping,dominant,cond,shape
1,1.000000000000e+02,1.000000000000e-03,a,1,sc.panel.mode1:0.900 rw.bearing.x:0.100
2,1.000001000000e+02,2.000000000000e-03,b,1,rw.bearing.x:1.000
3,2.000000000000e+02,3.000000000000e-03,c,1,rw.bearing.z:1.000
CSV
cat > "$dir/x_b.csv" <<'CSV'
mode,freq_hz,damping,dominant,cond,shape
1,1.000001000000e+02,2.000000000000e-03,b,1,rw.bearing.x:1.000
2,1.000002000000e+02,1.000000000000e-03,a,1,sc.panel.mode1:0.880 rw.bearing.x:0.120
3,2.000000000000e+02,3.000000000000e-03,c,1,rw.bearing.z:0.300 rw.bearing.rx:0.700
CSV
$P compare "$dir/x_a.csv" "$dir/x_b.csv" 2> "$dir/err"
[ $? -eq 1 ] && grep -q "x_a.csv:2: error: worst cell, column 2 (freq_hz), mode 1: 1.000000000000e+02 here, 1.000002000000e+02 in '.*x_b.csv' (line 3)" "$dir/err" ||
	fail "crossed modes must pair by shape: $(cat "$dir/err")"
grep -q "x_a.csv:4: error: column 6 (shape), mode 3: 'rw.bearing.z:1.000' here, 'rw.bearing.z:0.300 rw.bearing.rx:0.700' in" "$dir/err" &&
	grep -q "2 cells of 6 numbers differ (rtol 1e-09, atol 0) \[freq_hz 1, shape 1\]" "$dir/err" ||
	fail "a mode whose shape moved must fail in the shape column: $(cat "$dir/err")"
sed '4s/.*/3,2.000000000000e+02,3.000000000000e-03,c,1,rw.bearing.z:1.000/' "$dir/x_b.csv" > "$dir/x_c.csv"
$P compare "$dir/x_a.csv" "$dir/x_c.csv" 2> "$dir/err"
[ $? -eq 1 ] && grep -q "1 cell of 6 numbers differ (rtol 1e-09, atol 0) \[freq_hz 1\]" "$dir/err" || fail "crossed modes, shapes alike: $(cat "$dir/err")"
$P compare "$dir/x_a.csv" "$dir/x_b.csv" --columns freq_hz,damping 2> "$dir/err"
grep -q "1 cell of 6 numbers differ (rtol 1e-09, atol 0) \[freq_hz 1\]" "$dir/err" ||
	fail "--columns freq_hz,damping pairs by shape and compares no shape: $(cat "$dir/err")"
# A degenerate pair (equal frequencies) in another basis of its space: rx and ry, or their mixes.
printf 'mode,freq_hz,damping,dominant,cond,shape\n1,5.0e+01,1.0e-03,a,1,b.rx:1.000\n2,5.0e+01,1.0e-03,b,1,b.ry:1.000\n' > "$dir/deg_a.csv"
printf 'mode,freq_hz,damping,dominant,cond,shape\n1,5.0e+01,1.0e-03,a,1,b.rx:0.500 b.ry:0.500\n2,5.0e+01,1.0e-03,b,1,b.ry:0.500 b.rx:0.500\n' > "$dir/deg_b.csv"
$P compare "$dir/deg_a.csv" "$dir/deg_b.csv" > "$dir/out" 2>&1 || fail "a degenerate pair in another basis must pass: $(cat "$dir/out")"
printf 'mode,freq_hz,damping,dominant,cond,shape\n1,5.0e+01,1.0e-03,a,1,b.z:1.000\n2,5.0e+01,1.0e-03,b,1,b.rz:1.000\n' > "$dir/deg_c.csv"
$P compare "$dir/deg_a.csv" "$dir/deg_c.csv" 2> "$dir/err"
[ $? -eq 1 ] && grep -q "column 6 (shape), mode 1 and the modes degenerate with it" "$dir/err" || fail "a degenerate pair that moved must fail: $(cat "$dir/err")"
# the same under a --vary, one group of modes per value
$P modes netlists/rwa.pn --vary Omega=0Hz:25Hz:50Hz --format csv > "$dir/va.csv" &&
	$P modes tests/golden/data/rwa_rotated.pn --vary Omega=0Hz:25Hz:50Hz --format csv > "$dir/vb.csv" || fail "modes --vary failed"
$P compare "$dir/va.csv" "$dir/vb.csv" > "$dir/out" 2>&1 && grep -q "0 cells of 30 numbers differ" "$dir/out" ||
	fail "the rotated model's modes under --vary: $(cat "$dir/out")"
# portnet test: the rotated model against the golden of the unrotated one.
mkdir "$dir/golden" && cp "$dir/a.csv" "$dir/golden/rwa_rotated.modes.csv"
$P test tests/golden/data/rwa_rotated.pn --only modes --golden "$dir/golden" > "$dir/out" 2>&1 &&
	grep -q "^PASS tests/golden/data/rwa_rotated.pn modes: 10 numbers as modes agree (rtol 1e-09, atol 0);.*rigid-body lines left out: 1 now, 2 in the golden$" "$dir/out" ||
	fail "portnet test of the rotated model: $(cat "$dir/out")"
# A near-degenerate pair (1e-10 apart) in the other order pairs by damping.
cat > "$dir/pair_a.csv" <<'CSV'
mode,freq_hz,damping,dominant,cond
1,0.000000000000e+00,0.000000000000e+00,a,1
2,1.000000000000e+02,1.000000000000e-03,a,1
3,1.000000000100e+02,2.000000000000e-03,b,1
4,2.000000000000e+02,3.000000000000e-03,c,1
CSV
cat > "$dir/pair_b.csv" <<'CSV'
mode,freq_hz,damping,dominant,cond
1,1.000000000000e+02,2.000000000000e-03,b,1
2,1.000000000100e+02,1.000000000000e-03,a,1
3,2.000000000000e+02,3.000000000000e-03,c,1
CSV
$P compare "$dir/pair_a.csv" "$dir/pair_b.csv" > "$dir/out" 2>&1 || fail "a swapped near-degenerate pair must pair: $(cat "$dir/out")"
sed 's/^2,1.000000000100e+02,1.000000000000e-03/2,1.000000000100e+02,1.000001000000e-03/' "$dir/pair_b.csv" > "$dir/pair_c.csv"
$P compare "$dir/pair_a.csv" "$dir/pair_c.csv" 2> "$dir/err"
[ $? -eq 1 ] && grep -q "pair_a.csv:3: error: worst cell, column 3 (damping), mode 2: 1.000000000000e-03 here, 1.000001000000e-03 in '.*pair_c.csv' (line 3)" "$dir/err" &&
	grep -q "1 cell of 6 numbers differ (rtol 1e-09, atol 0) \[damping 1\]" "$dir/err" || fail "a damping moved by 1e-6 must fail at mode 2: $(cat "$dir/err")"
# Three modes within 1e-11 of each other, listed in another order: the best of the 6 pairings.
printf 'mode,freq_hz,damping,dominant,cond\n1,5.0e+01,1.0e-03,a,1\n2,5.0e+01,2.0e-03,b,1\n3,5.0e+01,3.0e-03,c,1\n' > "$dir/three_a.csv"
printf 'mode,freq_hz,damping,dominant,cond\n1,5.0e+01,3.0e-03,c,1\n2,5.0e+01,1.0e-03,a,1\n3,5.0e+01,2.0e-03,b,1\n' > "$dir/three_b.csv"
$P compare "$dir/three_a.csv" "$dir/three_b.csv" > "$dir/out" 2>&1 || fail "three degenerate modes in another order: $(cat "$dir/out")"
# Under a --vary, the groups are the param's values: another value is not paired.
sed '1!s/^0.000000000000e+00,/1.000000000000e+00,/' "$dir/vb.csv" > "$dir/vc.csv"
$P compare "$dir/va.csv" "$dir/vc.csv" 2> "$dir/err"
[ $? -eq 1 ] && grep -q "error: the modes at Omega=0.000000000000e+00 have no partner" "$dir/err" ||
	fail "modes at another param value must not pair: $(cat "$dir/err")"
head -4 "$dir/pair_a.csv" > "$dir/pair_short.csv"
$P compare "$dir/pair_a.csv" "$dir/pair_short.csv" 2> "$dir/err"
[ $? -eq 1 ] && grep -q "pair_a.csv:5: error: mode 4 (2.000000000000e+02 Hz) has no partner" "$dir/err" ||
	fail "a missing mode must fail, named: $(cat "$dir/err")"
# Campbell lines by their tracked identity (Omega, mode_id): the example's diagram with its rows
# in another order agrees (line by line it does not); two lines whose identities are exchanged
# at one speed fail there, named by the key.
cb=examples/regression/golden/bearing_modes.csv
{ head -1 "$cb"; tail -n +2 "$cb" | sort -t, -k2,2n -k1,1g; } > "$dir/cb_sorted.csv"
cmp -s "$cb" "$dir/cb_sorted.csv" && fail "the reordered Campbell table is the same file"
$P compare "$cb" "$dir/cb_sorted.csv" > "$dir/out" 2>&1 && grep -q "rows paired by key" "$dir/out" ||
	fail "a Campbell table in another row order must agree by identity: $(cat "$dir/out")"
awk -F, -v OFS=, 'NR > 1 && $1 == "5.000000000000e+01" && ($2 == 3 || $2 == 4) { $2 = 7 - $2 } { print }' "$cb" > "$dir/cb_swapped.csv"
$P compare "$cb" "$dir/cb_swapped.csv" 2> "$dir/err"
[ $? -eq 1 ] && grep -q "Omega=5.000000000000e+01, mode_id=3" "$dir/err" || fail "exchanged identities must fail at that key: $(cat "$dir/err")"
# Keyed rows.
cat > "$dir/s.csv" <<'CSV'
Omega,freq_hz,sigma_1,sigma_2
1.0e+01,1.0e+00,3.0e-04,2.0e-04
1.0e+01,2.0e+00,3.5e-04,2.5e-04
2.0e+01,1.0e+00,4.0e-04,3.0e-04
2.0e+01,2.0e+00,4.5e-04,3.5e-04
CSV
{ head -1 "$dir/s.csv"; tail -n +2 "$dir/s.csv" | sort -r; } > "$dir/shuffled.csv"
$P compare "$dir/s.csv" "$dir/shuffled.csv" > /dev/null 2>&1 && fail "shuffled rows differ line by line"
$P compare "$dir/s.csv" "$dir/shuffled.csv" --key Omega,freq_hz > "$dir/out" 2>&1 &&
	grep -q "0 cells of 16 numbers differ: none (rtol 1e-09, atol 0); rows paired by key" "$dir/out" ||
	fail "shuffled rows agree by key: $(cat "$dir/out")"
sed 's/4.0e-04,3.0e-04/4.0e-04,3.1e-04/' "$dir/shuffled.csv" > "$dir/moved.csv"
$P compare "$dir/s.csv" "$dir/moved.csv" --key Omega,freq_hz 2> "$dir/err"
[ $? -eq 1 ] && grep -q "s.csv:4: error: worst cell, column 4 (sigma_2), Omega=2.0e+01, freq_hz=1.0e+00: 3.000000000000e-04 here, 3.100000000000e-04" "$dir/err" &&
	grep -q "1 cell of 16 numbers differ (rtol 1e-09, atol 0) \[sigma_2 1\]" "$dir/err" || fail "a moved cell, named by its key: $(cat "$dir/err")"
$P compare "$dir/s.csv" "$dir/moved.csv" --key Omega,freq_hz --columns sigma_1 > "$dir/out" 2>&1 &&
	grep -q "0 cells of 4 numbers differ" "$dir/out" || fail "--columns sigma_1 leaves sigma_2 alone: $(cat "$dir/out")"
$P compare "$dir/s.csv" "$dir/moved.csv" --columns sigma_3 2> "$dir/err"
[ $? -eq 2 ] && grep -q "has no column 'sigma_3'" "$dir/err" || fail "an unknown column is bad usage: $(cat "$dir/err")"
$P compare "$dir/s.csv" "$dir/s.csv" --key Omega 2> "$dir/err"
[ $? -eq 1 ] && grep -q "the key Omega=1.0e+01 is not unique" "$dir/err" || fail "a duplicate key must fail: $(cat "$dir/err")"
head -4 "$dir/shuffled.csv" > "$dir/three.csv"
$P compare "$dir/s.csv" "$dir/three.csv" --key Omega,freq_hz 2> "$dir/err"
[ $? -eq 1 ] && grep -q "s.csv:2: error: the row Omega=1.0e+01, freq_hz=1.0e+00 has no partner" "$dir/err" ||
	fail "a missing row must fail, named: $(cat "$dir/err")"
exit 0
