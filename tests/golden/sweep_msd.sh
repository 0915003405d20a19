# The CLI's frequency response of a mass-spring-damper (tests/golden/data/msd.pn) against its
# closed form acc.x / F.Fx = -w^2 / (k - m w^2 + j c w), m = 2 kg, k = 800 N/m, c = 0.4 N*s/m:
# re, im and mag within 1e-10 of |G| (the CSV's %.12e keeps 13 digits), phase within 1e-8
# degree (where G is not 0), on a log grid through the resonance (3.18 Hz, zeta = 0.005) and on a linear grid.
check() {
	"$PORTNET" sweep tests/golden/data/msd.pn --from F --to acc --channel 1,1 --freq "$1" |
	awk -F, -v want_rows="$2" '
	function abs(x) { return x < 0 ? -x : x }
	NR == 1 { if ($0 != "freq_hz,re,im,mag,phase_deg") { print "header: " $0; bad = 1 }; next }
	{
		w = 2 * 3.14159265358979324 * $1; dr = 800 - 2 * w * w; di = 0.4 * w; d2 = dr * dr + di * di
		re = -w * w * dr / d2; im = w * w * di / d2; mag = sqrt(re * re + im * im)
		ph = atan2(im, re) * 180 / 3.14159265358979324
		if (abs($2 - re) > 1e-10 * mag || abs($3 - im) > 1e-10 * mag || abs($4 - mag) > 1e-10 * mag ||
		    (mag > 0 && abs($5 - ph) > 1e-8)) { print "row " NR ": " $0 " vs " re "," im "," mag "," ph; bad = 1 }
		rows++
	}
	END { if (rows != want_rows) { print rows " rows, expected " want_rows; bad = 1 }; exit bad }'
}
check 0.1:100:400:log 400 && check 0:50:101:lin 101
