#!/bin/sh
# Frequency-sweep benchmark (issue 4): sigma_max(d -> acc) of the isolated RWA on the flexible
# spacecraft, 2000 log-spaced frequencies from 1 Hz to 1 kHz x 41 wheel speeds (10 .. 50 Hz).
# Prints wall time and microseconds per point of pn_fr (the modal path when the eigenvector
# basis is well conditioned, as here, else the balanced Hessenberg path) on 1 and on 2
# threads, of the Hessenberg path alone, and, in the same run, the ratios against the
# dense-LU path and the largest relative difference from it (goal 1e-9). When octave-cli with the control package is
# installed, the same sweep by Octave's sigma() on the exported models gives the ratio the
# issue asks for (goal: at least 20x faster single-threaded); otherwise that part is skipped.
BUILD=${1:-build}
set -e
dir=$BUILD/bench
mkdir -p "$dir"
net=netlists/rwa_isolator_on_spacecraft.pn
cc -std=c11 -D_POSIX_C_SOURCE=200809L -O2 -Iruntime -Icompiler -Icompiler/cli -o "$dir/sweep_bench" \
	bench/sweep_bench.c "$BUILD/libpncli.a" "$BUILD/libpncompiler.a" "$BUILD/libportnet.a" -lslicot -lklu -lamd -lcolamd -lbtf -lsuitesparseconfig -llapacke -llapack -lblas -lm -pthread
"$dir/sweep_bench" "$net" 2000 2 | tee "$dir/sweep_bench.txt"
if ! command -v octave-cli > /dev/null 2>&1 || ! octave-cli --no-gui --eval "pkg load control" > /dev/null 2>&1; then
	echo "octave-cli with the control package is not installed: the Octave sigma() comparison is skipped"
	exit 0
fi
speed=10
while [ $speed -le 50 ]; do
	"$BUILD/portnet" export "$net" --format m --from d --to acc --param Omega=$speed -o "$dir/model_$speed.m"
	speed=$((speed + 1))
done
per_point() {
	awk -v line="$1" '$0 ~ line { for (i = 2; i <= NF; i++) if ($i == "us/point") print $(i - 1) }' "$dir/sweep_bench.txt"
}
us=$(per_point '^pn_fr .*, 1 thread')
us_all=$(per_point '^all .*, 1 thread')
octave-cli --no-gui --eval "
  pkg load control; w = 2 * pi * logspace(0, 3, 2000); t = 0;
  for s = 10:50
    run(sprintf('$dir/model_%d.m', s)); sys = ss(A, B, C, D);
    tic; sv = sigma(sys, w); t = t + toc;
  end
  per = 1e6 * t / (41 * 2000);
  printf('octave sigma()       : %8.3f s  %7.2f us/point  (portnet 1 thread is %.1fx faster on sigma_max, %.1fx on all singular values)\n', t, per, per / $us, per / $us_all);"
