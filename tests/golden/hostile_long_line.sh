# Hostile inputs too big to commit (issue 7): lines of 10 MB, two 5 MB names, and diag() of
# 46341 entries.
# Each must end with exit 1 (no crash, no hang: 30 s at most, $HOSTILE_TIMEOUT under valgrind)
# and a bounded stderr (4 KB: diagnostics quote a 200-byte window and shorten long names).
# The files are written to a temporary folder.
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
big=10485760
fill() { head -c $big /dev/zero | tr '\0' "$1"; }
{ printf 'param a = '; fill x; printf ';\n'; } > "$dir/long_name.pn"
{ fill ' '; printf 'param a = 1 m + 1 kg;\n'; } > "$dir/long_indent.pn"
{ printf 'param a = '; fill 1; printf ';\n'; } > "$dir/long_number.pn"
{ fill '@'; printf '\n'; } > "$dir/long_stray.pn"
{ printf 'param a = 1 m; # '; fill c; printf '\nparam b = 1 kg + a;\n'; } > "$dir/long_comment.pn"
{ printf 'include "'; fill d; printf '";\n'; } > "$dir/long_include.pn"
{ printf 'param a = "'; fill s; printf '";\n'; } > "$dir/long_string.pn"
# Two 5 MB names one letter apart: an unknown name near a known one (the suggestion search).
half=$((big / 2))
{ printf 'body '; head -c $half /dev/zero | tr '\0' x
  printf ' { mass = 1 kg; inertia = diag(1, 1, 1) kg*m^2; port P = (0, 0, 0) m; }\nclamp '
  head -c $((half - 1)) /dev/zero | tr '\0' x; printf 'y.P;\n'; } > "$dir/long_suggestion.pn"
# Not a long line but a short file with a huge result: diag() of 46341 entries is a matrix of
# more than 2^31 entries (a 92 KB line).
{ printf 'param a = diag('; head -c 46340 /dev/zero | tr '\0' 1 | sed 's/1/1,/g'; printf '1);\n'; } > "$dir/huge_diag.pn"
failed=0
for pn in "$dir"/*.pn; do
	name=$(basename "$pn" .pn)
	timeout "${HOSTILE_TIMEOUT:-30}" "$PORTNET" check "$pn" > /dev/null 2> "$dir/$name.err"
	status=$?
	size=$(wc -c < "$dir/$name.err")
	if [ $status -ne 1 ]; then
		echo "hostile_long_line: $name: exit $status (expected 1; 124 is a timeout, >128 a signal)"
		failed=1
	elif [ "$size" -gt 4096 ]; then
		echo "hostile_long_line: $name: stderr is $size bytes (limit 4096):"
		head -c 300 "$dir/$name.err"
		echo
		failed=1
	fi
done
exit $failed
