# portnet compare: passes equal files and files within tolerance, fails (exit 1) naming the
# worst cell by line and column, fails on a header, text cell or row count that differs,
# and refuses a bad tolerance (exit 2). NaN equals NaN in the same cell, and says so.
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
fail() { echo "compare_behaviour: $*"; exit 1; }
cat > "$dir/a.csv" <<'CSV'
Omega,mode_id,freq_hz,whirl
1.000000000000e+01,1,9.676206632372e+01,backward
1.000000000000e+01,2,1.038307491632e+02,forward
2.000000000000e+01,1,9.330440867727e+01,backward
CSV
sed 's/9.330440867727e+01/9.330440867728e+01/' "$dir/a.csv" > "$dir/close.csv"      # 1e-13 relative
sed 's/1.038307491632e+02/1.038308491632e+02/' "$dir/a.csv" > "$dir/far.csv"        # 1e-6 relative
sed 's/9.330440867727e+01/9.330440867827e+01/' "$dir/far.csv" > "$dir/far2.csv"     # and 1e-11
sed '1s/freq_hz/f_hz/' "$dir/a.csv" > "$dir/header.csv"
sed '2s/backward/forward/' "$dir/a.csv" > "$dir/text.csv"
head -3 "$dir/a.csv" > "$dir/short.csv"
P=$PORTNET
$P compare "$dir/a.csv" "$dir/a.csv" > "$dir/out" 2>&1 || fail "equal files must pass: $(cat "$dir/out")"
grep -q "none" "$dir/out" || fail "a pass says no cell differs: $(cat "$dir/out")"
$P compare "$dir/a.csv" "$dir/close.csv" > /dev/null 2>&1 || fail "1e-13 relative must pass at rtol 1e-9"
$P compare "$dir/a.csv" "$dir/close.csv" --rtol 1e-14 > /dev/null 2>&1 && fail "1e-13 relative must fail at rtol 1e-14"
$P compare "$dir/a.csv" "$dir/far2.csv" 2> "$dir/err"
[ $? -eq 1 ] || fail "a 1e-6 difference must exit 1"
grep -q "a.csv:3: error: worst cell, column 3 (freq_hz)" "$dir/err" || fail "the worst cell is line 3, column 3: $(cat "$dir/err")"
grep -q "1 cell of 9 numbers differ" "$dir/err" || fail "one cell of nine differs: $(cat "$dir/err")"
$P compare "$dir/a.csv" "$dir/far.csv" --rtol 1e-5 > /dev/null 2>&1 || fail "rtol 1e-5 accepts 1e-6"
$P compare "$dir/a.csv" "$dir/far.csv" --rtol 0 --atol 2e-4 > /dev/null 2>&1 || fail "atol 2e-4 accepts a 1e-4 difference"
$P compare "$dir/a.csv" "$dir/header.csv" 2> "$dir/err"
[ $? -eq 1 ] && grep -q "header differs" "$dir/err" || fail "a different header must fail: $(cat "$dir/err")"
$P compare "$dir/a.csv" "$dir/text.csv" 2> "$dir/err"
[ $? -eq 1 ] && grep -q "a.csv:2: error: column 4: 'backward' here, 'forward'" "$dir/err" || fail "a different text cell must fail: $(cat "$dir/err")"
$P compare "$dir/a.csv" "$dir/short.csv" 2> "$dir/err"
[ $? -eq 1 ] && grep -q "has 4 lines" "$dir/err" || fail "a missing row must fail: $(cat "$dir/err")"
$P compare "$dir/a.csv" "$dir/missing.csv" 2> /dev/null
[ $? -eq 1 ] || fail "a missing file exits 1"
$P compare "$dir/a.csv" "$dir/a.csv" --rtol x 2> /dev/null
[ $? -eq 2 ] || fail "a bad --rtol exits 2"
$P compare "$dir/a.csv" 2> /dev/null
[ $? -eq 2 ] || fail "one file only exits 2"
# NaN equals NaN in the same cell, and the summary says how many; NaN against a number (either
# way round) or in another cell differs.
sed '3s/1.038307491632e+02/nan/' "$dir/a.csv" > "$dir/nan.csv"
sed '4s/9.330440867727e+01/nan/' "$dir/a.csv" > "$dir/nan2.csv"
$P compare "$dir/nan.csv" "$dir/nan.csv" > "$dir/out" 2>&1 || fail "the same NaN in both must pass: $(cat "$dir/out")"
grep -q "0 cells of 9 numbers differ: none (rtol 1e-09, atol 0); 1 NaN in both files at the same place, counted equal" \
	"$dir/out" || fail "a pass counts its NaN: $(cat "$dir/out")"
$P compare "$dir/nan.csv" "$dir/a.csv" 2> "$dir/err"
[ $? -eq 1 ] && grep -q "nan.csv:3: error: worst cell, column 3" "$dir/err" || fail "NaN against a number exits 1: $(cat "$dir/err")"
$P compare "$dir/a.csv" "$dir/nan.csv" > /dev/null 2>&1 && fail "a number against NaN must fail"
$P compare "$dir/nan.csv" "$dir/nan2.csv" 2> "$dir/err"
[ $? -eq 1 ] && grep -q "2 cells of 9 numbers differ" "$dir/err" || fail "NaN in different cells differ: $(cat "$dir/err")"
exit 0
