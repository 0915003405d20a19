#!/bin/sh
# make bench: runs every bench/bench_*.sh with the build directory; each prints its own
# ratios against a baseline measured in the same run.
BUILD=${1:-build}
cd "$(dirname "$0")/.." || exit 1
for b in bench/bench_*.sh; do
	echo "== $b"
	sh "$b" "$BUILD" || exit 1
done
