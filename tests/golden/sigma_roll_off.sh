# Singular values where the response rolls off by cancellation: pointing.pn's disturbance to
# angle falls as 1/ω⁴ above the wheel's modes, from 7e-3 at 0.01 Hz to 4e-25 at 1 MHz.
# Reference: tests/golden/data/pointing_sigma_mpmath.txt, 40-digit LU and SVD of the
# exported model by mpmath (tests/golden/data/mpmath_sigma.py says how it was made).
# Each σ_i (of --sigma) and σ̄ (of --sigma-max) within 1e-9 σ̄ of it at every one of the 33
# frequencies (4 per decade); the fast path alone was off by 9e-6 at 1 kHz and by a factor 8
# at 100 kHz. The frequencies of the reference are the CSV's 13 digits: σ moves by less than
# 1e-10 over that rounding here (slope at most 4 decades per decade off the resonances).
net=netlists/pointing.pn
ref=tests/golden/data/pointing_sigma_mpmath.txt
check() {
	"$PORTNET" sweep $net --from d --to theta --freq 0.01:1e6:33 "$1" |
	awk -F, -v ref="$ref" -v what="$1" '
	function abs(x) { return x < 0 ? -x : x }
	BEGIN { while ((getline line < ref) > 0) { if (k++ == 0) continue; split(line, f, ","); for (i = 2; i <= 4; i++) want[k - 1, i] = f[i] } }
	NR == 1 { next }
	{
		r = NR - 1; top = want[r, 2]
		for (i = 2; i <= NF; i++)
			if (abs($i - want[r, i]) > 1e-9 * top) { print what " row " r " (" $1 " Hz) column " i ": " $i " vs " want[r, i]; bad = 1 }
		rows++
	}
	END { if (rows != 33) { print what ": " rows " rows, expected 33"; bad = 1 }; exit bad }'
}
check --sigma && check --sigma-max
