# tests/golden/lib.sh — sourced by golden cases. $PORTNET and $1 (--update or empty) come from
# tests/run.sh. golden_exact NAME CMD...: CMD's stdout must equal tests/golden/NAME.out.
# With --update the expectation is rewritten (read the diff before committing it).
golden_exact() {
	name=$1
	shift
	expected=tests/golden/$name.out
	actual=$("$@" 2>&1) || { echo "golden $name: command failed: $*"; printf '%s\n' "$actual"; return 1; }
	if [ "$GOLDEN_UPDATE" = --update ]; then
		printf '%s\n' "$actual" > "$expected"
		return 0
	fi
	printf '%s\n' "$actual" | diff -u "$expected" - || { echo "golden $name differs"; return 1; }
}
