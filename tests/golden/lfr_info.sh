# portnet info on an uncertain netlist prints the block structure of its linear-fractional
# representation (docs/ROBUST.md): each param's range and its repetitions, as assembled and
# reduced (the repetitions are checked against hand-worked degrees in tests/unit/test_lfr.c;
# this pins the report). export --lfr writes the same structure.
GOLDEN_UPDATE=$1
. tests/golden/lib.sh
fail() { echo "lfr_info: $*"; exit 1; }
golden_exact lfr_info sh -c "'$PORTNET' info netlists/rwa_isolator_uncertain.pn | sed -n '/^uncertain params/,\$p'" || exit 1
out=$("$PORTNET" export netlists/rwa_isolator_uncertain.pn --lfr --format json) || fail "export --lfr failed"
printf '%s\n' "$out" | grep -q '"lfr": {"nd": 29,' || fail "export --lfr: no 29 delta channels"
printf '%s\n' "$out" | grep -q '{"name": "k_iso", "kind": "uncertain", "nominal": 101300, "lo": 81040, "hi": 121560, "mid": 101300, "half": 20260, "repetitions": 6, "offset": 2}' ||
	fail "export --lfr: k_iso's block"
# --nominal: no uncertain param left, so no representation and no section.
"$PORTNET" info netlists/rwa_isolator_uncertain.pn --nominal | grep -q '^uncertain params' && fail "info --nominal still prints the LFR"
exit 0
