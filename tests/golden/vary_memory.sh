# A --vary sweep's memory does not grow with its steps (issue 11): each step compiles into a
# scratch arena released after it. The peak resident set (GNU time's %M) of modes, sweep and
# campbell --vary on the spring-mass of data/msd.pn at 2000 steps must stay within twice
# that at 10 steps. Measured: 1.0x (modes), 1.15x (sweep), 1.3x (campbell: it keeps every
# step's tracked points) after; 14x, 17x and 14x before, when nothing was freed between steps
# (about 50 kB a step on this small model, 0.26 MB on netlists/rwa_on_spacecraft.pn).
# Skipped under ASan (its quarantine keeps freed memory) and inside `make valgrind`.
[ -n "$VALGRIND_INNER" ] && exit 0
if grep -q __asan_init "$PORTNET" 2>/dev/null; then exit 0; fi
[ -x /usr/bin/time ] || { echo "vary_memory: needs GNU time (/usr/bin/time, scripts/deps.sh)"; exit 1; }
net=tests/golden/data/msd.pn
out=$(mktemp)
trap 'rm -f "$out"' EXIT

# peak KB of a run of CMD with n steps of c (0.1 N*s/m up by 0.0001 N*s/m)
peak_kb() {
	stop=$(awk -v n=$2 'BEGIN { printf "%.4f", 0.1 + (n - 1) * 0.0001 }')
	case $1 in
	modes) set -- modes $net ;;
	sweep) set -- sweep $net --from F --to acc --freq 1:10:3 ;;
	campbell) set -- campbell $net ;;
	esac
	/usr/bin/time -f %M -o "$out" "$PORTNET" "$@" --vary "c=0.1:0.0001:$stop" --force > /dev/null \
		|| { echo "vary_memory: $* failed"; return 1; }
	tail -n 1 "$out"
}

for cmd in modes sweep campbell; do
	small=$(peak_kb $cmd 10) && large=$(peak_kb $cmd 2000) || exit 1
	[ "$large" -le $((2 * small)) ] || { echo "vary_memory: $cmd --vary peaks at $large kB at 2000 steps, $small kB at 10"; exit 1; }
done
exit 0
