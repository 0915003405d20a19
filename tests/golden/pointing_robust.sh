# The worst-case RPE budget (docs/ROBUST.md, The worst-case RPE budget) of
# netlists/pointing_isolator_uncertain.pn: the isolated RWA on the flexible spacecraft under the
# AOCS, ten uncertain params, the wheel speed varying over 10-50 Hz.
# 1. The report of both blocks over the whole box (golden text): `rpe` PASS on every axis
#    (certified), `rpe_tight` UNDECIDED on z (its requirement lies between the bounds).
# 2. With five params fixed and eps_tight lowered, z FAILs; compiling the netlist with the
#    printed params (every one fixed: the nominal budget) gives the printed margin back, FAIL.
# 3. Brute force, independent of the mu kernel: at vertices and random points of the box the
#    netlist is compiled with those values (--param) and the nominal budget run; at every grid
#    frequency no sample's sigma exceeds the certified upper bound of the robust CSV (1e-9: the
#    CSV's 13 digits), and no sample's margin (the nominal budget's, found between the grid's
#    points) is below the certified margin.
# 4. --nominal prints the nominal budget alone, as the netlist without ranges would.
GOLDEN_UPDATE=$1
. tests/golden/lib.sh
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
fail() { echo "pointing_robust: $*"; exit 1; }
N=netlists/pointing_isolator_uncertain.pn
full() { "$PORTNET" pointing $N --analysis rpe -o "$dir/rpe.csv" > "$dir/rpe.out" && cat "$dir/rpe.out" &&
	"$PORTNET" pointing $N --analysis rpe_tight; }
golden_exact pointing_robust_report full || exit 1
[ "$(head -1 "$dir/rpe.csv")" = "freq_hz,sigma_x,sigma_y,sigma_z,requirement,lower_x,upper_x,lower_y,upper_y,lower_z,upper_z" ] ||
	fail "header: $(head -1 "$dir/rpe.csv")"

# 2. FAIL, reproduced.
fixed='--param f_array1=0.6Hz --param f_antenna1=1.87Hz --param Omega=30Hz --param k_bearing=7.861e6N/m --param c_bearing=40N*s/m'
tight='--param eps_tight=1.65e-9rad'
"$PORTNET" pointing $N --analysis rpe_tight $tight $fixed -o "$dir/sub.csv" > "$dir/sub.out" 2> "$dir/err" ||
	fail "subset: $(cat "$dir/err")"
grep -q '^  axis z: worst margin in \[.*\]  FAIL' "$dir/sub.out" || fail "subset: z does not FAIL: $(cat "$dir/sub.out")"
at=$(grep -A1 '^  axis z: worst' "$dir/sub.out" | tail -1 | sed 's/^ *attained at //')
printed=$(grep '^  axis z: worst' "$dir/sub.out" | sed 's/.*attained \([^ ]*\) at .*/\1/')
args=$(echo "$at" | awk -F', ' '{ for (i = 1; i <= NF; i++) { split($i, p, " = "); gsub(/ /, "", p[2]); printf " --param %s=%s", p[1], p[2] } }')
"$PORTNET" pointing $N --analysis rpe_tight $tight $fixed $args > "$dir/back.out" 2> "$dir/err" || fail "recompiled: $(cat "$dir/err")"
grep -q "worst case" "$dir/back.out" && fail "recompiled with every param fixed, the budget is still a worst case"
got=$(awk '/^  axis z: margin/ { print $4 }' "$dir/back.out")
grep -q '^  axis z: margin .* FAIL' "$dir/back.out" || fail "recompiled at the FAIL point, z does not fail: $(cat "$dir/back.out")"
awk -v a="$got" -v b="$printed" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(d <= 1e-6 * b) }' ||
	fail "recompiled at the FAIL point: margin $got, printed $printed"

# 3. Brute force: the first half of the points at vertices, the rest uniform (awk's rand, seeded).
check() {   # $1 robust csv, $2 sample csv, $3 sample report, $4 robust report
	awk -F, 'NR == FNR { if (FNR > 1) { u[FNR] = $7 " " $9 " " $11 } ; next }
	         FNR > 1 { split(u[FNR], b, " ")
	                   for (a = 0; a < 3; a++) if (b[a + 1] != "inf" && $(2 + a) > b[a + 1] * (1 + 1e-9)) {
	                     print "row " FNR " axis " a ": sigma " $(2 + a) " above the certified " b[a + 1]; bad = 1 } }
	         END { exit bad }' "$1" "$2" || return 1
	for ax in x y z; do
		m=$(awk -v ax="$ax" '$1 == "axis" && $2 == ax ":" && $3 == "margin" { print $4 }' "$3")
		c=$(awk -v ax="$ax" '$1 == "axis" && $2 == ax ":" && $3 == "worst" { print $11 }' "$4")
		awk -v m="$m" -v c="$c" 'BEGIN { exit !(m >= c * (1 - 1e-9)) }' || { echo "axis $ax: sample margin $m below the certified $c"; return 1; }
	done
}
brute() {   # $1 analysis, $2 robust csv, $3 robust report, $4 extra args, $5 samples, then NAME:LO:HI:UNIT ...
	an=$1 csv=$2 rep=$3 extra=$4 count=$5
	shift 5
	k=$#
	for s in $(seq 0 $((count - 1))); do
		args=$(echo "$@" | awk -v s="$s" -v k="$k" -v n="$count" '{
			srand(1000 + s)
			for (i = 1; i <= NF; i++) { split($i, p, ":")
				if (s < n / 2) t = (int(rand() * 2)) ; else t = rand()   # vertices first, then interior points
				if (s == 0) t = 0; if (s == 1) t = 1
				printf " --param %s=%.12g%s", p[1], p[2] + t * (p[3] - p[2]), p[4] } }')
		"$PORTNET" pointing $N --analysis $an $extra $args -o "$dir/s.csv" > "$dir/s.out" 2> "$dir/err" || { echo "sample $s: $(cat "$dir/err")"; return 1; }
		check "$csv" "$dir/s.csv" "$dir/s.out" "$rep" || { echo "at$args"; return 1; }
	done
}
brute rpe "$dir/rpe.csv" "$dir/rpe.out" "" 24 Omega:10:50:Hz k_iso:81040:121560:N/m c_iso:358.4:665.6:N*s/m \
	k_bearing:7074900:8647100:N/m c_bearing:20:60:N*s/m m_wheel:5.782:6.018:kg Jr_wheel:0.05985:0.06615:kg*m^2 \
	m_hub:4902:5418:kg f_array1:0.54:0.66:Hz f_antenna1:1.683:2.057:Hz || fail "brute force over the whole box"
brute rpe_tight "$dir/sub.csv" "$dir/sub.out" "$tight $fixed" 24 k_iso:81040:121560:N/m c_iso:358.4:665.6:N*s/m \
	m_wheel:5.782:6.018:kg Jr_wheel:0.05985:0.06615:kg*m^2 m_hub:4902:5418:kg || fail "brute force over the subset"

# 4. --nominal: the nominal budget alone, its lines those of the worst-case report.
"$PORTNET" pointing $N --analysis rpe --nominal > "$dir/nom.out" 2> "$dir/err" || fail "--nominal: $(cat "$dir/err")"
[ -s "$dir/err" ] && fail "--nominal warns: $(cat "$dir/err")"
[ "$(wc -l < "$dir/nom.out")" -eq 4 ] || fail "--nominal: $(cat "$dir/nom.out")"
head -4 "$dir/rpe.out" | diff - "$dir/nom.out" || fail "--nominal differs from the report's nominal lines"
exit 0
