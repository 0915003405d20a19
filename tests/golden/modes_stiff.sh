# Modes near zero decided by each eigenvalue's own error bound, not by n eps |A|_1 (issue 12).
# stiff_soft.pn: 0.1 Hz, 5 kHz and 10 MHz oscillators, zeta = 1e-3, stiffnesses 1e12 apart,
# decoupled: every row must be f = 0.1, 5e3 or 1e7 Hz (rtol 1e-9) with damping 1e-3 (rtol
# 1e-6), six of each; n eps |A|_1 = 32 used to print the 0.1 Hz ones as 0 Hz, damping 0, and
# the 5 kHz ones undamped at 4999.9975 Hz.
# far_spring.pn: a spring 100 m from its body. Reference from the second-order physics in
# 50-digit arithmetic (see the netlist): the slow rocking pair 1.59146985145946e-3 Hz,
# damping 4.99974994876594e-6 (it used to print 0), then 0.159154943091895 Hz (5e-4),
# 15.9154943091895 Hz (5e-3), 1591.62901435772 Hz (0.500025046867907) twice. Frequencies
# rtol 1e-9; damping within 1e-9 absolute (the table flags the pair's bound, 6.2e-5: dgeevx
# resolves it far better); the slow pair must carry its ill-conditioning note.
"$PORTNET" modes tests/golden/data/stiff_soft.pn --format csv | awk -F, '
function abs(x) { return x < 0 ? -x : x }
NR == 1 { next }
{
	f = $2 < 1 ? 0.1 : ($2 < 1e5 ? 5e3 : 1e7)
	if (abs($2 - f) > 1e-9 * f || abs($3 - 1e-3) > 1e-9) { print "stiff_soft row " NR ": " $0; bad = 1 }
	n[f]++
}
END {
	if (n[0.1] != 6 || n[5e3] != 6 || n[1e7] != 6) { print "stiff_soft: " n[0.1] ", " n[5e3] ", " n[1e7] " modes"; bad = 1 }
	exit bad
}' || exit 1
"$PORTNET" modes tests/golden/data/far_spring.pn --format csv | awk -F, '
function abs(x) { return x < 0 ? -x : x }
BEGIN {
	split("1.59146985145946e-3 1.59146985145946e-3 0.159154943091895 15.9154943091895 1591.62901435772 1591.62901435772", f, " ")
	split("4.99974994876594e-6 4.99974994876594e-6 5e-4 5e-3 0.500025046867907 0.500025046867907", z, " ")
}
NR == 1 { next }
{
	k = NR - 1
	if (abs($2 - f[k]) > 1e-9 * f[k] || abs($3 - z[k]) > 1e-9) { print "far_spring row " NR ": " $0 " vs " f[k] ", " z[k]; bad = 1 }
}
END { if (NR != 7) { print "far_spring: " NR - 1 " modes"; bad = 1 }; exit bad }' || exit 1
"$PORTNET" modes tests/golden/data/far_spring.pn | awk '
NR == 2 || NR == 3 { if ($0 !~ /ill-conditioned: cond [0-9.e+]+, \|error\| <= [0-9.e+-]+ rad\/s, damping \+- /) { print "no note: " $0; bad = 1 } }
NR > 3 && /ill-conditioned/ { print "unexpected note: " $0; bad = 1 }
END { exit bad }'
