#!/bin/sh
# coverage.sh BUILD [--files] — line and branch coverage of a build made with gcc --coverage
# after its tests ran (`make coverage` does both, in build/coverage). Plain gcov: for each
# source of runtime/, compiler/ and compiler/cli/ it reads gcov's summary of that .c file
# (inline functions of headers are counted in the objects that use them, so headers are left
# out rather than counted several times; so is the generated parser and lexer). Branches are
# "taken at least once", gcov -b's strict figure. --files adds one line per file.
BUILD=${1:-build/coverage}
files=${2:-}
command -v gcov >/dev/null || { echo "coverage: gcov not found (package gcc)" >&2; exit 2; }
ls "$BUILD"/obj/runtime/*.gcda >/dev/null 2>&1 ||
	{ echo "coverage: no .gcda under $BUILD/obj (build with --coverage and run the tests)" >&2; exit 2; }
for src in runtime/*.c compiler/*.c compiler/cli/*.c; do
	obj=$BUILD/obj/$(dirname "$src")
	case $src in
		runtime/*) layer=runtime ;;
		compiler/cli/*) layer=cli ;;
		*) layer=compiler ;;
	esac
	# A file no test reached has a .gcno and no .gcda: gcov counts all its lines as missed.
	gcov -b -n -o "$obj" "$src" 2>/dev/null | awk -v src="$src" -v layer="$layer" '
		/^File / { f = $2; gsub(/\047/, "", f); mine = (f == src) }
		mine && /^Lines executed:/ { split($2, p, /[:%]/); lines = $4; lhit = p[2] * lines / 100 }
		mine && /^Taken at least once:/ { split($4, p, /[:%]/); br = $6; bhit = p[2] * br / 100 }
		mine && /^No branches/ { br = 0; bhit = 0 }
		END { printf "%s %s %d %d %d %d\n", layer, src, lhit + 0.5, lines, bhit + 0.5, br }'
done | awk -v files="$files" '
function pct(a, b) { return b ? sprintf("%5.1f %%", 100 * a / b) : "    -  " }
function row(name, lh, l, bh, b) {
	printf "%-32s %6d / %-6d %s   %6d / %-6d %s\n", name, lh, l, pct(lh, l), bh, b, pct(bh, b)
}
BEGIN { printf "%-32s %-24s %s\n", "layer or file", "lines", "branches (taken)" }
{
	if (files == "--files") row("  " $2, $3, $4, $5, $6)
	lh[$1] += $3; l[$1] += $4; bh[$1] += $5; b[$1] += $6
	LH += $3; L += $4; BH += $5; B += $6
}
END {
	row("runtime (libportnet.a)", lh["runtime"], l["runtime"], bh["runtime"], b["runtime"])
	row("compiler (libpncompiler.a)", lh["compiler"], l["compiler"], bh["compiler"], b["compiler"])
	row("cli (libpncli.a, main.c)", lh["cli"], l["cli"], bh["cli"], b["cli"])
	row("total", LH, L, BH, B)
}'
