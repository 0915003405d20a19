# portnet export: the Octave/MATLAB script defines A, B, C, D (as many rows and columns as
# the model has states, inputs and outputs) and the name cell arrays; the JSON carries the
# same numbers (%.17g in both); --from/--to keep those groups only; a bad --format exits 2
# and an unknown group exits 1.
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
fail() { echo "export: $*"; exit 1; }
"$PORTNET" export netlists/rwa.pn --format m -o "$dir/rwa.m" || fail "export --format m failed"
"$PORTNET" export netlists/rwa.pn --format json -o "$dir/rwa.json" || fail "export --format json failed"
"$PORTNET" export netlists/rwa.pn --format json --from d --to F -o "$dir/d_F.json" || fail "export --from d --to F failed"
# rows and columns of each matrix block in the script: NAME ROWS COLS
shape() {
	awk -v name="$1" '$0 == name " = [" { on = 1; next } on && $0 == "];" { on = 0 }
		on { rows++; if (NF != cols && cols) bad = 1; cols = NF } END { print rows + 0, cols + 0, bad + 0 }' "$dir/rwa.m"
}
[ "$(shape A)" = "12 12 0" ] || fail "A is not 12 x 12: $(shape A)"
[ "$(shape B)" = "12 6 0" ] || fail "B is not 12 x 6: $(shape B)"
[ "$(shape C)" = "6 12 0" ] || fail "C is not 6 x 12: $(shape C)"
[ "$(shape D)" = "6 6 0" ] || fail "D is not 6 x 6: $(shape D)"
grep -q "^StateName = {'rw.bearing.dq.x'; " "$dir/rwa.m" || fail "StateName missing"
grep -q "^InputName = {'d.Fx'; 'd.Fy'; 'd.Fz'; 'd.Tx'; 'd.Ty'; 'Tm'};" "$dir/rwa.m" || fail "InputName wrong"
grep -q "^OutputName = {'F.Fx'; " "$dir/rwa.m" || fail "OutputName missing"
grep -q '^  "nx": 12,' "$dir/rwa.json" && grep -q '^  "nu": 6,' "$dir/rwa.json" || fail "JSON sizes wrong"
grep -q '^  "nu": 5,' "$dir/d_F.json" && grep -q '"InputName": \["d.Fx", "d.Fy", "d.Fz", "d.Tx", "d.Ty"\]' "$dir/d_F.json" ||
	fail "--from d keeps the 5 disturbance inputs"
# the same numbers in both formats: every number of the script's A appears, in order, in the JSON's A
awk '$0 == "A = [" { on = 1; next } on && $0 == "];" { exit } on { for (i = 1; i <= NF; i++) print $i }' "$dir/rwa.m" > "$dir/a_m"
awk '/"A": \[/ { on = 1; next } on && /^  \],/ { exit } on { gsub(/[][,]/, " "); for (i = 1; i <= NF; i++) print $i }' "$dir/rwa.json" > "$dir/a_json"
[ -s "$dir/a_m" ] && cmp -s "$dir/a_m" "$dir/a_json" || fail "A differs between the script and the JSON"
"$PORTNET" export netlists/rwa.pn --format csv 2> /dev/null
[ $? -eq 2 ] || fail "--format csv must exit 2"
"$PORTNET" export netlists/rwa.pn --format m --from dd 2> /dev/null
[ $? -eq 1 ] || fail "an unknown --from must exit 1"
exit 0
