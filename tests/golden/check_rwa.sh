# portnet check on the clamped RWA: inventory, global positions, rigid totals (hand check:
# 2.02 + 5.9 = 7.92 kg; CoM z = 5.9 * 0.0694 / 7.92 = 0.0516995 m).
GOLDEN_UPDATE=$1
. tests/golden/lib.sh
golden_exact check_rwa "$PORTNET" check netlists/rwa.pn
