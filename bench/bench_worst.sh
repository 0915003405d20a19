#!/bin/sh
# Worst-case bounds (portnet worst: attained lower, certified mu upper) at 500 frequencies of the
# isolated RWA on the spacecraft with its ten uncertain params (target: under 10 s on one core),
# and one LFR point per (delta, frequency) against recompiling the netlist at that delta
# (target: at least 100 times faster). docs/ROBUST.md has the figures.
BUILD=${1:-build}
set -e
dir=$BUILD/bench
mkdir -p "$dir"
make --no-print-directory BUILD="$BUILD" "$BUILD/portnet" "$BUILD/libpncompiler.a" "$BUILD/libportnet.a" >/dev/null
cc -std=c11 -D_POSIX_C_SOURCE=200809L -O2 -Iruntime -Icompiler -o "$dir/lfr_bench" bench/lfr_bench.c \
	"$BUILD/libpncompiler.a" "$BUILD/libportnet.a" -lslicot -lklu -lamd -lcolamd -lbtf -lsuitesparseconfig \
	-llapacke -llapack -lblas -lm -pthread
net=netlists/rwa_isolator_on_spacecraft_uncertain.pn
start=$(date +%s.%N)
if [ -x /usr/bin/time ]; then
	/usr/bin/time -f "%U s user, %S s system" -o "$dir/worst.time" "$BUILD/portnet" worst $net --from d --to acc \
		--freq 1:1000:500 -o "$dir/worst.csv" 2> "$dir/worst.err"
else
	"$BUILD/portnet" worst $net --from d --to acc --freq 1:1000:500 -o "$dir/worst.csv" 2> "$dir/worst.err"
	echo "(no /usr/bin/time: CPU time not measured)" > "$dir/worst.time"
fi
end=$(date +%s.%N)
echo "portnet worst, 500 frequencies (+ refined peaks), $(tail -n +2 "$dir/worst.csv" | wc -l) rows, one thread:" \
	"$(awk -v a="$start" -v b="$end" 'BEGIN { printf "%.2f", b - a }') s wall, $(cat "$dir/worst.time") (target: under 10 s)"
cat "$dir/worst.err"
awk -F, 'NR > 1 { n++; if ($4 == "inf") inf++; else if ($4 > 0) { r = $4 / $3; s += r; if (r > m) m = r } }
	END { printf "  upper / lower: mean %.3f, worst %.3f over %d certified rows; %d rows inf\n", s / (n - inf), m, n - inf, inf }' "$dir/worst.csv"
"$dir/lfr_bench" $net
