#!/bin/sh
# Scaling of the inputs of issue 17 that used to hang: campbell on N identical oscillators
# (repeated eigenvalues at every step; tracking was O(n^5) a step), N params each defined from
# the one before, and a rigid chain of N bodies (name lookup was quadratic). Each line prints
# the CPU time per size and its ratio to the smallest size next to the size ratio: linear work
# keeps the two close, quadratic work squares the size ratio.
BUILD=${1:-build}
PORTNET=$BUILD/portnet
dir=$BUILD/bench
mkdir -p "$dir"
cpu() {   # user + system seconds of one command
	/usr/bin/time -f '%U %S' -o "$dir/time" "$@" > /dev/null 2>&1 || { echo "failed: $*" >&2; exit 1; }
	awk '{ print $1 + $2 }' "$dir/time"
}
oscillators() {
	awk -v n="$1" 'BEGIN {
		print "param k = 1e5 N/m;"
		for (i = 1; i <= n; i++) {
			printf "body b%d { mass = 2 kg; inertia = diag(1, 1, 1) kg*m^2; port P = (0, 0, 0) m; port Q = (0, 0, 0) m; }\n", i
			printf "clamp b%d.P;\n", i
			printf "spring s%d { stiffness = diag(k, k, k, 1e3 N*m/rad, 1e3 N*m/rad, 1e3 N*m/rad); damping = diag(1 N*s/m, 1 N*s/m, 1 N*s/m, 0.1 N*m*s/rad, 0.1 N*m*s/rad, 0.1 N*m*s/rad); at = (0, 0, 0) m; port P = (0, 0, 0) m; port C = (0, 0, 0) m; }\n", i
			printf "body t%d { mass = 1 kg; inertia = diag(1, 1, 1) kg*m^2; port P = (0, 0, 0) m; }\n", i
			printf "connect b%d.Q -- s%d.P;\nconnect s%d.C -- t%d.P;\n", i, i, i, i
		}
		print "output a = t1.P.acc;"
	}'
}
params() {
	awk -v n="$1" 'BEGIN {
		print "param p0 = 1 kg;"
		for (i = 1; i < n; i++) printf "param p%d = p%d + 1 kg;\n", i, i - 1
		printf "body b { mass = p%d; inertia = diag(1, 1, 1) kg*m^2; port P = (0, 0, 0) m; }\n", n - 1
	}'
}
chain() {
	awk -v n="$1" 'BEGIN {
		for (i = 1; i <= n; i++) printf "body b%d { mass = 1 kg; inertia = diag(1, 1, 1) kg*m^2; port P = (0, 0, %d) m; port Q = (0, 0, %d) m; }\n", i, i - 1, i
		for (i = 1; i < n; i++) printf "connect b%d.Q -- b%d.P;\n", i, i + 1
		print "input F = b1.P.load;"
		printf "output a = b%d.Q.acc;\n", n
	}'
}
# run KIND N1 N2 N3 COMMAND...: times COMMAND on the KIND netlist of each size
run() {
	kind=$1 n1=$2 n2=$3 n3=$4
	shift 4
	base=
	line="$kind:"
	for n in $n1 $n2 $n3; do
		"$kind" "$n" > "$dir/${kind}_$n.pn"
		t=$(cpu "$PORTNET" "$@" "$dir/${kind}_$n.pn") || exit 1
		[ -z "$base" ] && base=$t
		line="$line  N=$n ${t}s (x$(awk -v t="$t" -v b="$base" 'BEGIN { printf "%.1f", (b > 0 ? t / b : 0) }'), size x$((n / n1)))"
	done
	echo "$line"
}
run_campbell() {
	kind=oscillators
	base=
	line="campbell, 11 steps:"
	for n in 10 20 40; do
		oscillators "$n" > "$dir/osc_$n.pn"
		t=$(cpu "$PORTNET" campbell "$dir/osc_$n.pn" --vary k=1e5:1e4:2e5) || exit 1
		[ -z "$base" ] && base=$t
		line="$line  N=$n (${n}x12 states) ${t}s (x$(awk -v t="$t" -v b="$base" 'BEGIN { printf "%.1f", (b > 0 ? t / b : 0) }'), n^3 x$(( (n / 10) * (n / 10) * (n / 10) )))"
	done
	echo "$line"
}
run_campbell
run params 25000 50000 100000 check
run chain 12500 25000 50000 info
