# portnet --help and portnet CMD --help are printed from the one table that parsing reads
# (compiler/cli/main.c). This case checks that both exit 0; that docs/portnet.1 lists under each
# command exactly the options that command takes; that README.md's command list names every
# command and only options it takes; and that every command refuses an option it does not take
# (exit 2, naming the command).
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
fail() { echo "help: $*"; exit 1; }
"$PORTNET" --help > "$dir/usage" || fail "portnet --help must exit 0"
commands=$(sed -n '/^commands:/,/^$/p' "$dir/usage" | awk 'NF && !/^commands:/ {print $1}')
[ "$(echo $commands | wc -w)" -ge 10 ] || fail "portnet --help lists too few commands: $commands"
all=""
for c in $commands; do
	"$PORTNET" $c --help > "$dir/$c.help" || fail "portnet $c --help must exit 0"
	head -1 "$dir/$c.help" | grep -q "^usage: portnet $c " || fail "portnet $c --help: $(head -1 "$dir/$c.help")"
	sed -n '/^options:/,$p' "$dir/$c.help" | awk '/^  -/ {print $1}' | sort > "$dir/$c.opts"
	all="$all $(cat "$dir/$c.opts")"
	# The man page: the .TP entry whose tag starts with \fBCMD\fR, up to the next .TP or .SH.
	awk -v tag="\\\\fB$c\\\\fR" '/^\.(TP|SH)/ {on = 0; tp = /^\.TP/; next}
		tp {on = index($0, tag) == 1; tp = 0} on' docs/portnet.1 > "$dir/$c.man"
	[ -s "$dir/$c.man" ] || fail "docs/portnet.1 has no entry for '$c'"
	head -1 "$dir/$c.man" | grep -o '\\-\\-[a-z-]*\|\\-o\|\\-I' | tr -d '\\' | sort -u > "$dir/$c.manopts"
	diff "$dir/$c.opts" "$dir/$c.manopts" > "$dir/diff" ||
		fail "docs/portnet.1's synopsis of '$c' and 'portnet $c --help' differ (< help, > man): $(cat "$dir/diff")"
	line=$(awk '/^## / {on = /^## Commands/} on && /^portnet /' README.md | grep "^portnet  *$c ")
	[ -n "$line" ] || fail "README.md's command list has no 'portnet $c'"
	for o in $(printf '%s\n' "$line" | grep -oE -- '(^|[^a-zA-Z])--?[a-z][-a-z]*' | sed 's/^[^-]*//'); do
		grep -qx -- "$o" "$dir/$c.opts" || fail "README.md lists $o for '$c', which does not take it"
	done
done
# Every command refuses an option another command takes and it does not.
for c in $commands; do
	for o in $(printf '%s\n' $all | sort -u); do
		grep -qx -- "$o" "$dir/$c.opts" && continue
		"$PORTNET" $c "$o" tests/golden/data/msd.pn > /dev/null 2> "$dir/err"
		[ $? -eq 2 ] || fail "portnet $c $o must exit 2"
		grep -q "^portnet: '$c' does not take $o; its options: " "$dir/err" || fail "portnet $c $o: $(cat "$dir/err")"
	done
done
# An option's value missing at the end, or given to a flag.
"$PORTNET" sweep tests/golden/data/msd.pn --from 2> "$dir/err"
[ $? -eq 2 ] && grep -q "^portnet: --from needs a value (--from IN)" "$dir/err" || fail "--from at the end: $(cat "$dir/err")"
"$PORTNET" sweep tests/golden/data/msd.pn --sigma=yes 2> "$dir/err"
[ $? -eq 2 ] && grep -q "^portnet: --sigma takes no value, got '--sigma=yes'" "$dir/err" || fail "--sigma=yes: $(cat "$dir/err")"
exit 0
