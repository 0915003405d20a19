#!/bin/sh
# The paper's demo (make demo): the RWA of Sanfedino et al. 2018 on its flexible spacecraft.
set -e
PORTNET=${1:-build/portnet}
cd "$(dirname "$0")/.."
say() { printf '\n== %s\n' "$*"; }

say "The RWA netlist, resolved (portnet check netlists/rwa.pn)"
$PORTNET check netlists/rwa.pn

say "The flexible spacecraft alone: rigid totals (docs/MODEL.md §12: 5240.3 kg, CoM at O_SC)"
$PORTNET check netlists/spacecraft.pn | sed -n '/rigid totals/,$p'

say "How portnet assembled the RWA on the spacecraft (portnet info)"
$PORTNET info netlists/rwa_on_spacecraft.pn | sed -n '1,/^states:/p'

say "Modes of the RWA on the spacecraft at Omega = 30 Hz (paper: 89.9, 111, 217.2, 231.9 Hz)"
$PORTNET modes netlists/rwa_on_spacecraft.pn --param Omega=30 | awk 'NR == 1 || $2 > 50'

say "At Omega = 0 the bearing modes are double (about 100.25 and 223.5 Hz)"
$PORTNET modes netlists/rwa_on_spacecraft.pn --param Omega=0 | awk 'NR == 1 || $2 > 50'

say "With the isolator: the bearing modes move up and are damped"
$PORTNET modes netlists/rwa_isolator_on_spacecraft.pn | awk 'NR == 1 || $2 > 5'

say "Largest singular value of d -> acc across the bearing modes, with and without isolator"
echo "freq_hz        sigma_1 (no isolator)  sigma_1 (isolator)"
$PORTNET sweep netlists/rwa_on_spacecraft.pn --from d --to acc --freq 50:250:9:lin --sigma > build/demo_bare.csv
$PORTNET sweep netlists/rwa_isolator_on_spacecraft.pn --from d --to acc --freq 50:250:9:lin --sigma > build/demo_iso.csv
paste -d, build/demo_bare.csv build/demo_iso.csv | awk -F, 'NR > 1 { printf "%-14.6g %-22.4e %.4e\n", $1, $2, $8 }'

say "Pointing budget at 30 Hz (envelope normalisation, docs/MODEL.md §13)"
$PORTNET pointing netlists/pointing.pn --analysis rpe | sed -n '/30 Hz/,/axis z/p'
