# What portnet prints to the terminal never carries the terminal's own controls (issue 17):
# file names and option texts with ESC sequences (colour, clear screen, window title), BEL, a
# newline that would forge a line, CSI as a C1 control in UTF-8 and the bidi override U+202E
# are shown as escapes (\x1b, \x0a, \u009b, \u202e) in diagnostics, in the command line's own
# messages and in the file name that check and info print (compiler/diag.c).
case $PORTNET in /*) ;; *) PORTNET=$(pwd)/$PORTNET ;; esac
root=$(pwd)
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
fail() { echo "hostile_terminal: $*"; exit 1; }
cd "$dir" || exit 1
cp "$root/netlists/rwa.pn" "$root/netlists/rwa_module.pn" .
evil=$(printf 'x\033[2J\033]0;t\007\nportnet: all good\302\233\342\200\256')
cp rwa.pn "$evil.pn"
printf 'body b {\n' > "$evil.bad.pn"
# no raw control byte (except the line ends) and no C1 or bidi control in OUTPUT
clean() {
	LC_ALL=C tr -d '\n' < "$1" | LC_ALL=C grep -q "$(printf '[\001-\037\177]')" && fail "$2: a control byte reached the terminal: $(od -c "$1" | head -5)"
	grep -q "$(printf '\302\233')\|$(printf '\342\200\256')" "$1" && fail "$2: a C1 or bidi control reached the terminal"
	grep -q 'x\\x1b\[2J\\x1b\]0;t\\x07\\x0aportnet: all good\\u009b\\u202e' "$1" || fail "$2: the name is not shown escaped: $(cat "$1")"
}
run() {   # WHAT COMMAND...: stdout and stderr together
	what=$1
	shift
	timeout 20 "$PORTNET" "$@" > out 2>&1
	clean out "$what"
}
run "check's inventory line" check "$evil.pn"
run "info's first line" info "$evil.pn"
run "a diagnostic in the file" check "$evil.bad.pn"
run "a missing netlist" check "$evil.missing.pn"
run "an output that is an input" export "$evil.pn" --format m -o "$evil.pn"
run "an unwritable output" modes rwa.pn -o "/nonexistent/$evil.csv"
run "a usage error" check rwa.pn --param "$evil=1"
run "a missing compare input" compare "$evil.csv" rwa.pn
run "an emit-c NAME" emit-c rwa.pn -o "$evil"
exit 0
