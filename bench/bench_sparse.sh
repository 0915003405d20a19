#!/bin/sh
# Per-entry responses at realistic sizes (issue 14, item 1): for models of about 212, 512 and
# 1012 states, two families from bench/gen_netlists.sh:
#   chain      (--chain: 204, 516, 1008 states): sparse A, block tridiagonal
#   appendage  (--appendage: 212, 512, 1012 states): a free hub with one appendage of 100 ..
#              500 modes and the RWA; A half dense (the hub's inversion couples every mode)
# prints, per model and path of pn_fr (bench/fr_paths.c: dense direct LU, sparse direct LU by
# KLU, the rule's choice, modal/auto, Hessenberg): setup, microseconds per point (200 log
# frequencies 1 Hz .. 1 kHz; the dense LU on a tenth of them) and the largest relative
# difference of an entry from the dense direct path's; then the whole process of
# `portnet sweep --channel 1,1` (200 frequencies, 1 thread) and, when octave-cli with the
# control package is installed, Octave's freqresp() on the same exported channel (CPU seconds,
# as fr_paths times; Octave's exit noise goes to octave.err); last, the
# exponent p of cost per point ~ nnz(A)^p fitted per family and path (least squares on logs).
# Runs alone: sh bench/bench_sparse.sh [BUILD]. Not for loops: minutes on a quiet machine.
BUILD=${1:-build}
set -e
dir=$BUILD/bench/sparse
mkdir -p "$dir"
libs=$(sed -n 's/^LDLIBS  *:= //p' Makefile)
cc -std=c11 -D_POSIX_C_SOURCE=200809L -O2 -Iruntime -Icompiler -Icompiler/cli -o "$dir/fr_paths" \
	bench/fr_paths.c "$BUILD/libpncli.a" "$BUILD/libpncompiler.a" "$BUILD/libportnet.a" $libs
sh bench/gen_netlists.sh --chain "$dir" 204 516 1008
sh bench/gen_netlists.sh --appendage "$dir" 100 250 500
octave=
if command -v octave-cli > /dev/null 2>&1 && octave-cli --no-gui --eval "pkg load control" > /dev/null 2>&1; then
	octave=yes
else
	echo "octave-cli with the control package is not installed: the Octave freqresp() rows are skipped"
fi
: > "$dir/rows.txt"
run() {   # FAMILY FILE IN OUT
	"$dir/fr_paths" "$2" "$3" "$4" 200 20 | sed "s/^/$1 /" | tee -a "$dir/rows.txt"
	/usr/bin/time -f '%e %U %M' -o "$dir/time" "$BUILD/portnet" sweep "$2" --from "$3" --to "$4" \
		--freq 1:1000:200 --channel 1,1 --threads 1 -o "$dir/out.csv"
	read -r wall user rss < "$dir/time"
	printf '%s whole process: portnet sweep --channel 1,1, 200 freq, 1 thread: %s s wall, %s s CPU (user), %s MB\n' \
		"$1 $(basename "$2" .pn)" "$wall" "$user" "$((rss / 1024))"
	if [ -n "$octave" ]; then
		"$BUILD/portnet" export "$2" --format m --from "$3" --to "$4" -o "$dir/model.m"
		octave-cli --no-gui --eval "
		  pkg load control; run('$dir/model.m'); sys = ss(A, B(:, 1), C(1, :), D(1, 1));
		  w = 2 * pi * logspace(0, 3, 200); t0 = cputime; H = freqresp(sys, w); t = cputime - t0;
		  printf('%s octave freqresp(), one channel, 200 freq: %.2f s CPU (%.0f us/point)\n', '$1 $(basename "$2" .pn)', t, 1e6 * t / 200);" \
			2> "$dir/octave.err"
	fi
}
for s in 204 516 1008; do run chain "$dir/chainr_$s.pn" f tip; done
for s in 212 512 1012; do run appendage "$dir/spacecraft_$s.pn" d acc; done
echo "cost per point ~ nnz(A)^p, least squares on logs over the three sizes:"
awk '{ fam = $1; path = $7; for (i = 1; i <= NF; i++) { if ($i == "nnz(A)") z = $(i + 1); if ($i == "us_per_point") u = $(i + 1) }
       k = fam " " path; n[k]++; x = log(z); y = log(u); sx[k] += x; sy[k] += y; sxx[k] += x * x; sxy[k] += x * y }
     END { for (k in n) if (n[k] >= 2) printf "  %-28s p = %.2f\n", k, (n[k] * sxy[k] - sx[k] * sy[k]) / (n[k] * sxx[k] - sx[k] * sx[k]) }' \
	"$dir/rows.txt" | sort
