# 20,000 params, each defined from the one before (p_i = p_(i-1) + 1 kg): the body's mass must
# come out as 20000 kg exactly, and a repeated name at the end must still be found (the hash
# of a scope, compiler/scope.c). Names were found by scanning, quadratic: 100,000 params took
# minutes; bench/bench_scaling.sh times 100,000.
dir=$(mktemp -d) || exit 1
trap 'rm -rf "$dir"' EXIT
awk 'BEGIN {
	print "param p0 = 1 kg;"
	for (i = 1; i < 20000; i++) printf "param p%d = p%d + 1 kg;\n", i, i - 1
	print "body b { mass = p19999; inertia = diag(1, 1, 1) kg*m^2; port P = (0, 0, 0) m; }"
}' > "$dir/ok.pn"
out=$("$PORTNET" check "$dir/ok.pn" 2>&1) || { echo "many_params: check failed: $out"; exit 1; }
printf '%s\n' "$out" | grep -q '^  mass 20000 kg$' || { echo "many_params: wrong total mass"; exit 1; }
{ cat "$dir/ok.pn"; echo "param p12345 = 2 kg;"; } > "$dir/dup.pn"
"$PORTNET" check "$dir/dup.pn" > /dev/null 2> "$dir/err" && { echo "many_params: duplicate accepted"; exit 1; }
grep -q "^$dir/dup.pn:20002:7: error: 'p12345' is already defined in this scope$" "$dir/err" &&
	grep -q "^$dir/dup.pn:12346:7: note: 'p12345' was defined here$" "$dir/err" ||
	{ echo "many_params: duplicate not reported as expected:"; cat "$dir/err"; exit 1; }
