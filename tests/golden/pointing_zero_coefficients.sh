# A pointing block whose five harmonic coefficients are all zero: no disturbance reaches the
# attitude, so sigma is 0 on every axis and the margin eps_max / (|W_RPE| sigma) is infinite:
# each axis must print "margin inf ... PASS". The budget printer used to read uninitialised
# memory here (issue 17, valgrind): `make valgrind` runs this case under memcheck with the
# rest of the suite (tests/golden/valgrind.sh).
net=tests/golden/data/pointing_zero_coefficients.pn
out=$("$PORTNET" pointing "$net" 2>&1) || { echo "pointing_zero_coefficients: failed: $out"; exit 1; }
n=$(printf '%s\n' "$out" | grep -c '^  axis [xyz]: margin inf at .* PASS')
[ "$n" -eq 3 ] || { echo "pointing_zero_coefficients: expected three infinite margins:"; printf '%s\n' "$out"; exit 1; }
