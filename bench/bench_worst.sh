#!/bin/sh
# Worst-case bounds (portnet worst: attained lower, certified mu upper) at 500 frequencies of the
# isolated RWA on the spacecraft with its ten uncertain params (issue 13's target: under 10 s on
# one core), the same with --refine on 25 frequencies (the mu route: tighter, dearer), Monte Carlo
# (1000 samples at 500 frequencies, 1 thread), and one LFR point per (delta, frequency) against
# recompiling the netlist at that delta (target: at least 100 times faster). CPU seconds (user +
# system of the one process: the machine is shared, wall time is not a measure there).
# docs/ROBUST.md has the figures.
BUILD=${1:-build}
set -e
dir=$BUILD/bench
mkdir -p "$dir"
make --no-print-directory BUILD="$BUILD" "$BUILD/portnet" "$BUILD/libpncompiler.a" "$BUILD/libportnet.a" >/dev/null
cc -std=c11 -D_POSIX_C_SOURCE=200809L -O2 -Iruntime -Icompiler -o "$dir/lfr_bench" bench/lfr_bench.c \
	"$BUILD/libpncompiler.a" "$BUILD/libportnet.a" -lslicot -lklu -lamd -lcolamd -lbtf -lsuitesparseconfig \
	-llapacke -llapack -lblas -lm -pthread
net=netlists/rwa_isolator_on_spacecraft_uncertain.pn
cpu() {   # $1 name, then the command: prints "NAME: U s user + S s system"
	name=$1; shift
	if [ -x /usr/bin/time ]; then
		/usr/bin/time -f "%U %S" -o "$dir/time" "$@" 2> "$dir/$name.err" > /dev/null
		awk -v n="$name" '{ printf "%s: %.2f s CPU (%.2f user + %.2f system)\n", n, $1 + $2, $1, $2 }' "$dir/time"
	else
		"$@" 2> "$dir/$name.err" > /dev/null
		echo "$name: (no /usr/bin/time: CPU time not measured)"
	fi
}
gaps() {   # $1 csv: upper / lower over the rows
	awk -F, 'NR > 1 { n++; if ($4 == "inf") inf++; else { r = $4 / $3; s += r; if (r > m) m = r } }
		END { printf "  %d rows: upper / lower mean %.3f, worst %.3f over the certified ones; %d inf\n", n, s / (n - inf), m, inf }' "$1"
}
cpu "worst, 500 frequencies" "$BUILD/portnet" worst $net --from d --to acc --freq 1:1000:500 -o "$dir/worst.csv"
grep "^portnet: worst:" "$dir/worst, 500 frequencies.err" | sed 's/^/  /'
gaps "$dir/worst.csv"
cpu "worst --refine, 25 frequencies" "$BUILD/portnet" worst $net --from d --to acc --freq 1:1000:25 --refine -o "$dir/refine.csv"
gaps "$dir/refine.csv"
cpu "mc, 1000 samples x 500 frequencies, 1 thread" "$BUILD/portnet" mc $net --from d --to acc --freq 1:1000:500 \
	--samples 1000 --threads 1 -o "$dir/mc.csv"
"$dir/lfr_bench" $net
