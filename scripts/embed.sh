#!/bin/sh
# scripts/embed.sh TEMPLATE ARRAY — prints a C header holding TEMPLATE's code as
#     static const char *const ARRAY[] = { "line\n", ... };
# for the emitter to print (compiler/templates/, docs/CODEGEN.md). Only the lines after the
# template's marker line are taken (those before it make the template compile by itself);
# "pnmodel" becomes the emitter's word $p and "PNMODEL" $P (the model's name, in upper case).
# One literal per line keeps each far below the 4095 characters C guarantees for a string
# literal. Refuses (exit 1, file:line: error) a missing marker, a '$' in the code (it would
# read as a placeholder) and any character but printable ASCII and tab.
# POSIX sh and sed only: no xxd, no awk dialects.
template=$1 array=$2
marker='/* ==== emit-c copies every line below this one into NAME.c ='
export LC_ALL=C
if [ $# -ne 2 ] || [ ! -r "$template" ]; then
	echo "usage: scripts/embed.sh TEMPLATE ARRAY" >&2
	exit 2
fi
start=$(grep -n -F "$marker" "$template" | sed -n '1s/:.*//p')
if [ -z "$start" ]; then
	echo "$template: error: no marker line '$marker...'" >&2
	exit 1
fi
tab=$(printf '\t')
bad=$(sed -n "$((start + 1)),\$ {
	/[\$]/=
	/[^ -~$tab]/=
}" "$template" | sed -n 1p)
if [ -n "$bad" ]; then
	echo "$template:$bad: error: a '\$' or a character outside printable ASCII in template code" >&2
	exit 1
fi
echo "/* Generated from $template by scripts/embed.sh; do not edit. */"
echo "static const char *const $array[] = {"
sed -n "$((start + 1)),\$ {
	s/\\\\/\\\\\\\\/g
	s/\"/\\\\\"/g
	s/$tab/\\\\t/g
	s/pnmodel/\$p/g
	s/PNMODEL/\$P/g
	s/.*/$tab\"&\\\\n\",/p
}" "$template"
echo "};"
