# Campbell tracking through eigenvalues repeated at every step: ten identical oscillators (a
# 1 kg, 1 kg*m^2 body on an isotropic spring-damper to a clamped base), k swept. Each has three
# translational modes at sqrt(k/m)/2pi and three rotational ones at sqrt(1e3/1)/2pi, damping
# ratio c/(2 sqrt(k m)) (c = 1 N*s/m) and 0.1/(2 sqrt(1e3)): thirty-fold multiplicity. Every
# row must be one of the two closed forms (rtol 1e-9), each step must have 30 of each, and each
# track must stay on its line (a track that jumped between translation and rotation would
# change class). Tracking used to cost O(n^5) per step here (a projector per track-mode pair):
# seconds per step at ten oscillators, hours at forty; bench/bench_scaling.sh times it.
dir=$(mktemp -d) || exit 1
trap 'rm -rf "$dir"' EXIT
net=$dir/oscillators.pn
{
	echo "param k = 1e5 N/m;"
	i=1
	while [ $i -le 10 ]; do
		echo "body b$i { mass = 2 kg; inertia = diag(1, 1, 1) kg*m^2; port P = (0, 0, 0) m; port Q = (0, 0, 0) m; }"
		echo "clamp b$i.P;"
		echo "spring s$i { stiffness = diag(k, k, k, 1e3 N*m/rad, 1e3 N*m/rad, 1e3 N*m/rad);"
		echo "  damping = diag(1 N*s/m, 1 N*s/m, 1 N*s/m, 0.1 N*m*s/rad, 0.1 N*m*s/rad, 0.1 N*m*s/rad);"
		echo "  at = (0, 0, 0) m; port P = (0, 0, 0) m; port C = (0, 0, 0) m; }"
		echo "body t$i { mass = 1 kg; inertia = diag(1, 1, 1) kg*m^2; port P = (0, 0, 0) m; }"
		echo "connect b$i.Q -- s$i.P;"
		echo "connect s$i.C -- t$i.P;"
		i=$((i + 1))
	done
	echo "output a = t1.P.acc;"
} > "$net"
"$PORTNET" campbell "$net" --vary k=1e5:5e4:2e5 > "$dir/out.csv" 2> "$dir/err" ||
	{ echo "campbell failed: $(cat "$dir/err")"; exit 1; }
awk -F, '
function abs(x) { return x < 0 ? -x : x }
function near(a, b) { return abs(a - b) <= 1e-9 * abs(b) }
NR == 1 { if ($0 != "k,mode_id,freq_hz,damping,whirl") { print "header: " $0; bad = 1 }; next }
{
	pi = 3.14159265358979324; k = $1
	ft = sqrt(k) / (2 * pi); zt = 1 / (2 * sqrt(k)); fr = sqrt(1e3) / (2 * pi); zr = 0.1 / (2 * sqrt(1e3))
	if (near($3, ft) && near($4, zt)) cls = "t"
	else if (near($3, fr) && near($4, zr)) cls = "r"
	else { print "row " NR ": " $0 " is neither line"; bad = 1; next }
	n[k, cls]++
	if (($2 in class) && class[$2] != cls) { print "track " $2 " jumped lines at k = " k; bad = 1 }
	class[$2] = cls; steps[k] = 1
}
END {
	for (k in steps) {
		nsteps++
		if (n[k, "t"] != 30 || n[k, "r"] != 30) { print "k = " k ": " n[k, "t"] " + " n[k, "r"] " modes"; bad = 1 }
	}
	if (nsteps != 3) { print nsteps " steps, expected 3"; bad = 1 }
	exit bad
}' "$dir/out.csv"
