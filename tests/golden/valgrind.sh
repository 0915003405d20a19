# tests/golden/valgrind.sh — memcheck over portnet (issue 7): no invalid access, no use of an
# uninitialised value, no leak (definite, indirect or possible) in any run.
#
# In `make test` (tests/run.sh): a quick pass over a handful of invocations, one per stage and
# one per kind of failure. Skipped when valgrind is missing or portnet is built with ASan.
# With VALGRIND_ALL=1 (`make valgrind`): the whole suite, tests/run.sh over a shadow build folder
# whose portnet and unit test binaries are valgrind wrappers; each run's log must be empty.
# A failing run's log is printed with its command line (docs/TESTING.md).
# One suppression: OpenBLAS 0.3.21's Haswell zgemv_n kernel reads up to 32 bytes before the
# vector it is given (OpenMathLib/OpenBLAS#4013, seen under LAPACKE_zgesvd in pn_sigma); the
# same calls are clean with OPENBLAS_CORETYPE=Sandybridge, so it is the library's, not ours.
[ -n "$VALGRIND_INNER" ] && exit 0          # the whole-suite pass runs this file too
command -v valgrind > /dev/null || { echo "valgrind.sh: no valgrind, skipped" >&2; exit 0; }
BUILD=${BUILD:-build}
PORTNET=${PORTNET:-$BUILD/portnet}
if grep -q __asan_init "$PORTNET" 2>/dev/null; then exit 0; fi
logs=$(mktemp -d)
shadow=
trap 'rm -rf "$logs" $shadow' EXIT
for size in 8 16 32; do
	printf '{\n   openblas-4013-zgemv-n-haswell-%s\n   Memcheck:Addr%s\n   fun:zgemv_n_HASWELL\n}\n' \
		$size $size
done > "$logs/openblas.supp"

# wrap REAL WRAPPER: WRAPPER runs REAL under memcheck, logging to $logs/PID.log (PID.cmd holds
# the command line); memcheck's errors turn into exit 99.
wrap() {
	cat > "$2" <<EOF
#!/bin/sh
echo "$1 \$*" > "$logs/\$\$.cmd"
exec valgrind -q --tool=memcheck --leak-check=full --show-leak-kinds=definite,indirect,possible \\
	--errors-for-leak-kinds=definite,indirect,possible --error-exitcode=99 \\
	--suppressions="$logs/openblas.supp" --log-file="$logs/\$\$.log" "$1" "\$@"
EOF
	chmod +x "$2"
}

report() {
	bad=0
	for log in "$logs"/*.log; do
		[ -s "$log" ] || continue
		bad=$((bad + 1))
		echo "valgrind: $(cat "${log%.log}.cmd")"
		head -60 "$log"
	done
	echo "valgrind: $(ls "$logs"/*.cmd 2>/dev/null | wc -l) runs, $bad with errors or leaks"
	[ $bad -eq 0 ]
}

if [ -z "$VALGRIND_ALL" ]; then
	vg=$logs/portnet
	wrap "$(cd "$(dirname "$PORTNET")" && pwd)/$(basename "$PORTNET")" "$vg"
	"$vg" check netlists/rwa.pn > /dev/null
	"$vg" modes netlists/rwa_isolator.pn --vary Omega=10Hz:20Hz:50Hz > /dev/null
	"$vg" sweep netlists/rwa_isolator.pn --from d --to F --freq 1:1000:50 --threads 2 > /dev/null
	"$vg" check tests/errors/hostile_binary_garbage.pn 2> /dev/null
	"$vg" info tests/errors/closed_rigid_loop.pn 2> /dev/null
	report > "$logs/report" || { cat "$logs/report"; exit 1; }
	exit 0
fi

# The whole suite: a shadow build folder with the libraries linked in (the codegen tests
# compile against them), the objects (layering.sh reads them) and wrappers in place of the
# binaries.
shadow=$(mktemp -d)
real=$(cd "$BUILD" && pwd)
for f in "$real"/*.a "$real"/gen "$real"/obj; do [ -e "$f" ] && ln -s "$f" "$shadow/"; done
mkdir -p "$shadow/tests"
wrap "$real/portnet" "$shadow/portnet"
for t in "$real"/tests/test_*; do [ -x "$t" ] && wrap "$t" "$shadow/tests/$(basename "$t")"; done
VALGRIND_INNER=1 HOSTILE_TIMEOUT=1200 LC_ALL=C ./tests/run.sh "$shadow" | tail -40
report
