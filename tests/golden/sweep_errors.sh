# sweep refuses what it cannot compute: a frequency on a pole is an error naming that
# frequency (exit 1, nothing written, never an inf or nan in a file), and so are a group
# the netlist does not have and a channel outside a group; malformed options exit 2.
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
fail() { echo "sweep_errors: $*"; exit 1; }
net=tests/golden/data/msd.pn
"$PORTNET" sweep $net --from F --to acc --freq 3.183098861837907:4:2:lin --param c=0 -o "$dir/pole.csv" 2> "$dir/err"
[ $? -eq 1 ] || fail "a frequency on a pole must exit 1"
grep -q "the frequency 3.183098861838e+00 Hz lies on a pole" "$dir/err" || fail "the pole's frequency must be named: $(cat "$dir/err")"
[ ! -e "$dir/pole.csv" ] || fail "nothing may be written when a point fails"
"$PORTNET" sweep $net --from F --to acc --freq 1:10:3 --peak --param c=0 2> "$dir/err" >/dev/null
[ $? -eq 1 ] && grep -q "3.183098861838e+00 Hz lies on a pole" "$dir/err" || fail "an undamped peak is a pole: $(cat "$dir/err")"
"$PORTNET" sweep $net --from F --to ac --freq 1:2:2 2> "$dir/err"
[ $? -eq 1 ] && grep -q "no output 'ac' in the netlist; did you mean 'acc'?" "$dir/err" || fail "unknown group: $(cat "$dir/err")"
"$PORTNET" sweep $net --from F --to acc --freq 1:2:2 --channel 7,1 2> "$dir/err"
[ $? -eq 1 ] && grep -q "input 'F' has 6 channels" "$dir/err" || fail "channel out of range: $(cat "$dir/err")"
for bad in "--freq 1:2" "--freq 0:2:3" "--freq 1:2:0" "--freq 1:2:3:cubic" "--freq 2:1:3"; do
	"$PORTNET" sweep $net --from F --to acc $bad 2> /dev/null
	[ $? -eq 2 ] || fail "$bad must exit 2"
done
"$PORTNET" sweep $net --from F --to acc --freq 1:2:3 --channel 1 2> /dev/null
[ $? -eq 2 ] || fail "--channel 1 must exit 2"
"$PORTNET" sweep $net --from F --to acc --freq 1:2:3 --sigma --channel 1,1 2> /dev/null
[ $? -eq 2 ] || fail "--sigma with --channel must exit 2"
"$PORTNET" sweep $net --from F --freq 1:2:3 2> /dev/null
[ $? -eq 2 ] || fail "a sweep without --to must exit 2"
"$PORTNET" sweep $net --from F --to acc --freq 1:2:3 --peak --worst 2> "$dir/err"
[ $? -eq 2 ] && grep -q "worst needs --peak and --vary" "$dir/err" || fail "--worst without --vary must exit 2: $(cat "$dir/err")"
"$PORTNET" sweep $net --from F --to acc --freq 1:2:3 --vary c=0.2:0.1:0.4 --worst 2> /dev/null
[ $? -eq 2 ] || fail "--worst without --peak must exit 2"
# the worst point's plot is drawn after the job's results are gone (ASan caught a stack read)
"$PORTNET" sweep $net --from F --to acc --freq 1:10:30 --peak --vary c=0.2:0.1:0.4 --worst --plot "$dir/worst.svg" > /dev/null \
	&& [ -s "$dir/worst.svg" ] || fail "--worst --plot must draw the figure"
"$PORTNET" campbell $net 2> /dev/null
[ $? -eq 2 ] || fail "campbell without --vary must exit 2"
"$PORTNET" sweep $net --from F --to acc --freq 1:2:3 --threads 0 2> /dev/null
[ $? -eq 2 ] || fail "--threads 0 must exit 2"
exit 0
