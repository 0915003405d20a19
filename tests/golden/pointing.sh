# portnet pointing on the paper's set-up, without and with the isolator: the RPE margins per
# axis at 10, 30 and 50 Hz in both normalisations, and the harmonic response. Read against
# docs/MODEL.md §13 (the envelope reading passes on all axes, as the paper concludes; the fixed
# reading fails at low frequency) and tests/unit/test_pointing.c (the loop itself, and the
# margins against a dense search). Margins and amplitudes are printed to 7 digits: each is the
# extremum, found between the grid's points, within 2e-14 of a dense search (measured;
# docs/ANALYSES.md), so the digits do not hang on the grid. Where they are (flat there, known
# to about 1e-10) is printed to 6.
GOLDEN_UPDATE=$1
. tests/golden/lib.sh
golden_exact pointing_report "$PORTNET" pointing netlists/pointing.pn &&
golden_exact pointing_isolator_report "$PORTNET" pointing netlists/pointing_isolator.pn
