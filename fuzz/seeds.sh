#!/bin/sh
# seeds.sh — collects the fuzzing seeds into DIR: every netlist in netlists/, tests/errors/ and
# tests/golden/data/. An error case whose NAME.cmd passes --param NAME=VALUE gets those as leading
# "#--param NAME=VALUE" lines, which fuzz_compile.c turns into overrides.
# Usage: fuzz/seeds.sh DIR (run from the top of the tree). Existing files in DIR are replaced.
set -eu
dir=${1:?usage: fuzz/seeds.sh DIR}
mkdir -p "$dir"
for pn in netlists/*.pn tests/errors/*.pn tests/golden/data/*.pn; do
	[ -f "$pn" ] || continue
	seed=$dir/$(printf '%s' "${pn%.pn}" | tr / _).pn
	: > "$seed"
	cmd=${pn%.pn}.cmd
	if [ -f "$cmd" ]; then
		set -- $(cat "$cmd")
		while [ $# -gt 0 ]; do
			case $1 in
			--param) [ $# -gt 1 ] && printf '#--param %s\n' "$2" >> "$seed"; shift;;
			--param=*) printf '#--param %s\n' "${1#--param=}" >> "$seed";;
			esac
			shift
		done
	fi
	cat "$pn" >> "$seed"
done
echo "fuzz/seeds.sh: $(ls "$dir" | wc -l) seeds in $dir"
