#!/bin/sh
# Assembly cost against netlist size: chains and many-wheel hubs of 10, 100 and 1000
# elements. The dense LFT route (cubic in the signal count) runs as the baseline up to 100.
BUILD=${1:-build}
set -e
dir=$BUILD/bench
mkdir -p "$dir"
sh bench/gen_netlists.sh "$dir" 10 100 1000
cc -std=c11 -D_POSIX_C_SOURCE=200809L -O2 -Iruntime -Icompiler -I"$BUILD/gen" -o "$dir/assemble_time" \
	bench/assemble_time.c "$BUILD/libpncompiler.a" "$BUILD/libportnet.a" -lslicot -llapacke -llapack -lblas -lm
for kind in chain wheels; do
	for n in 10 100 1000; do
		extra=
		[ "$n" -le 100 ] && extra=--lft
		"$dir/assemble_time" "$dir/${kind}_$n.pn" $extra
	done
done
