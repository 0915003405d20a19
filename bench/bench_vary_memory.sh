#!/bin/sh
# Peak memory of a --vary sweep against its number of steps (issue 11): each step compiles
# into a scratch arena released after it, and sweep builds and sweeps its models a batch at a
# time, so the peak resident set should not grow with the steps beyond the results kept for
# the output (16 bytes a step for the values, for sweep its rows, for campbell its tracked
# points). Measures modes, sweep (10 frequencies: the results are small) and campbell --vary
# on netlists/rwa_on_spacecraft.pn (30 states) at 10, 1000 and 10000 steps of the wheel
# speed (--force past the soft limit of 1000) with GNU time's %M (maximum resident set, KB),
# and prints each against its own 10-step figure. Before the scratch arenas: 259 MB for
# modes and 324 MB for sweep at 1000 steps, 2.5 GB and 3.2 GB at 10000.
BUILD=${1:-build}
PORTNET=$BUILD/portnet
net=netlists/rwa_on_spacecraft.pn
TIME=/usr/bin/time
[ -x $TIME ] || { echo "bench_vary_memory: needs GNU time ($TIME; scripts/deps.sh installs it)"; exit 1; }
out=$(mktemp)
trap 'rm -f "$out"' EXIT

# peak KB of PORTNET ARGS..., its output discarded; exits on a failing run
peak_kb() {
	$TIME -f %M -o "$out" "$PORTNET" "$@" --force > /dev/null || { echo "bench_vary_memory: failed: $*"; exit 1; }
	tail -n 1 "$out"
}

for cmd in modes sweep campbell; do
	base=
	for n in 10 1000 10000; do
		vary="Omega=10Hz:0.001Hz:$(awk -v n=$n 'BEGIN { printf "%.3f", 10 + (n - 1) * 0.001 }')Hz"
		start=$(date +%s.%N)
		case $cmd in
		modes) kb=$(peak_kb modes $net --vary "$vary") ;;
		sweep) kb=$(peak_kb sweep $net --from d --to acc --freq 1:1000:10 --vary "$vary") ;;
		campbell) kb=$(peak_kb campbell $net --vary "$vary" --band 50:300) ;;
		esac
		[ -n "$base" ] || base=$kb
		awk -v c=$cmd -v n=$n -v kb=$kb -v base=$base -v t0=$start -v t1=$(date +%s.%N) 'BEGIN {
			printf "%-8s --vary %5d steps: peak RSS %7.1f MB  (%.2fx the 10-step run)  %6.2f s\n",
			       c, n, kb / 1024, kb / base, t1 - t0 }'
	done
done
