# A damping of 1e300 N*s/m on a 2 kg mass puts the overdamped poles near c/m = 5e299 rad/s:
# the modes table prints such a frequency in exponent form in its column (printed with %f it
# was 300 digits wide), and every line stays a table row (issue 17 audit).
out=$("$PORTNET" modes tests/golden/data/msd.pn --param c=1e300 2>&1) || { echo "modes_wide_frequency: failed: $out"; exit 1; }
wide=$(printf '%s\n' "$out" | awk 'length($2) > 14' | head -1)
[ -z "$wide" ] || { echo "modes_wide_frequency: a frequency wider than its column: $wide" | cut -c1-200; exit 1; }
printf '%s\n' "$out" | grep -q '^    7   7\.957747e+298 ' || { echo "modes_wide_frequency: mode 7 is not at 7.957747e+298 Hz:"; printf '%s\n' "$out" | cut -c1-120; exit 1; }
