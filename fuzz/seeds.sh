#!/bin/sh
# seeds.sh — collects the fuzzing seeds into DIR: every netlist in netlists/, tests/errors/ and
# tests/golden/data/. An error case whose NAME.cmd passes --param NAME=VALUE gets those as leading
# "#--param NAME=VALUE" lines, which fuzz_compile.c turns into overrides.
# With --cli, the seeds of fuzz_cli.c: a first line of arguments, then the netlist. An error
# case's seed has its NAME.cmd (check without one); every other netlist gets one seed per
# command that reads a netlist alone and is quick (run and pointing of the examples take over
# 20 s under the sanitizers), and one for compare of two golden CSV files.
# Usage: fuzz/seeds.sh [--cli] DIR (run from the top of the tree). Existing files in DIR are replaced.
set -eu
cli=
[ "${1:-}" = --cli ] && { cli=1; shift; }
dir=${1:?usage: fuzz/seeds.sh [--cli] DIR}
mkdir -p "$dir"
# The commands that need nothing but the netlist (the others find their options by mutation
# from the dictionary, and from the error cases' command lines).
cli_commands='check|info|info --json|modes|modes --format csv|export --format m|export --format json|emit-c -o em'
for pn in netlists/*.pn tests/errors/*.pn tests/golden/data/*.pn; do
	[ -f "$pn" ] || continue
	base=$dir/$(printf '%s' "${pn%.pn}" | tr / _)
	cmd=${pn%.pn}.cmd
	if [ -n "$cli" ]; then
		case $pn in
		tests/errors/*) { if [ -f "$cmd" ]; then head -n 1 "$cmd"; else echo check; fi; cat "$pn"; } > "$base.pn";;
		*) IFS='|'; k=0
		   for c in $cli_commands; do
			k=$((k + 1)); { printf '%s\n' "$c"; cat "$pn"; } > "$base.$k.pn"
		   done; unset IFS;;
		esac
		continue
	fi
	seed=$base.pn
	: > "$seed"
	if [ -f "$cmd" ]; then
		set -- $(cat "$cmd")
		while [ $# -gt 0 ]; do
			case $1 in
			--param) [ $# -gt 1 ] && printf '#--param %s\n' "$2" >> "$seed";;
			--param=*) printf '#--param %s\n' "${1#--param=}" >> "$seed";;
			esac
			shift
		done
	fi
	cat "$pn" >> "$seed"
done
if [ -n "$cli" ]; then
	k=0
	for csv in $(find tests/golden -name "*.csv" | sort | head -n 4); do
		[ -f "$csv" ] || continue
		k=$((k + 1))
		{ echo 'compare @ @2 --rtol 1e-9'; cat "$csv"; echo '#--'; cat "$csv"; } > "$dir/compare.$k.pn"
	done
fi
echo "fuzz/seeds.sh: $(ls "$dir" | wc -l) seeds in $dir"
