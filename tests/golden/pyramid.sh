# netlists/pyramid.pn: four RWAs in a pyramid (tilt 54.7356 deg, azimuths 45/135/225/315 deg)
# at four mounting points of a rigid spacecraft, written with a loop and indexed names.
#
# 1. At rest, each assembly's lowest mode is the clamped RWA's (netlists/rwa.pn at Omega = 0,
#    the bearing's rocking pair at 100.25 Hz), and the eight lowest non-zero modes are the four
#    rocking pairs. The clamped RWA's is checked first against its closed form: the wheel (m =
#    5.9 kg, Jr = 0.063 kg*m^2 about its centre) rocks on the bearing (k = 7.861e6 N/m, k_theta
#    = 3.7e4 N*m/rad at B, d = 6 cm below the centre) with the plate clamped, two DOFs x, theta:
#    m Jr w^4 - (k Jr + m (k d^2 + k_theta)) w^2 + k k_theta = 0, f = 100.253823904 Hz (the
#    damping, zeta 1.6e-3, moves |lambda| by less than 1e-9 of it: rtol 1e-9). Tolerance: a resonator of mass m on a base of apparent mass M rings at
#    w0 sqrt(1 + m / M), never lower than clamped. Here m is a wheel, 5.9 kg (its plate is
#    rigid on the hub), the four wheels together 23.6 kg in a collective mode; M, the hub's
#    apparent mass at a mount 1.118 m from its CoM, is at least 1 / (1/5160 + 1.118^2/11997)
#    = 3350 kg. So 0 <= f / f0 - 1 <= 23.6 / (2 * 3350) = 3.5e-3 (found: 6.7e-4 at most).
# 2. The spin axis and the disturbance axes turn with the module: `info` prints, for azimuth a
#    and tilt t, spin = (sin t cos a, sin t sin a, cos t) and e1 = R x = (cos t cos a,
#    cos t sin a, -sin t), to the 6 digits it prints.
# 3. Rotations stack in the caller's axes: `rotate A * B` is `rotate B rotate A` (same export).
. tests/golden/lib_model.sh
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
fail() { echo "pyramid: $*"; exit 1; }
"$PORTNET" modes netlists/rwa.pn --param Omega=0 --format csv -o "$dir/clamped.csv" || fail "modes of rwa.pn"
"$PORTNET" modes netlists/pyramid.pn --format csv -o "$dir/pyramid.csv" || fail "modes of pyramid.pn"
f0=$(awk 'BEGIN { k = 7.861e6; kt = 3.7e4; d = 0.06; m = 5.9; J = 0.063
	b = k * J + m * (k * d * d + kt); w2 = (b - sqrt(b * b - 4 * m * J * k * kt)) / (2 * m * J)
	printf "%.15g", sqrt(w2) / (2 * atan2(0, -1)) }')
awk -F, -v f0="$f0" 'NR > 1 && $2 > 1 { n++; if (n <= 2 && (($2 - f0) / f0) ^ 2 > 1e-18) bad = 1 }
	END { exit bad || n < 2 }' "$dir/clamped.csv" ||
	fail "the clamped RWA's rocking pair is not at its closed form $f0 Hz: $(cut -d, -f1-2 "$dir/clamped.csv")"
awk -F, -v f0="$f0" -v tol=3.5e-3 '
	NR == 1 || $2 <= 1 { next }
	{ n++; rel = $2 / f0 - 1
	  if (n <= 8 && (rel < -1e-9 || rel > tol)) { printf "mode %d at %.9g Hz is not the clamped %.9g Hz (%.3g)\n", $1, $2, f0, rel; bad = 1 }
	  if (n == 9 && rel <= tol) { printf "a ninth mode at %.9g Hz: more than the four rocking pairs\n", $2; bad = 1 }
	  for (k = 1; k <= 4; k++)
		if (!(k in lowest) && index($4, "rw[" k "].")) lowest[k] = rel }
	END {
		for (k = 1; k <= 4; k++)
			if (!(k in lowest) || lowest[k] < -1e-9 || lowest[k] > tol) {
				printf "rw[%d]: its lowest mode is not the clamped RWA%s\n", k, (k in lowest) ? sprintf("s (%.3g)", lowest[k]) : "s"; bad = 1 }
		exit bad }' "$dir/pyramid.csv" || fail "the modes at rest"
"$PORTNET" info netlists/pyramid.pn -o "$dir/info.txt" || fail "info"
awk -v t=54.7356 'BEGIN { pi = atan2(0, -1); t *= pi / 180 }
	/^  rw\[[1-4]\]\.wheel: e1/ {
		k = substr($1, 4, 1); a = (45 + 90 * (k - 1)) * pi / 180
		gsub(/[(),]/, " ")
		want = sprintf("%.6g %.6g %.6g %.6g %.6g %.6g", cos(t) * cos(a), cos(t) * sin(a), -sin(t),
		               sin(t) * cos(a), sin(t) * sin(a), cos(t))
		got = sprintf("%.6g %.6g %.6g %.6g %.6g %.6g", $3, $4, $5, $11, $12, $13)
		split(want, w, " "); split(got, g, " ")
		for (i = 1; i <= 6; i++) { d = w[i] - g[i]; if (d < 0) d = -d; if (d > 2e-6) { print "rw[" k "]: e1, spin " got ", expected " want; bad = 1 } }
		seen++ }
	END { if (seen != 4) { print "info printed " seen + 0 " wheels"; bad = 1 }; exit bad }' "$dir/info.txt" || fail "the wheel axes"
sed 's/rotate rot(z, azimuth) \* rot(y, tilt)/rotate rot(y, tilt) rotate rot(z, azimuth)/; s#include "rwa_module.pn"#include "'"$PWD"'/netlists/rwa_module.pn"#' \
	netlists/pyramid.pn > "$dir/stacked.pn"
grep -q 'rotate rot(y, tilt) rotate rot(z, azimuth)' "$dir/stacked.pn" || fail "the stacked variant was not written"
"$PORTNET" export netlists/pyramid.pn --param Omega=30 --format json -o "$dir/product.json" || fail "export"
"$PORTNET" export "$dir/stacked.pn" --param Omega=30 --format json -o "$dir/stacked.json" || fail "export of the stacked rotations"
models_equal "$dir/product.json" "$dir/stacked.json" 1e-12 || fail "rotate A * B and rotate B rotate A differ"
exit 0
