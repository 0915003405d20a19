#!/bin/sh
# Worst-case gain bounds per frequency point on a structure of the paper's size (n = 30, 8
# repeated real parameters, a 3 x 3 channel), 500 points of a smooth path, against one Fu
# evaluation measured in the same run, and the own mu search against SLICOT's AB13MD.
BUILD=${1:-build}
set -e
dir=$BUILD/bench
mkdir -p "$dir"
make --no-print-directory BUILD="$BUILD" "$BUILD/libportnet.a" >/dev/null
cc -std=c11 -D_POSIX_C_SOURCE=200809L -O2 -Iruntime -o "$dir/mu_bench" bench/mu_bench.c \
	"$BUILD/libportnet.a" -lslicot -lklu -lamd -lcolamd -lbtf -lsuitesparseconfig -llapacke -llapack -lblas -lm
"$dir/mu_bench"
