#!/bin/sh
# Modes in a band of big models (issue 14, item 3): chains of 300, 1500 and 9996 states
# (bench/gen_netlists.sh --chain: lightly damped, every bending frequency a double
# eigenvalue), the band 5 .. 6 Hz, by pn_modes_band's shift-invert Arnoldi (ARPACK with KLU)
# and, up to 1500 states, by dgeevx on the whole model for the time and the comparison (the
# same count, frequencies and dampings mode by mode). Prints one row per chain (bench/band_modes.c)
# and the whole process of `portnet modes --band 5:6` on the biggest (goal: under 10 s).
# Runs alone: sh bench/bench_band_modes.sh [BUILD]. Not for loops: dgeev at 1500 states takes
# tens of seconds.
BUILD=${1:-build}
set -e
dir=$BUILD/bench/band
mkdir -p "$dir"
libs=$(sed -n 's/^LDLIBS  *:= //p' Makefile)
cc -std=c11 -D_POSIX_C_SOURCE=200809L -O2 -Iruntime -Icompiler -Icompiler/cli -o "$dir/band_modes" \
	bench/band_modes.c "$BUILD/libpncli.a" "$BUILD/libpncompiler.a" "$BUILD/libportnet.a" $libs
sh bench/gen_netlists.sh --chain "$dir" 300 1500 9996
for s in 300 1500 9996; do
	"$dir/band_modes" "$dir/chainr_$s.pn" 5 6 1500
done
/usr/bin/time -f '%e %U %M' -o "$dir/time" "$BUILD/portnet" modes "$dir/chainr_9996.pn" --band 5:6 -o "$dir/modes.txt"
read -r wall user rss < "$dir/time"
printf 'whole process: portnet modes chainr_9996.pn --band 5:6: %s s wall, %s s user, %s MB, %s modes\n' \
	"$wall" "$user" "$((rss / 1024))" "$(($(wc -l < "$dir/modes.txt") - 1))"
