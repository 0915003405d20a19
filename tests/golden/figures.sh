# The paper's figures, from the analysis blocks of the netlists, against the expectations in
# tests/golden/figures/, with portnet test (every 20th frequency of Figs. 14 and 15, every 10th
# of the zooms 17a and 18a and of Fig. 16, all of the Campbell diagrams 17b and 18b: each
# block's golden_every). Tolerances, declared in each block: singular values and responses
# rtol 1e-7 (the Hessenberg and dense-LU paths, two different algorithms, agree to 5e-10 on the
# smallest singular values and 7e-12 on the largest: 1e-7 leaves room for other LAPACKs and
# compilers), atol 1e-12 on Fig. 16 (its imaginary parts and phases at low frequency are
# rounding noise, ~1e-20); Campbell rtol 1e-9 (eigenvalues of A and of its transpose agree to
# 2e-13 in damping), its lines paired by tracked identity (Omega, mode_id). The whirl labels
# are compared exactly. The numbers were checked against the modes when these expectations
# were made: see docs/ANALYSES.md ("What the figures show"). The modes of these netlists are
# not part of this case (--only the figures' blocks): they have no checked expectation here.
# With --update the expectations that fail are rewritten (read the diff before committing it).
# portnet run draws the figures (the SVG files must exist) and runs one block alone.
case $PORTNET in /*) ;; *) PORTNET=$(pwd)/$PORTNET ;; esac
root=$(pwd)
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
fail() { echo "figures: $*"; exit 1; }
"$PORTNET" test netlists/rwa_on_spacecraft.pn netlists/rwa_isolator_on_spacecraft.pn netlists/fig16.pn \
	--golden tests/golden/figures --only fig14,fig17a,fig17b,fig15,fig18a,fig18b,without_isolator,with_isolator \
	$1 > "$dir/test" 2>&1 || fail "portnet test: $(cat "$dir/test")"
grep -q "^portnet test: 8 results, " "$dir/test" || fail "8 figures must be compared: $(cat "$dir/test")"
( cd "$dir" && "$PORTNET" run "$root/netlists/rwa_on_spacecraft.pn" && "$PORTNET" run "$root/netlists/rwa_isolator_on_spacecraft.pn" &&
  "$PORTNET" run "$root/netlists/fig16.pn" ) > "$dir/log" 2>&1 || fail "portnet run failed: $(cat "$dir/log")"
for svg in fig14 fig15 fig16 fig17a fig17b fig18a fig18b; do
	grep -q "<svg" "$dir/$svg.svg" 2>/dev/null || fail "$svg.svg was not drawn"
done
# --analysis runs one block, and -o then replaces the file it names
( cd "$dir" && rm -f fig16* && "$PORTNET" run "$root/netlists/fig16.pn" --analysis with_isolator -o only.csv ) > /dev/null 2>&1 ||
	fail "run --analysis with_isolator -o only.csv failed"
[ -f "$dir/only.csv" ] && [ ! -f "$dir/fig16_without_isolator.csv" ] && [ ! -f "$dir/fig16_with_isolator.csv" ] ||
	fail "--analysis must run that block alone, into the -o file"
exit 0
