# modes --band (issue 14): on a small model (below PN_MODES_ARNOLDI_MIN states, so dgeevx) the
# rows are those of `modes` whose frequency is in the band, in the same order, renumbered from
# 1, the same to the last digit; a band of 1 .. 100 Hz on rwa_on_spacecraft.pn keeps the
# spacecraft's and the bearing's modes and drops the slow gyroscopic pair and the zeros. A
# band with no mode gives the header alone; a bad band is a usage error (exit 2).
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
"$PORTNET" modes netlists/rwa_on_spacecraft.pn --format csv > "$dir/all.csv" || exit 1
"$PORTNET" modes netlists/rwa_on_spacecraft.pn --format csv --band 1:100 > "$dir/band.csv" || exit 1
awk -F, 'NR > 1 && $2 >= 1 && $2 <= 100 { $1 = ++k; print }' OFS=, "$dir/all.csv" > "$dir/expected"
tail -n +2 "$dir/band.csv" > "$dir/got"
[ -s "$dir/got" ] || { echo "modes_band: no rows in 1 .. 100 Hz"; exit 1; }
diff "$dir/expected" "$dir/got" || { echo "modes_band: --band rows differ from the modes in the band"; exit 1; }
[ "$(wc -l < "$dir/got")" -lt "$(($(wc -l < "$dir/all.csv") - 1))" ] || { echo "modes_band: nothing was left out"; exit 1; }
[ "$("$PORTNET" modes netlists/rwa_on_spacecraft.pn --band 5000:6000 | wc -l)" -eq 1 ] || { echo "modes_band: an empty band must print the header alone"; exit 1; }
"$PORTNET" modes netlists/rwa_on_spacecraft.pn --band 100:1 > /dev/null 2>&1
[ $? -eq 2 ] || { echo "modes_band: a bad band must exit 2"; exit 1; }
exit 0
