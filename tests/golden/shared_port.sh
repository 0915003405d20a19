# Several connections at one port of a rigid body: two reaction-wheel assemblies on the one
# port O of a hub give the model of the same hub with a port for each at the same point
# (O1, O2): a body's port imposes its motion on what is joined there and sums the wrenches
# it gets back, so the two are one physics. The exports must agree to rounding (1e-12 of
# each matrix's largest entry; the assembly works through the same numbers in both).
. tests/golden/lib_model.sh
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
fail() { echo "shared_port: $*"; exit 1; }
netlist() {   # $1: the hub's ports, $2 and $3: where each assembly is mated and connected
	cat <<PN
include "$PWD/netlists/rwa_module.pn";
body hub { mass = 500 kg; inertia = diag(400, 420, 380) kg*m^2; com = (0, 0, 0) m; $1 }
instance a = rwa(30 Hz) mate base on hub.$2;
instance b = rwa(50 Hz) rotate rot(x, 90 deg) mate base on hub.$3;
connect a.base -- hub.$2;
connect b.base -- hub.$3;
input da = a.d;
input db = b.d;
output acc = hub.O.acc;
PN
}
netlist "port O = (0.1, 0.2, 0.3) m;" O O > "$dir/shared.pn"
netlist "port O = (0.1, 0.2, 0.3) m; port O1 = (0.1, 0.2, 0.3) m; port O2 = (0.1, 0.2, 0.3) m;" O1 O2 > "$dir/own.pn"
"$PORTNET" export "$dir/shared.pn" --format json -o "$dir/shared.json" || fail "two assemblies on one port refused"
"$PORTNET" export "$dir/own.pn" --format json -o "$dir/own.json" || fail "the reference refused"
models_equal "$dir/shared.json" "$dir/own.json" 1e-12 || fail "one shared port and a port each give different models"
exit 0
