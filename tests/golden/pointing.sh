# portnet pointing on the paper's set-up: the RPE margins per axis at 10, 30 and 50 Hz in both
# normalisations, and the harmonic response. Read against MODEL.md §13 (the envelope reading
# passes on all axes, as the paper concludes; the fixed reading fails at low frequency) and
# tests/unit/test_pointing.c (the loop itself). Printed to 4 digits.
GOLDEN_UPDATE=$1
. tests/golden/lib.sh
golden_exact pointing_report "$PORTNET" pointing netlists/pointing.pn
