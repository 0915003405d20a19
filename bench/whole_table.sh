#!/bin/sh
# Issue 14's table, in one run (bench/run.sh calls this first): the whole process of portnet
# (compile, sweep, format, write: the command as a user runs it) against Octave's control
# package on the same exported models, compute only, both single-threaded (OpenBLAS and
# Octave with one thread). Rows:
#   the paper sweep (rwa_isolator_on_spacecraft, 2000 log freq x 41 wheel speeds): --sigma (all
#     singular values) and --sigma-max, on 1 and 2 threads and on 2 MPI ranks (make MPI=1),
#     against Octave's sigma();
#   the big models of bench/gen_appendage.sh at 62, 212, 512 and 1012 states, 200 frequencies:
#     --channel 4,4 against freqresp of that channel, --sigma against sigma(), and the fitted
#     exponent b of cost per point ~ states^b for each path;
#   peak RSS of a sweep written to a file against its number of frequencies (the --vary steps:
#     bench_vary_memory.sh, which run.sh runs after this).
# Times: CPU (user + system) of the process, and wall; the machine is shared, so the load
# average is printed with the figures and the CPU times are the ones to compare; wall time
# is what threads and ranks shorten.
BUILD=${1:-build}
PORTNET=$BUILD/portnet
dir=$BUILD/bench/whole
mkdir -p "$dir"
export OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1
TIME=/usr/bin/time
[ -x $TIME ] || { echo "whole_table: needs GNU time ($TIME)"; exit 1; }
echo "load average at start: $(cut -d' ' -f1-3 /proc/loadavg)"

# measure NAME CMD...: the best of 3 runs (CPU and wall each), into $dir/NAME.t as "cpu wall"
measure() {
	name=$1
	shift
	best_cpu=; best_wall=
	for i in 1 2 3; do
		$TIME -f '%U %S %e' -o "$dir/time" "$@" > /dev/null 2> "$dir/err" || { cat "$dir/err"; echo "failed: $*"; exit 1; }
		read u s e < "$dir/time"
		best_cpu=$(awk -v a="$best_cpu" -v u=$u -v s=$s 'BEGIN { c = u + s; print (a == "" || c < a) ? c : a }')
		best_wall=$(awk -v a="$best_wall" -v e=$e 'BEGIN { print (a == "" || e < a) ? e : a }')
	done
	echo "$best_cpu $best_wall" > "$dir/$name.t"
}
cpu() { cut -d' ' -f1 "$dir/$1.t"; }
wall() { cut -d' ' -f2 "$dir/$1.t"; }
octave=1
if ! command -v octave-cli > /dev/null 2>&1 || ! octave-cli --no-gui --eval "pkg load control" > /dev/null 2>&1; then
	echo "octave-cli with the control package is not installed: the Octave columns are skipped"
	octave=
fi

# ---- the paper sweep -------------------------------------------------------------------------
net=netlists/rwa_isolator_on_spacecraft.pn
paper="sweep $net --from d --to acc --freq 1:1000:2000 --vary Omega=10Hz:1Hz:50Hz"
measure sigma1 "$PORTNET" $paper --sigma --threads 1 -o "$dir/paper.csv"
measure sigma2 "$PORTNET" $paper --sigma --threads 2 -o "$dir/paper.csv"
measure max1 "$PORTNET" $paper --sigma-max --threads 1 -o "$dir/paper.csv"
measure max2 "$PORTNET" $paper --sigma-max --threads 2 -o "$dir/paper.csv"
mpi=
if command -v mpicc > /dev/null 2>&1 && command -v mpirun > /dev/null 2>&1 &&
	env -u MAKEFLAGS -u MFLAGS -u MAKELEVEL make -s -j2 MPI=1 BUILD=build/mpi build/mpi/portnet > "$dir/mpi_build" 2>&1; then
	export OMPI_MCA_btl_vader_single_copy_mechanism=none
	mpirun="mpirun --allow-run-as-root --oversubscribe -n 2 build/mpi/portnet"
	# ten times the paper's speeds (401): a study worth the ranks' start-up
	study="sweep $net --from d --to acc --freq 1:1000:2000 --vary Omega=10Hz:0.1Hz:50Hz --sigma --threads 1"
	measure mpi1 build/mpi/portnet $study -o "$dir/study.csv"
	measure mpi2 $mpirun $study -o "$dir/study_mpi.csv"
	cmp -s "$dir/study.csv" "$dir/study_mpi.csv" && same="byte-identical" || same="DIFFERENT BYTES"
	mpi=1
else
	echo "(no mpicc/mpirun or the MPI build failed: the MPI row is skipped)"
fi
oct_paper=
if [ -n "$octave" ]; then
	s=10
	while [ $s -le 50 ]; do
		"$PORTNET" export "$net" --format m --from d --to acc --param Omega=$s -o "$dir/paper_$s.m"
		s=$((s + 1))
	done
	oct_paper=$(octave-cli --no-gui --eval "
	  pkg load control; w = 2 * pi * logspace(0, 3, 2000); t = 0;
	  for s = 10:50
	    run(sprintf('$dir/paper_%d.m', s)); sys = ss(A, B, C, D);
	    t0 = cputime; sv = sigma(sys, w); t = t + cputime - t0;
	  end
	  printf('%.4f', t);" 2> "$dir/octave.err")
fi
awk -v c1=$(cpu sigma1) -v w1=$(wall sigma1) -v w2=$(wall sigma2) -v m1=$(cpu max1) -v mw1=$(wall max1) \
	-v mw2=$(wall max2) -v oct="$oct_paper" 'BEGIN {
	print "\n| paper sweep, whole process, 2000 freq x 41 speeds | portnet CPU | wall | Octave sigma() CPU, compute only | ratio |"
	print "|---|---|---|---|---|"
	r = oct != "" ? sprintf("%.1fx", oct / c1) : "-"
	rm = oct != "" ? sprintf("%.1fx", oct / m1) : "-"
	printf "| --sigma (all singular values), 1 thread | %.3f s | %.3f s | %s | %s |\n", c1, w1, oct != "" ? oct " s" : "-", r
	printf "| --sigma, --threads 2 | | %.3f s (%.2fx the 1-thread wall) | | |\n", w2, w1 / w2
	printf "| --sigma-max, 1 thread | %.3f s | %.3f s | (sigma() computes all) | %s |\n", m1, mw1, rm
	printf "| --sigma-max, --threads 2 | | %.3f s (%.2fx) | | |\n", mw2, mw1 / mw2
}'
[ -n "$mpi" ] && awk -v w1=$(wall mpi1) -v w2=$(wall mpi2) -v same="$same" 'BEGIN {
	printf "| --sigma, 401 speeds, MPI build: 1 process / mpirun -n 2, --threads 1 | | %.3f s / %.3f s (%.2fx; %s) | | |\n", w1, w2, w1 / w2, same }'

# ---- the big models ----------------------------------------------------------------------------
echo
echo "| model (200 freq, 1 thread) | states | portnet --channel 4,4 | Octave freqresp, one channel | ratio | portnet --sigma | Octave sigma() | ratio |"
echo "|---|---|---|---|---|---|---|---|"
: > "$dir/fit"
for modes in 25 100 250 500; do
	states=$((2 * modes + 12))
	sh bench/gen_appendage.sh $modes > "$dir/app_$states.pn"
	measure ch_$states "$PORTNET" sweep "$dir/app_$states.pn" --from d --to acc --freq 1:1000:200 --channel 4,4 --threads 1 -o "$dir/ch.csv"
	measure sg_$states "$PORTNET" sweep "$dir/app_$states.pn" --from d --to acc --freq 1:1000:200 --sigma --threads 1 -o "$dir/sg.csv"
	och=; osg=
	if [ -n "$octave" ]; then
		"$PORTNET" export "$dir/app_$states.pn" --format m --from d --to acc -o "$dir/app_$states.m"
		set -- $(octave-cli --no-gui --eval "
		  pkg load control; w = 2 * pi * logspace(0, 3, 200); run('$dir/app_$states.m'); sys = ss(A, B, C, D);
		  t0 = cputime; g = freqresp(sys(4, 4), w); t1 = cputime - t0;
		  t0 = cputime; sv = sigma(sys, w); t2 = cputime - t0;
		  printf('%.4f %.4f', t1, t2);" 2> "$dir/octave.err")
		och=$1; osg=$2
	fi
	echo "$states $(cpu ch_$states) $(cpu sg_$states) $och $osg" >> "$dir/fit"
	awk -v n=$states -v m=$modes -v ch=$(cpu ch_$states) -v sg=$(cpu sg_$states) -v och="$och" -v osg="$osg" 'BEGIN {
		printf "| hub + appendage (%d modes) + RWA | %d | %.3f s | %s | %s | %.3f s | %s | %s |\n", m, n, ch,
		       och != "" ? och " s" : "-", och != "" ? sprintf("%.1fx", och / ch) : "-", sg,
		       osg != "" ? osg " s" : "-", osg != "" ? sprintf("%.1fx", osg / sg) : "-" }'
done
# least squares slope of log(cost per point) against log(states), per column
awk 'function fit(col,   i, sx, sy, sxx, sxy, k) {
		k = 0; sx = sy = sxx = sxy = 0
		for (i = 1; i <= n; i++) if (v[i, col] > 0) { x = log(s[i]); y = log(v[i, col] / 200); sx += x; sy += y; sxx += x * x; sxy += x * y; k++ }
		return k < 2 ? "-" : sprintf("%.2f", (k * sxy - sx * sy) / (k * sxx - sx * sx))
	}
	{ n++; s[n] = $1; for (c = 2; c <= 5; c++) v[n, c] = $c }
	END { printf "\ncost per point ~ states^b, 62 .. 1012 states: portnet --channel b = %s, portnet --sigma b = %s, Octave freqresp b = %s, Octave sigma() b = %s\n",
	      fit(2), fit(3), fit(4), fit(5) }' "$dir/fit"

# ---- memory against the number of frequencies --------------------------------------------------
echo
for nf in 1000 100000; do
	$TIME -f %M -o "$dir/rss" "$PORTNET" sweep "$dir/app_62.pn" --from d --to acc --freq 1:1000:$nf --force --threads 1 -o "$dir/long.csv"
	echo "sweep --sigma, 62 states, $nf frequencies to a file: peak RSS $(awk '{ printf "%.1f", $1 / 1024 }' "$dir/rss") MB"
done
rm -f "$dir/long.csv" "$dir"/*.csv
echo "load average at end: $(cut -d' ' -f1-3 /proc/loadavg)"
