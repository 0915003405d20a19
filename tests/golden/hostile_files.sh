# Files as an attacker (or an unlucky user) names them (issue 17): an output that is an input
# of the run under another name (a hard link, a symbolic link, ./ and ..), a write-protected
# output, FIFOs as input and output, and a run killed while its output is half written. The
# exact messages at a netlist field are in tests/errors/hostile_*_is_*; here: nothing is
# written, the inputs stay byte for byte, nothing blocks (every run under `timeout`), and no
# temporary file is left behind.
case $PORTNET in /*) ;; *) PORTNET=$(pwd)/$PORTNET ;; esac
root=$(pwd)
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
fail() { echo "hostile_files: $*"; exit 1; }
cd "$dir" || exit 1
cp "$root/netlists/rwa.pn" "$root/netlists/rwa_module.pn" .
cp rwa.pn rwa.orig
cp rwa_module.pn module.orig
ln rwa.pn hard.pn
ln -s rwa_module.pn soft.pn
mkdir sub
unchanged() {
	cmp -s rwa.pn rwa.orig && cmp -s rwa_module.pn module.orig || fail "an input was changed by: $*"
	[ -z "$(ls -a | grep '\.tmp\.')" ] || fail "a temporary was left by $*: $(ls -a)"
}
refused() {   # WHAT-THE-MESSAGE-SAYS COMMAND...
	want=$1
	shift
	timeout 20 "$PORTNET" "$@" > out 2> err
	status=$?
	[ $status -eq 1 ] || fail "$* must exit 1, got $status: $(cat err)"
	grep -q -- "$want" err || fail "$*: no message saying '$want': $(cat err)"
	unchanged "$@"
}
# the netlist, by its own name, through ./ and a folder, a hard link, a symbolic link
refused "'rwa.pn' is an input of this run" export rwa.pn --format m -o rwa.pn
refused "is the same file as 'rwa.pn'" export rwa.pn --format m -o sub/../rwa.pn
refused "is the same file as 'rwa.pn'" export rwa.pn --format json -o "$dir/hard.pn"
refused "is the same file as 'rwa_module.pn'" modes rwa.pn -o soft.pn
refused "is the same file as 'rwa.pn'" check rwa.pn -o hard.pn
# a plot over an input: refused before anything, so the CSV is not written either
refused "--plot './rwa_module.pn' is the same file" campbell rwa.pn --vary Omega=0Hz:50Hz:100Hz -o c.csv --plot ./rwa_module.pn
[ ! -e c.csv ] || fail "campbell wrote its CSV although its plot was refused"
# emit-c: DIR/NAME.c is the netlist (a hard link): neither file is written
ln rwa.pn model.c
refused "-o 'model.c' is the same file as 'rwa.pn'" emit-c rwa.pn -o model
[ ! -e model.h ] || fail "emit-c wrote model.h although model.c was refused"
rm model.c
# a write-protected output is not replaced (checked on the mode bits, so for root too)
echo keep > protected.csv
chmod 444 protected.csv
refused "'protected.csv' is write-protected" modes rwa.pn --format csv -o protected.csv
[ "$(cat protected.csv)" = keep ] || fail "the write-protected output was replaced"
# through a symbolic link the file it leads to is replaced and the link stays (as -o
# /dev/stdout with standard output redirected to a file must leave /dev alone)
echo old > target.csv
ln -s ../target.csv sub/link.csv
"$PORTNET" modes rwa.pn --format csv -o sub/link.csv 2> err || fail "-o through a link failed: $(cat err)"
[ -L sub/link.csv ] && [ "$(readlink sub/link.csv)" = ../target.csv ] || fail "the link was replaced"
grep -q '^mode,freq_hz' target.csv || fail "the file the link leads to was not written"
rm sub/link.csv target.csv
# FIFOs: as the netlist, as an include, as a compare input: refused without waiting for a
# writer; as an output nobody reads: refused without waiting for a reader
mkfifo fifo.pn fifo.csv
refused "'fifo.pn': it is a FIFO, not a regular file" check fifo.pn
printf 'include "fifo.pn";\n' > includes_fifo.pn
refused "'fifo.pn': it is a FIFO, not a regular file" check includes_fifo.pn
refused "'fifo.csv': it is a FIFO, not a regular file" compare fifo.csv fifo.csv
refused "a FIFO that no process is reading" modes rwa.pn -o fifo.csv
refused "character device, not a regular file" compare /dev/zero /dev/zero
# a FIFO that a process reads is a pipe, written as -o - would be
( timeout 20 cat fifo.csv > from_fifo ) &
reader=$!
timeout 20 "$PORTNET" modes rwa.pn --format csv -o fifo.csv 2> err || fail "writing to a read FIFO failed: $(cat err)"
wait $reader
"$PORTNET" modes rwa.pn --format csv -o direct.csv
cmp -s from_fifo direct.csv || fail "the FIFO's reader did not get the output"

# Killed mid-output. modes --vary writes its CSV while the later models compile.
long="modes rwa.pn --vary Omega=0Hz:0.02Hz:100Hz --force --format csv -o killed.csv"
# The named temporary (where O_TMPFILE is missing; forced here): SIGTERM, SIGHUP, SIGPIPE
# remove it (the signal handler), and the run dies of the signal. (SIGINT and SIGQUIT take the
# same handler, but a background job of a script starts with them ignored, and portnet leaves
# an ignored signal ignored.)
for sig in TERM HUP PIPE; do
	PORTNET_NAMED_TEMPS=1 "$PORTNET" $long 2> err &
	pid=$!
	for i in $(seq 200); do
		ls -a | grep -q '^killed\.csv\.tmp\.' && break
		sleep 0.05
	done
	ls -a | grep -q '^killed\.csv\.tmp\.' || { kill -KILL $pid; fail "no named temporary appeared: $(ls -a)"; }
	kill -$sig $pid
	{ wait $pid; } 2> /dev/null
	status=$?
	[ $status -gt 128 ] || fail "SIG$sig: the run must die of the signal, exit $status: $(cat err)"
	[ ! -e killed.csv ] && [ -z "$(ls -a | grep '\.tmp\.')" ] || fail "SIG$sig left files behind: $(ls -a)"
done
# The nameless temporary (O_TMPFILE, Linux): not even SIGKILL leaves it. It is seen open in
# /proc/PID/fd as "FOLDER/#INODE (deleted)". (A filesystem without O_TMPFILE gets the named
# temporary instead, which SIGKILL would leave: then this part is skipped, and says so.)
if [ -d /proc/self/fd ]; then
	"$PORTNET" $long 2> err &
	pid=$!
	seen=
	for i in $(seq 200); do
		for fd in /proc/$pid/fd/*; do
			case $(readlink "$fd" 2>/dev/null) in "$dir"/*"(deleted)") seen=$fd ;; esac
		done
		[ -n "$seen" ] && break
		ls -a | grep -q '^killed\.csv\.tmp\.' && break
		sleep 0.05
	done
	kill -KILL $pid
	{ wait $pid; } 2> /dev/null
	if [ -n "$seen" ]; then
		[ ! -e killed.csv ] && [ -z "$(ls -a | grep '\.tmp\.')" ] || fail "SIGKILL left files behind: $(ls -a)"
	else
		echo "hostile_files: no O_TMPFILE on $dir: SIGKILL not tried" >&2
		rm -f killed.csv.tmp.*
	fi
fi
unchanged "the whole script"
exit 0
