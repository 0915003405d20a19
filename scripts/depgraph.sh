#!/bin/sh
# depgraph.sh [--dot] BUILD — the dependency graph of a build's objects, from `nm` (as
# scripts/check_layering.sh reads it): which object uses a symbol which other one defines.
# Text (the default) lists each layer bottom-up; an object's level is 0 if it uses no other
# object of the project and otherwise one more than the highest level it uses, so an object
# only ever depends on lower lines. Objects of another layer are written with their layer
# (runtime/ss). --dot prints the same graph for Graphviz (dot -Tsvg). docs/DESIGN.md shows
# the text output; regenerate it with `make && sh scripts/depgraph.sh build`.
format=text
[ "${1:-}" = --dot ] && { format=dot; shift; }
BUILD=${1:-build}
objs=
for d in runtime compiler compiler/cli gen; do
	for o in "$BUILD"/obj/$d/*.o; do
		[ -f "$o" ] && objs="$objs $o"
	done
done
[ -n "$objs" ] || { echo "depgraph: no objects under $BUILD/obj (build first)" >&2; exit 2; }

# shellcheck disable=SC2086
nm -g -A -P $objs | LC_ALL=C awk -v obj="$BUILD/obj/" -v format="$format" '
function unit_of(path,   u) {
	u = substr(path, length(obj) + 1)
	sub(/\.o:$/, "", u)
	sub(/^compiler\/cli\//, "cli/", u)
	sub(/^gen\//, "compiler/", u)   # the generated parser and lexer belong to the compiler
	return u
}
function layer_of(u) { sub(/\/.*/, "", u); return u }
function rank_of(u,   l) { l = layer_of(u); return l == "runtime" ? 0 : l == "compiler" ? 1 : 2 }
function short(u, from) { return layer_of(u) == layer_of(from) ? substr(u, index(u, "/") + 1) : u }
function add_unit(u) {
	if (!(u in id)) { n++; id[u] = n; name[n] = u }
	return id[u]
}
{
	i = add_unit(unit_of($1))
	if ($3 == "U" || $3 == "w" || $3 == "v") { n_uses++; user[n_uses] = i; sym[n_uses] = $2 }
	else definer[$2] = i
}
END {
	for (k = 1; k <= n_uses; k++) {
		if (!(sym[k] in definer)) continue
		a = user[k]; b = definer[sym[k]]
		if (a != b && !((a, b) in edge)) { edge[a, b] = 1; n_edges++ }
	}
	# Objects on a cycle (mutually reachable) share one level, the cycle marked: the levels are
	# those of the graph with each cycle drawn together as one node, so they stay finite.
	for (a = 1; a <= n; a++) for (b = 1; b <= n; b++) if ((a, b) in edge) reach[a, b] = 1
	for (m = 1; m <= n; m++)
		for (a = 1; a <= n; a++)
			if ((a, m) in reach)
				for (b = 1; b <= n; b++)
					if ((m, b) in reach) reach[a, b] = 1
	for (a = 1; a <= n; a++) {
		level[a] = 0; comp[a] = a
		for (b = 1; b < a; b++)
			if ((a, b) in reach && (b, a) in reach) { comp[a] = comp[b]; break }
	}
	for (pass = 0; pass <= n; pass++)
		for (a = 1; a <= n; a++)
			for (b = 1; b <= n; b++)
				if ((a, b) in edge && comp[a] != comp[b] && level[a] < level[b] + 1) {
					level[a] = level[b] + 1
					for (c = 1; c <= n; c++) if (comp[c] == comp[a]) level[c] = level[a]
				}
	if (format == "dot") {
		print "digraph objects {\n\trankdir=BT;\n\tnode [shape=box, fontname=monospace];"
		for (r = 0; r <= 2; r++) {
			print "\tsubgraph cluster_" r " {"
			for (a = 1; a <= n; a++)
				if (rank_of(name[a]) == r) {
					if (!label) print "\t\tlabel=\"" layer_of(name[a]) "\";"
					label = 1
					print "\t\t\"" name[a] "\";"
				}
			print "\t}"
			label = 0
		}
		for (a = 1; a <= n; a++)
			for (b = 1; b <= n; b++)
				if ((a, b) in edge) print "\t\"" name[a] "\" -> \"" name[b] "\";"
		print "}"
		exit 0
	}
	for (a = 1; a <= n; a++) {
		deps = ""
		for (b = 1; b <= n; b++)
			if ((a, b) in edge) deps = deps " " short(name[b], name[a])
		lv = ((a, a) in reach) ? level[a] " cyc" : level[a]
		printf "%d %03d %s\t  %-5s %-18s%s\n", rank_of(name[a]), level[a], name[a], lv, \
			short(name[a], name[a]), deps == "" ? "" : " ->" deps
	}
	printf "9 999 ~\t%d objects, %d edges (%s)\n", n, n_edges, "scripts/depgraph.sh"
}' | { [ "$format" = dot ] && cat || LC_ALL=C sort -k1,1n -k2,2n -k3,3 | awk -F '\t' '
	{ split($1, key, " "); layer = key[3]; sub(/\/.*/, "", layer) }
	layer != last && layer != "~" {
		print (last == "" ? "" : "\n") layer (layer == "runtime" ? " (libportnet.a)" : layer == "compiler" ? " (libpncompiler.a)" : " (libpncli.a, main.o)")
		print "  level object             uses"
		last = layer
	}
	layer == "~" { print "" }
	{ line = $2; sub(/ +$/, "", line); print line }'; }
