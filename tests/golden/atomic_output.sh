# Outputs are written whole or not at all (issue 7): a run that fails, before or in the
# middle of its output, leaves the previous file byte for byte; no temporary file is left
# behind; a write error (/dev/full) is reported with exit 1.
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
out=$dir/modes.csv
"$PORTNET" modes netlists/rwa.pn --format csv -o "$out" || exit 1
cp "$out" "$dir/before"
"$PORTNET" modes tests/golden/data/fails_midway.pn --vary x=1:1:2 -o "$out" 2>/dev/null
[ $? -eq 1 ] || { echo "a failing run must exit 1"; exit 1; }
cmp -s "$out" "$dir/before" || { echo "a failing run changed the previous output"; exit 1; }
"$PORTNET" modes tests/golden/data/fails_midway.pn --param x=5 -o "$out" 2>/dev/null && exit 1
cmp -s "$out" "$dir/before" || { echo "a failing run changed the previous output"; exit 1; }
[ "$(ls "$dir" | wc -l)" -eq 2 ] || { echo "temporary files left behind: $(ls "$dir")"; exit 1; }
msg=$("$PORTNET" modes netlists/rwa.pn -o /dev/full 2>&1)
[ $? -eq 1 ] || { echo "writing to /dev/full must exit 1"; exit 1; }
case $msg in *"/dev/full"*) ;; *) echo "no message naming /dev/full: $msg"; exit 1;; esac
[ -c /dev/full ] || { echo "/dev/full was replaced"; exit 1; }
exit 0
