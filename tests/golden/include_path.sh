# The include search path: an include "NAME" is looked for next to the including file, then in
# each -I DIR in order, then in each directory of PORTNET_PATH; the first that exists is read,
# and when none does the error lists every path tried (exit 1). Each place holds a module
# `part` of a different mass, so the inventory says which one was read.
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
fail() { echo "include_path: $*"; exit 1; }
mkdir -p "$dir/project" "$dir/lib1" "$dir/lib2" "$dir/team"
part() { printf 'module part() { body b { mass = %s kg; inertia = diag(1, 1, 1) kg*m^2; port P = (0, 0, 0) m; } port P = b.P; }\n' "$1" > "$2/part.pn"; }
part 2 "$dir/lib1"
part 3 "$dir/lib2"
part 5 "$dir/team"
printf 'include "part.pn";\ninstance p = part();\nclamp p.P;\n' > "$dir/project/top.pn"
mass() { awk '/^  mass / { print $2 }' "$dir/out"; }
unset PORTNET_PATH
"$PORTNET" check "$dir/project/top.pn" > /dev/null 2> "$dir/err"
[ $? -eq 1 ] || fail "an include found nowhere must exit 1"
grep -q "error: cannot find 'part.pn': tried '$dir/project/part.pn' " "$dir/err" || fail "the error names the path tried: $(cat "$dir/err")"
PORTNET_PATH="$dir/nowhere:$dir/alsonot" "$PORTNET" check "$dir/project/top.pn" -I "$dir/empty" > /dev/null 2> "$dir/err"
grep -q "tried '$dir/project/part.pn', '$dir/empty/part.pn', '$dir/nowhere/part.pn', '$dir/alsonot/part.pn' " "$dir/err" ||
	fail "the error lists every path in the search order: $(cat "$dir/err")"
"$PORTNET" check "$dir/project/top.pn" -I "$dir/lib1" > "$dir/out" || fail "-I lib1 not searched"
[ "$(mass)" = 2 ] || fail "-I lib1 read mass $(mass)"
"$PORTNET" check "$dir/project/top.pn" -I "$dir/empty" -I "$dir/lib2" -I "$dir/lib1" > "$dir/out" || fail "-I in order"
[ "$(mass)" = 3 ] || fail "the first -I that has the file wins: read mass $(mass)"
PORTNET_PATH="$dir/empty:$dir/team" "$PORTNET" check "$dir/project/top.pn" > "$dir/out" || fail "PORTNET_PATH not searched"
[ "$(mass)" = 5 ] || fail "PORTNET_PATH read mass $(mass)"
PORTNET_PATH="$dir/team" "$PORTNET" check "$dir/project/top.pn" -I "$dir/lib2/" > "$dir/out" || fail "-I with PORTNET_PATH"
[ "$(mass)" = 3 ] || fail "-I comes before PORTNET_PATH: read mass $(mass)"
part 7 "$dir/project"
PORTNET_PATH="$dir/team" "$PORTNET" check "$dir/project/top.pn" -I "$dir/lib1" > "$dir/out" || fail "the including file's directory"
[ "$(mass)" = 7 ] || fail "the including file's directory comes first: read mass $(mass)"
exit 0
