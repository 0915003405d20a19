# The paper's figures, from the analysis blocks of the netlists (portnet run), against the
# expectations in tests/golden/figures/ (every 20th frequency of Figs. 14 and 15, every 10th
# of the zooms 17a and 18a and of Fig. 16, all of the Campbell diagrams 17b and 18b), with
# portnet compare. Tolerances: singular values and responses rtol 1e-7 (the Hessenberg and
# dense-LU paths, two different algorithms, agree to 5e-10 on the smallest singular values
# and 7e-12 on the largest: 1e-7 leaves room for other LAPACKs and compilers), atol 1e-12
# on Fig. 16 (its imaginary parts and phases at low frequency are rounding noise, ~1e-20);
# Campbell rtol 1e-9 (eigenvalues of A and of its transpose agree to 2e-13 in damping). The
# whirl labels are compared exactly. The numbers were checked against the modes when these
# expectations were made: see docs/ANALYSES.md ("What the figures show").
# With --update the expectations are rewritten (read the diff before committing it).
case $PORTNET in /*) ;; *) PORTNET=$(pwd)/$PORTNET ;; esac
root=$(pwd)
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
fail() { echo "figures: $*"; exit 1; }
( cd "$dir" && "$PORTNET" run "$root/netlists/rwa_on_spacecraft.pn" && "$PORTNET" run "$root/netlists/rwa_isolator_on_spacecraft.pn" &&
  "$PORTNET" run "$root/netlists/fig16.pn" ) > "$dir/log" 2>&1 || fail "portnet run failed: $(cat "$dir/log")"
for svg in fig14 fig15 fig16 fig17a fig17b fig18a fig18b; do
	grep -q "<svg" "$dir/$svg.svg" 2>/dev/null || fail "$svg.svg was not drawn"
done
check() {   # NAME EVERY RTOL ATOL
	awk -v k="$2" 'NR == 1 || (NR - 2) % k == 0' "$dir/$1.csv" > "$dir/$1.golden"
	if [ "$GOLDEN_UPDATE" = --update ]; then
		cp "$dir/$1.golden" "tests/golden/figures/$1.csv"
		return 0
	fi
	"$PORTNET" compare "$dir/$1.golden" "tests/golden/figures/$1.csv" --rtol "$3" --atol "$4" > /dev/null ||
		fail "$1 differs from tests/golden/figures/$1.csv"
}
GOLDEN_UPDATE=$1
check fig14 20 1e-7 0 && check fig15 20 1e-7 0 && check fig17a 10 1e-7 0 && check fig18a 10 1e-7 0 &&
check fig16_without_isolator 10 1e-7 1e-12 && check fig16_with_isolator 10 1e-7 1e-12 &&
check fig17b 1 1e-9 0 && check fig18b 1 1e-9 0 || exit 1
# --analysis runs one block, and -o then replaces the file it names
( cd "$dir" && rm -f fig16* && "$PORTNET" run "$root/netlists/fig16.pn" --analysis with_isolator -o only.csv ) > /dev/null 2>&1 ||
	fail "run --analysis with_isolator -o only.csv failed"
[ -f "$dir/only.csv" ] && [ ! -f "$dir/fig16_without_isolator.csv" ] && [ ! -f "$dir/fig16_with_isolator.csv" ] ||
	fail "--analysis must run that block alone, into the -o file"
exit 0
