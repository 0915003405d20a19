#!/bin/sh
# bench/bench_codegen.sh [BUILD] — the generated code's speed on the paper's netlists
# (docs/CODEGEN.md "Speed"): NAME_derivatives against a naive dense product, dense rows, the
# scatter form of before issue 16 and banded rows; NAME_step against a naive dense step; a new
# wheel speed; NAME_discretize. One run per model (the machine is shared), gcc -O2.
BUILD=${1:-build}
set -e
dir=$BUILD/bench/codegen
mkdir -p "$dir"
for spec in rwa:Omega rwa_isolator:Omega rwa_on_spacecraft:Omega rwa_isolator_on_spacecraft:Omega spacecraft:-; do
	name=${spec%%:*} param=${spec#*:}
	upper=$(echo "$name" | tr a-z A-Z)
	runtime= define=
	[ "$param" != - ] && runtime="--runtime-param $param=0:100" define="-DCG_PARAM=$param"
	"$BUILD/portnet" emit-c "netlists/$name.pn" -o "$dir/$name" $runtime --dt 1ms
	cc -std=c99 -O2 -I"$dir" -DCG_NAME="$name" -DCG_UPPER="$upper" -DCG_DT $define -include "$name.h" \
		bench/codegen_time.c "$dir/$name.c" -o "$dir/time_$name"
	"$dir/time_$name"
done
