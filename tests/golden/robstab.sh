# portnet robstab (docs/ROBUST.md, Robust stability margin) on tests/unit/data/robstab_msd.pn,
# whose margin is the closed form 2/3 (c = 0.4 - 0.6 k reaches 0 at k = 2/3, whatever k and m1):
# certified lower <= 2/3 <= attained upper, the upper within 1e-8 and the lower within 0.5 % (the
# level 1e-3 above each bound, and the D-G bound 1e-3 above mu = 1.5 at the peak); the
# destabilising point has c = 0 and its critical frequency sqrt(k / m1) / 2 pi; compiled at it
# (c = 0, the compiler refuses negative damping) the x mode is undamped, and compiled at 0.999
# of the margin along the same ray and at the vertices of 0.99 times the box every mode is damped.
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
fail() { echo "robstab: $*"; exit 1; }
net=tests/unit/data/robstab_msd.pn
"$PORTNET" robstab $net --freq 0.1:20:50 -o "$dir/r" 2> "$dir/err" || fail "robstab: $(cat "$dir/err")"
lo=$(sed -n 's/.*certified: k_m >= \([^ ]*\).*/\1/p' "$dir/r")
up=$(sed -n 's/.*attained:  k_m <= \([^:]*\):.*/\1/p' "$dir/r")
[ -n "$lo" ] && [ -n "$up" ] || fail "no bounds in: $(cat "$dir/r")"
awk -v lo="$lo" -v up="$up" 'BEGIN { e = 2 / 3
	if (!(lo <= e && e <= up * (1 + 1e-9))) { print "bounds " lo " .. " up " do not bracket 2/3"; exit 1 }
	if (up > e * (1 + 1e-8) || lo < e * (1 - 5e-3)) { print "bounds " lo " .. " up " too far from 2/3"; exit 1 } }' ||
	fail "margin against the closed form"
grep -q "every frequency of 0.1 .. 20 Hz is covered\|NOT proven between" "$dir/r" || fail "the report does not say what is covered"
point=$(sed -n 's/.*k_m <= [^:]*: at \(.*\) (SI)/\1/p' "$dir/r")
k=$(echo "$point" | sed 's/.*k=\([^,]*\),.*/\1/'); c=$(echo "$point" | sed 's/.*c=\([^,]*\),.*/\1/')
m=$(echo "$point" | sed 's/.*m1=\([^ ,]*\).*/\1/')
crit=$(sed -n 's/.*has a mode with Re = [^ ]* 1\/s at \([^ ]*\) Hz.*/\1/p' "$dir/r")
awk -v k="$k" -v c="$c" -v m="$m" -v f="$crit" 'BEGIN { d = c < 0 ? -c : c; if (d > 1e-9) { print "c = " c; exit 1 }
	e = sqrt(k / m) / (2 * 3.141592653589793); d = f - e; if (d < 0) d = -d
	if (d > 1e-6 * e) { print "critical " f " Hz, sqrt(k / m1) / 2 pi = " e; exit 1 } }' || fail "destabilising point"
# Brute force by recompiling: at the point with c = 0, an undamped mode at the critical frequency.
"$PORTNET" modes $net --format csv --param "k=${k}N/m" --param "c=0N*s/m" --param "m1=${m}kg" > "$dir/m0" 2> /dev/null ||
	fail "modes at the point"
awk -F, -v f="$crit" 'NR > 1 && $3 < 1e-9 { d = $2 - f; if (d < 0) d = -d; if (d < 1e-6 * f) hit = 1 } END { exit !hit }' \
	"$dir/m0" || fail "no undamped mode at $crit Hz when compiled at the point"
# Inside the margin: the same ray at 0.999 of it, and the vertices of 0.99 times the box.
kk=$(awk -v k="$k" 'BEGIN { printf "%.12g", 800 + (k - 800) * 0.999 }')
mm=$(awk -v m="$m" 'BEGIN { printf "%.12g", 2 + (m - 2) * 0.999 }')
cc=$(awk 'BEGIN { printf "%.12g", 0.4 - 0.6 * (2 / 3) * 0.999 }')
set -- "$kk $cc $mm"
for dk in -1 1; do for dm in -1 1; do
	set -- "$@" "$(awk -v a=$dk -v b=$dm 'BEGIN { t = 0.99 * 2 / 3; printf "%.12g %.12g %.12g", 800 + 160 * a * t, 0.4 - 0.6 * t, 2 + 0.2 * b * t }')"
done; done
for p in "$@"; do
	set -- $p
	"$PORTNET" modes $net --format csv --param "k=$1N/m" --param "c=$2N*s/m" --param "m1=$3kg" > "$dir/m1" 2> /dev/null ||
		fail "modes at $p"
	awk -F, 'NR > 1 && !($3 > 0) { bad = 1 } END { exit bad }' "$dir/m1" || fail "an undamped mode inside the margin at $p"
done
# The box without a param: refused cleanly; a bad --freq: exit 2.
"$PORTNET" robstab $net > /dev/null 2> "$dir/err"
[ $? -eq 2 ] || fail "robstab without --freq must exit 2"
exit 0
