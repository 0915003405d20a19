#!/bin/sh
# make bench: issue 14's table first (bench/whole_table.sh: portnet's whole process against
# Octave on the same exported models, 62 .. 1012 states, the scaling exponents, RSS against
# the frequencies), the number formatter against printf, then every bench/bench_*.sh with the
# build directory, each printing its own ratios against a baseline measured in the same run:
# bench_sweep.sh (the paper sweep's kernel), bench_vary_memory.sh (peak RSS against the --vary
# steps, up to 10,000), bench_scaling.sh, bench_assembly.sh, and the sparse paths' benches
# (bench_sparse.sh: per-entry responses by KLU; bench_band_modes.sh: modes in a band by
# ARPACK) when they are there: any bench/bench_*.sh joins by its name. The machine's load
# average is printed at the start and at the end: on a shared machine the CPU times are the
# figures to compare, the wall times only what threads and ranks shorten.
BUILD=${1:-build}
cd "$(dirname "$0")/.." || exit 1
echo "== bench/whole_table.sh"
sh bench/whole_table.sh "$BUILD" || exit 1
echo "== bench/numfmt_bench.c"
mkdir -p "$BUILD/bench"
cc -std=c11 -D_POSIX_C_SOURCE=200809L -O2 -Iruntime -Icompiler -Icompiler/cli -o "$BUILD/bench/numfmt_bench" \
	bench/numfmt_bench.c "$BUILD/libpncli.a" "$BUILD/libpncompiler.a" "$BUILD/libportnet.a" -lm -pthread &&
	"$BUILD/bench/numfmt_bench" || exit 1
for b in bench/bench_*.sh; do
	echo "== $b"
	sh "$b" "$BUILD" || exit 1
done
for b in bench_sparse.sh bench_band_modes.sh; do
	[ -f "bench/$b" ] || echo "(bench/$b is not there yet: the sparse paths' rows are skipped)"
done
echo "load average at end: $(cut -d' ' -f1-3 /proc/loadavg)"
