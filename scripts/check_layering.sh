#!/bin/sh
# check_layering.sh BUILD — the layering rules of docs/DESIGN.md checked on the objects of a
# build, from `nm` alone (POSIX sh and awk: CI has nothing else). It fails, naming the files
# and the symbols, on
#   (a) a cycle between compilation units: A uses a symbol B defines, and B (perhaps through
#       others) one A defines; such units cannot be read, tested or linked one at a time;
#   (b) an exported symbol whose prefix does not name its file: X.c exports X_* or F_*, F being
#       X up to its first underscore; in the runtime, pn_* declared in portnet.h or pni_X_* /
#       pni_F_* (a user program may define any other name); scripts/layering_allow.txt lists
#       the exceptions, each with its reason;
#   (c) a use against the layers: runtime -> compiler or cli, compiler -> cli.
# Objects: BUILD/obj/runtime (runtime), BUILD/obj/compiler and BUILD/obj/gen (compiler),
# BUILD/obj/compiler/cli (cli). LAYERING_ALLOW and LAYERING_HEADER override the allow-list and
# the public header (the script's own test uses them). Exit 0 clean, 1 on any finding, 2 usage.
BUILD=${1:-build}
root=$(cd "$(dirname "$0")/.." && pwd)
allow=${LAYERING_ALLOW:-$root/scripts/layering_allow.txt}
header=${LAYERING_HEADER:-$root/runtime/portnet.h}
for f in "$allow" "$header"; do
	[ -r "$f" ] || { echo "check_layering: cannot read $f" >&2; exit 2; }
done
objs=
for d in runtime compiler compiler/cli gen; do
	for o in "$BUILD"/obj/$d/*.o; do
		[ -f "$o" ] && objs="$objs $o"
	done
done
[ -n "$objs" ] || { echo "check_layering: no objects under $BUILD/obj (build first)" >&2; exit 2; }

# nm -A -P: "path: name type [value size]", one line per global symbol.
# shellcheck disable=SC2086
nm -g -A -P $objs | LC_ALL=C awk -v obj="$BUILD/obj/" -v header="$header" -v allow="$allow" '
function unit_of(path,   u) {
	u = substr(path, length(obj) + 1)
	sub(/\.o:$/, "", u)
	return u
}
function layer_of(u) {
	if (u ~ /^runtime\//) return 0
	if (u ~ /^compiler\/cli\//) return 2
	return 1
}
function starts(s, p) { return substr(s, 1, length(p)) == p }
function allowed(u, s,   n, i, p) {
	n = split(allow_of[u], p, " ")
	for (i = 1; i <= n; i++)
		if (starts(s, p[i])) return 1
	return 0
}
# The prefixes unit u may export under, as text for the message.
function rule_of(u,   x, f) {
	x = u; sub(/.*\//, "", x)
	f = x; sub(/_.*/, "", f)
	if (layer_of(u) == 0)
		return (f == x) ? "pn_ (in portnet.h) or pni_" x "_" : "pn_ (in portnet.h), pni_" x "_ or pni_" f "_"
	return (f == x) ? x "_" : x "_ or " f "_"
}
function prefix_ok(u, s,   x, f) {
	if (allowed(u, s)) return 1
	x = u; sub(/.*\//, "", x)
	f = x; sub(/_.*/, "", f)
	if (layer_of(u) == 0) {
		if (starts(s, "pn_")) return (s in public)
		return starts(s, "pni_" x "_") || starts(s, "pni_" f "_")
	}
	return starts(s, x "_") || starts(s, f "_")
}
function add_unit(u) {
	if (!(u in id)) { n_units++; id[u] = n_units; name[n_units] = u }
	return id[u]
}
BEGIN {
	while ((getline line < header) > 0)
		while (match(line, /pn_[A-Za-z0-9_]+/)) {
			public[substr(line, RSTART, RLENGTH)] = 1
			line = substr(line, RSTART + RLENGTH)
		}
	close(header)
	while ((getline line < allow) > 0) {
		sub(/#.*/, "", line)
		n = split(line, w, " ")
		if (n > 1 && !(w[1] in allow_of)) allow_unit[++n_allow] = w[1]
		for (i = 2; i <= n; i++) allow_of[w[1]] = allow_of[w[1]] " " w[i]
	}
	close(allow)
}
{
	u = unit_of($1); i = add_unit(u); s = $2; t = $3
	if (t == "U" || t == "w" || t == "v") {
		n_uses++; use_unit[n_uses] = i; use_sym[n_uses] = s
	} else {
		definer[s] = i
		if (prefix_ok(u, s)) next
		if (layer_of(u) == 0 && starts(s, "pn_"))
			bad[++n_bad] = "layering: " u ".o exports " s ", which the public header does not declare (pn_ is the public API; internal names start with pni_)"
		else
			bad[++n_bad] = "layering: " u ".o exports " s ": the prefix does not name its file (" rule_of(u) ", or an entry in scripts/layering_allow.txt)"
	}
}
END {
	for (k = 1; k <= n_allow; k++)
		if (!(allow_unit[k] in id))
			bad[++n_bad] = "layering: " allow ": entry " allow_unit[k] " names no object (stale: remove it)"
	# Edges a -> b with the symbols a takes from b, in nm order.
	for (k = 1; k <= n_uses; k++) {
		s = use_sym[k]
		if (!(s in definer)) continue
		a = use_unit[k]; b = definer[s]
		if (a == b) continue
		if (!((a, b) in edge)) { edge[a, b] = s; reach[a, b] = 1 }
		else edge[a, b] = edge[a, b] ", " s
		if (layer_of(name[a]) < layer_of(name[b]))
			bad[++n_bad] = "layering: " name[a] ".o uses " s " of " name[b] ".o: a lower layer calls a higher one (runtime < compiler < cli)"
	}
	for (m = 1; m <= n_units; m++)
		for (a = 1; a <= n_units; a++)
			if ((a, m) in reach)
				for (b = 1; b <= n_units; b++)
					if ((m, b) in reach) reach[a, b] = 1
	for (a = 1; a <= n_units; a++) {
		if ((a in done) || !((a, a) in reach)) continue
		members = ""; n_members = 0
		for (b = a; b <= n_units; b++)
			if (b == a || ((a, b) in reach && (b, a) in reach)) {
				done[b] = 1; member[++n_members] = b
				members = members " " name[b] ".o"
			}
		msg = "layering: cycle between" members ":"
		for (i = 1; i <= n_members; i++)
			for (j = 1; j <= n_members; j++)
				if ((member[i], member[j]) in edge)
					msg = msg "\n    " name[member[i]] ".o uses " edge[member[i], member[j]] " of " name[member[j]] ".o"
		bad[++n_bad] = msg
	}
	for (k = 1; k <= n_bad; k++) print bad[k]
	if (n_bad) {
		print "layering: " n_bad " finding(s) in " n_units " objects (scripts/check_layering.sh)"
		exit 1
	}
	print "layering: " n_units " objects, no cycle, every export named after its file, no use against the layers"
}'
