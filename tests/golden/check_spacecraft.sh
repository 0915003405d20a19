# portnet check on the spacecraft: total mass 5240.3 kg and the composite CoM at O_SC
# (docs/MODEL.md §12), printed to 10 significant digits.
GOLDEN_UPDATE=$1
. tests/golden/lib.sh
golden_exact check_spacecraft "$PORTNET" check netlists/spacecraft.pn
