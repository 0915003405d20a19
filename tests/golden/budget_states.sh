# The size budget of the assembled model (compiler/budget.h): 900 oscillators (a body on a
# spring to its clamp, 12 states each) make 10,800 states, past the limit of 10,000: refused
# with one diagnostic naming the counts and the limits, before the dense 10,800 x 10,800 A
# (0.9 GB) is allocated.
dir=$(mktemp -d) || exit 1
trap 'rm -rf "$dir"' EXIT
gen() {
	awk -v n="$1" 'BEGIN {
		for (i = 1; i <= n; i++) {
			printf "body b%d { mass = 1 kg; inertia = diag(1, 1, 1) kg*m^2; port P = (0, 0, 0) m; port Q = (0, 0, 0) m; }\n", i
			printf "clamp b%d.P;\n", i
			printf "spring s%d { stiffness = diag(1e5 N/m, 1e5 N/m, 1e5 N/m, 1e3 N*m/rad, 1e3 N*m/rad, 1e3 N*m/rad); at = (0, 0, 0) m; port P = (0, 0, 0) m; port C = (0, 0, 0) m; }\n", i
			printf "body t%d { mass = 1 kg; inertia = diag(1, 1, 1) kg*m^2; port P = (0, 0, 0) m; }\n", i
			printf "connect b%d.Q -- s%d.P;\n", i, i
			printf "connect s%d.C -- t%d.P;\n", i, i
		}
		print "output a = t1.P.acc;"
	}'
}
gen 900 > "$dir/big.pn"
"$PORTNET" info "$dir/big.pn" > /dev/null 2> "$dir/err" && { echo "budget_states: 10,800 states accepted"; exit 1; }
[ "$(cat "$dir/err")" = "portnet: error: the model would have 10800 states, 0 inputs and 6 outputs: the limits are 10000 states and 10000 inputs or outputs" ] ||
	{ echo "budget_states: unexpected diagnostic:"; cat "$dir/err"; exit 1; }
