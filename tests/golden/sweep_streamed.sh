# sweep streams its rows (formatted on the threads, numfmt.c) as each batch of steps is swept:
# the bytes must equal those of the held path (--plot keeps every result for the figure) and
# must not depend on --threads; --sigma-max must agree with sigma_1 of --sigma (a second
# algorithm: Laguerre on the Gram matrix against one-sided Jacobi) within 1e-12 relative; a
# grid past one chunk (65536 points) must stay right against the closed form (sweep_msd.sh's
# check, here at 70000 frequencies); and standard output is whole or nothing: a step failing
# after earlier steps' rows were streamed leaves it empty.
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
fail() { echo "sweep_streamed: $*"; exit 1; }
net=netlists/rwa_isolator_on_spacecraft.pn
run() { "$PORTNET" sweep $net --from d --to acc --freq 1:1000:3200 --vary Omega=10Hz:1Hz:30Hz "$@"; }
run --threads 1 -o "$dir/t1.csv" || fail "the sweep failed"
run --threads 3 -o "$dir/t3.csv" || fail "the sweep on 3 threads failed"
run --threads 2 > "$dir/stdout.csv" || fail "the sweep to standard output failed"
run --threads 2 -o "$dir/held.csv" --plot "$dir/held.svg" || fail "the sweep with --plot failed"
[ "$(wc -l < "$dir/t1.csv")" -eq 67201 ] || fail "expected 21 x 3200 rows and a header: $(wc -l < "$dir/t1.csv")"
cmp -s "$dir/t1.csv" "$dir/t3.csv" || fail "--threads 1 and --threads 3 differ"
cmp -s "$dir/t1.csv" "$dir/stdout.csv" || fail "-o FILE and standard output differ"
cmp -s "$dir/t1.csv" "$dir/held.csv" || fail "the streamed rows and the held ones (--plot) differ"
run --threads 2 --sigma-max -o "$dir/max.csv" || fail "--sigma-max failed"
[ "$(head -1 "$dir/max.csv")" = "Omega,freq_hz,sigma_max" ] || fail "--sigma-max header: $(head -1 "$dir/max.csv")"
paste -d, "$dir/t1.csv" "$dir/max.csv" | awk -F, 'NR > 1 {
	if ($1 != $8 || $2 != $9) { print "row " NR ": the grids differ"; exit 1 }
	d = ($3 - $10) / $3; if (d < 0) d = -d; if (d > 1e-12) { print "row " NR ": sigma_1 " $3 ", sigma_max " $10; exit 1 }
	rows++ } END { if (rows != 67200) { print rows " rows"; exit 1 } }' || fail "--sigma-max against sigma_1"
"$PORTNET" sweep tests/golden/data/msd.pn --from F --to acc --channel 1,1 --freq 0.1:100:70000 > "$dir/long.csv" ||
	fail "the 70000-frequency sweep failed"
awk -F, 'function abs(x) { return x < 0 ? -x : x }
	NR > 1 { w = 2 * 3.14159265358979324 * $1; dr = 800 - 2 * w * w; di = 0.4 * w; d2 = dr * dr + di * di
		re = -w * w * dr / d2; im = w * w * di / d2; mag = sqrt(re * re + im * im)
		if (abs($2 - re) > 1e-10 * mag || abs($3 - im) > 1e-10 * mag) { print "row " NR ": " $0; exit 1 }
		if (NR > 2 && $1 <= last) { print "row " NR ": the grid does not ascend"; exit 1 }
		last = $1; rows++ }
	END { if (rows != 70000) { print rows " rows"; exit 1 } }' "$dir/long.csv" || fail "70000 frequencies against the closed form"
# c = 0.4 .. 0 N*s/m: the last step is undamped, a pole on the grid's first frequency; with
# 40000 frequencies each step is its own batch, so four steps' rows are streamed before it fails
"$PORTNET" sweep tests/golden/data/msd.pn --from F --to acc --channel 1,1 --freq 3.183098861837907:4:40000:lin \
	--vary c=0.4:-0.1:0 > "$dir/partial.csv" 2> "$dir/err" && fail "a pole on the grid must fail"
grep -q "lies on a pole of the model (c = 0" "$dir/err" || fail "the failing step must be named: $(cat "$dir/err")"
[ ! -s "$dir/partial.csv" ] || fail "standard output must stay empty when a later step fails ($(wc -l < "$dir/partial.csv") lines)"
exit 0
