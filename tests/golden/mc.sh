# portnet mc (docs/ROBUST.md, Monte Carlo): the draws are bitwise the same for 1 and 2 threads,
# no sample's gain is above the certified upper bound of `portnet worst` at the same frequency,
# a sample recompiled with its printed params (sweep --param) gives its gain back, and the
# percentiles are the nearest-rank order statistics of the draws.
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
fail() { echo "mc: $*"; exit 1; }
msd=tests/unit/data/lfr_msd.pn
grid="0.5:10:24"
for t in 1 2; do
	"$PORTNET" mc $msd --from F --to acc --freq $grid --channel 1,1 --samples 3000 --seed 11 --threads $t \
		-o "$dir/p$t.csv" --draws "$dir/d$t.csv" 2> "$dir/err" || fail "mc --threads $t: $(cat "$dir/err")"
done
cmp -s "$dir/p1.csv" "$dir/p2.csv" || fail "percentiles differ between 1 and 2 threads"
cmp -s "$dir/d1.csv" "$dir/d2.csv" || fail "draws differ between 1 and 2 threads"
[ "$(head -1 "$dir/p1.csv")" = "freq_hz,nominal,min,p05,p25,p50,p75,p95,max" ] || fail "header: $(head -1 "$dir/p1.csv")"
[ "$(head -1 "$dir/d1.csv")" = "sample,freq_hz,gain,k,c,m1" ] || fail "draws header: $(head -1 "$dir/d1.csv")"
[ "$(wc -l < "$dir/d1.csv")" -eq $((3000 * 24 + 1)) ] || fail "expected 3000 x 24 draws"
"$PORTNET" mc $msd --from F --to acc --freq $grid --channel 1,1 --samples 3000 --seed 12 -o "$dir/p3.csv" 2> /dev/null ||
	fail "mc --seed 12"
cmp -s "$dir/p1.csv" "$dir/p3.csv" && fail "another seed gave the same percentiles"
# Never above the certified bound (to the rounding of two evaluations of Fu, 1e-9), and the
# params of every draw inside the box.
"$PORTNET" worst $msd --from F --to acc --freq $grid --channel 1,1 --refine -o "$dir/w.csv" 2> /dev/null || fail "worst"
awk -F, 'NR == FNR { if (FNR > 1) up[$1 + 0] = $4; next } FNR > 1 { f = $1 + 0
	if (!(f in up)) { print "no worst row at " f; bad = 1 }
	else if (up[f] != "inf" && $9 > up[f] * (1 + 1e-9)) { print f " Hz: sample max " $9 " above the certified " up[f]; bad = 1 }
	if (!($3 <= $4 && $4 <= $5 && $5 <= $6 && $6 <= $7 && $7 <= $8 && $8 <= $9)) { print f " Hz: percentiles out of order"; bad = 1 } }
	END { exit bad }' "$dir/w.csv" "$dir/p1.csv" || fail "a sample above the certified upper bound"
awk -F, 'FNR > 1 && ($4 < 640 || $4 > 960 || $5 < 0.2 || $5 > 1 || $6 < 1.8 || $6 > 2.2) { bad = 1 } END { exit bad }' \
	"$dir/d1.csv" || fail "a draw outside the box"
# The median at one frequency (the 13th): the ceil(N / 2)-th smallest of the draws there.
f=$(sed -n 14p "$dir/p1.csv" | cut -d, -f1)
med=$(awk -F, 'FNR > 1 && (FNR - 2) % 24 == 12 { print $3 }' "$dir/d1.csv" | sort -g | sed -n 1500p)
awk -v a="$med" -v b="$(sed -n 14p "$dir/p1.csv" | cut -d, -f6)" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(d <= 1e-11 * a) }' ||
	fail "median at $f Hz: draws give $med, percentiles $(sed -n 14p "$dir/p1.csv" | cut -d, -f6)"
# Three draws recompiled: the model compiled with the printed params gives the gain back.
for s in 0 1234 2999; do
	awk -F, -v s=$s 'FNR > 1 && $1 == s && NR % 7 == 3 { print; exit }' "$dir/d1.csv" > "$dir/row"
	[ -s "$dir/row" ] || awk -F, -v s=$s 'FNR > 1 && $1 == s { print; exit }' "$dir/d1.csv" > "$dir/row"
	IFS=, read -r n f g k c m < "$dir/row"
	got=$("$PORTNET" sweep $msd --from F --to acc --freq "$f:$f:1" --channel 1,1 --param "k=${k}N/m" \
		--param "c=${c}N*s/m" --param "m1=${m}kg" 2> /dev/null | awk -F, 'NR == 2 { print $4 }')
	awk -v a="$got" -v b="$g" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(a != "" && d <= 1e-9 * b) }' ||
		fail "sample $s at $f Hz: recompiled $got, mc $g"
done
# Seven params, sigma-max of a 6 x 6 block: threads again.
u=netlists/rwa_isolator_uncertain.pn
for t in 1 2; do
	"$PORTNET" mc $u --from d --to F --freq 5:500:6 --samples 101 --seed 3 --threads $t -o "$dir/r$t.csv" \
		--draws "$dir/rd$t.csv" 2> "$dir/err" || fail "mc rwa: $(cat "$dir/err")"
done
cmp -s "$dir/r1.csv" "$dir/r2.csv" && cmp -s "$dir/rd1.csv" "$dir/rd2.csv" || fail "rwa: 1 and 2 threads differ"
# Bad input: exit 2 with a message.
"$PORTNET" mc $msd --from F --to acc --freq $grid --samples 0 > /dev/null 2> "$dir/err"
[ $? -eq 2 ] && grep -q -- "--samples needs a whole number" "$dir/err" || fail "--samples 0: $(cat "$dir/err")"
"$PORTNET" mc $msd --from F --to acc --freq $grid --samples 10 --seed x > /dev/null 2> "$dir/err"
[ $? -eq 2 ] || fail "--seed x must exit 2"
exit 0
