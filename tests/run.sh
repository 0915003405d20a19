#!/bin/sh
# Runs every test: cmocka unit binaries, golden netlist cases, error cases.
# Usage: tests/run.sh BUILD_DIR [--update]. Ends with one line "N passed, N failed";
# exits 1 if anything failed. --update rewrites golden expectations (read the diff!).
BUILD=${1:-build}
UPDATE=${2:-}
PORTNET=$BUILD/portnet
export LC_ALL=C
pass=0
fail=0
ok()  { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL: $1"; }

# Unit tests: each binary is one case per cmocka test; count its tests.
for t in "$BUILD"/tests/test_*; do
	[ -x "$t" ] || continue
	out=$("$t" 2>&1)
	status=$?
	n_ok=$(printf '%s\n' "$out" | grep -c '^\[       OK \]')
	n_bad=$(printf '%s\n' "$out" | grep -c '^\[  FAILED  \]')
	pass=$((pass + n_ok))
	if [ $status -ne 0 ] || [ "$n_bad" -ne 0 ]; then
		printf '%s\n' "$out" | grep -v '^\[       OK \]\|^\[ RUN      \]'
		bad "$(basename "$t") (exit $status)"
	fi
done

# Error cases: tests/errors/NAME.pn with NAME.expected (exact stderr, exit status on line 1).
for pn in tests/errors/*.pn; do
	[ -f "$pn" ] || continue
	exp=${pn%.pn}.expected
	cmd=check
	[ -f "${pn%.pn}.cmd" ] && cmd=$(cat "${pn%.pn}.cmd")
	actual=$( { "$PORTNET" $cmd "$pn" >/dev/null; echo "exit $?"; } 2>&1 )
	if [ "$UPDATE" = --update ] && [ ! -f "$exp" ]; then printf '%s\n' "$actual" > "$exp"; fi
	if [ "$actual" = "$(cat "$exp" 2>/dev/null)" ]; then ok; else
		bad "$pn"; printf '%s\n' "$actual" | diff "$exp" - | head -20
	fi
done

# Golden cases: tests/golden/NAME.sh exits 0 when its expectations hold (numbers with
# portnet compare or portnet test under stated tolerances, text in NAME.out exactly).
for sh in tests/golden/*.sh; do
	[ -f "$sh" ] || continue
	case $sh in */compare.sh) continue;; esac
	if PORTNET=$PORTNET BUILD=$BUILD sh "$sh" "$UPDATE"; then ok; else bad "$sh"; fi
done

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
