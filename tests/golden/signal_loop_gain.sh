# Algebraic loops of wires and blocks, judged in balanced units (compiler/assemble_loop.c,
# issue 17): each accepted loop is solved and its feed-through D checked against the closed
# form; the near-singular ones are in tests/errors (signal_loop_*).
#  ring g1, g2 closed through a sum:   y = u / (1 - g1 g2)
#  a body of mass m fed back its own acceleration through a gain g: a = f / (m - g)
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
fail() { echo "signal_loop_gain: $*"; exit 1; }
ring() {
	cat > "$dir/ring.pn" <<NET
sum loop { signs = (1, 1); channels = 1; }
gain g1 { value = $1; }
gain g2 { value = $2; }
wire loop.out -> g1.in;
wire g1.out -> g2.in;
wire g2.out -> loop.in2;
input u = loop.in1;
output y = loop.out;
NET
}
# D[1,1] of `portnet export --format json` against WANT to relative TOL
check_d() {
	"$PORTNET" export "$dir/$1.pn" --format json -o "$dir/$1.json" 2> "$dir/err" || fail "$2: $(cat "$dir/err")"
	got=$(awk '/"D": \[/ { getline; gsub(/[][,]/, " "); print $1; exit }' "$dir/$1.json")
	awk -v g="$got" -v w="$3" -v t="$4" 'BEGIN { d = g - w; if (d < 0) d = -d; s = w < 0 ? -w : w
		exit !(g != "" && d <= t * s) }' || fail "$2: D = $got, want $3 (rtol $4)"
}
# loop gain 1e6, well-posed: y = u / (1 - 1e6) (the measure was 1e-3, now 0.48)
ring 1e3 1e3
check_d ring "ring of gain 1e6" -1.000001000001000001e-06 1e-15
ring 2 -5e5
check_d ring "ring of gain -1e6" 9.99999000000999999e-07 1e-15
# loop gain 0.5 from gains of 1e8 and 0.5e-8 (units rad -> N*m -> rad, say): y = 2 u; refused
# before as rcond 5e-17, the scale of its signals
ring 1e8 0.5e-8
check_d ring "ring of gain 0.5 in unbalanced units" 2 1e-15
# within 1e-7 of singular: accepted, and solved to what its conditioning allows (measure
# 3.2e-8): 1 / (1 - 1e3 * 1.0000001e-3) = -1e7 for the decimal gains, relative 1e-8
ring 1e3 1.0000001e-3
check_d ring "ring 1e-7 from singular" -1e7 1e-8
# the mechanism in the loop: a 2 kg body fed back -2e6 kg times its acceleration along x,
# a = f / (2 + 2e6). The output reads the body's acceleration, net load / mass, and the net
# load f + feedback is f / (1e6 + 1): a difference the loop itself makes, so its rounding is
# eps times the loop gain relative (measured 6e-11; 1e-13 at gain 1e3, 8e-8 at 1e9) in any
# formulation that has the load as a signal. Hence 1e-9 here, and docs/LANGUAGE.md says so.
cat > "$dir/body.pn" <<'NET'
body b { mass = 2 kg; inertia = diag(1, 1, 1) kg*m^2; com = (0, 0, 0) m; port P = com; }
gain fb { value = diag(-2e6, 0, 0, 0, 0, 0); }
wire b.P.acc -> fb.in;
wire fb.out -> b.P.load;
input f = b.P.load;
output a = b.P.acc;
NET
check_d body "body with acceleration feedback 1e6" 4.99999500000499999e-07 1e-9
exit 0
