# 10,000 bodies (1 kg, 1 kg*m^2, CoM mid-way) rigidly joined port to port along z, loaded at
# the first port: one rigid cluster. The acceleration x of the last port per unit force x at
# the first is, in closed form, 1/M - (n/2)^2/I with M = n kg and I = n + (n^3 - n)/12 kg*m^2
# about the CoM (translation plus the rotation the offset force causes); within rtol 1e-9.
# Resolving such a chain was quadratic in its length (the scope's name lookup): 50,000 bodies
# took minutes; bench/bench_scaling.sh times 50,000.
dir=$(mktemp -d) || exit 1
trap 'rm -rf "$dir"' EXIT
awk -v n=10000 'BEGIN {
	for (i = 1; i <= n; i++)
		printf "body b%d { mass = 1 kg; inertia = diag(1, 1, 1) kg*m^2; com = (0, 0, %g) m; port P = (0, 0, %d) m; port Q = (0, 0, %d) m; }\n", i, i - 0.5, i - 1, i
	for (i = 1; i < n; i++) printf "connect b%d.Q -- b%d.P;\n", i, i + 1
	print "input F = b1.P.load;"
	print "output a = b" n ".Q.acc;"
}' > "$dir/chain.pn"
"$PORTNET" sweep "$dir/chain.pn" --from F --to a --channel 1,1 --freq 1:2:2:lin > "$dir/out.csv" 2> "$dir/err" ||
	{ echo "rigid_chain: sweep failed: $(cat "$dir/err")"; exit 1; }
awk -F, 'function abs(x) { return x < 0 ? -x : x }
NR == 1 { next }
{ n = 10000; want = 1 / n - n * n / (4 * (n + (n ^ 3 - n) / 12)); rows++
  if (abs($2 - want) > 1e-9 * abs(want) || $3 != 0) { print "rigid_chain: row " NR ": " $0 " vs " want; bad = 1 } }
END { if (rows != 2) { print "rigid_chain: " rows " rows"; bad = 1 }; exit bad }' "$dir/out.csv"
