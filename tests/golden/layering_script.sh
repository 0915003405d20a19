#!/bin/sh
# The layering check (scripts/check_layering.sh) on tiny objects compiled here: a clean set
# must pass, and a set with a cycle, exports named after no file, uses against the layers and
# a stale allow-list entry must fail naming every one of them, and nothing else.
set -u
CC=${CODEGEN_CC:-cc}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "layering_script: $*"; exit 1; }

# unit DIR NAME SOURCE: compiles SOURCE into $tmp/SET/obj/DIR/NAME.o for the current SET.
unit() {
	mkdir -p "$tmp/$set/obj/$1"
	printf '%s\n' "$3" > "$tmp/$set/$2.c"
	"$CC" -std=c11 -O0 -c -o "$tmp/$set/obj/$1/$2.o" "$tmp/$set/$2.c" || fail "cannot compile $2.c"
}
printf 'int pn_ss_good(void);\n' > "$tmp/portnet.h"
printf '# test allow-list\ncompiler/geom mat3_   # math names\ncompiler/cli/main main\n' > "$tmp/allow_clean"
printf 'compiler/geom mat3_\ncompiler/gone gone_  # the file was removed\n' > "$tmp/allow_dirty"

set=clean
unit runtime ss 'int pni_ss_helper(void) { return 1; } int pn_ss_good(void) { return pni_ss_helper(); }'
unit compiler geom 'double mat3_trace(const double *m) { return m[0] + m[4] + m[8]; }'
unit compiler compile 'int pn_ss_good(void); double mat3_trace(const double *m);
const int compile_table[2] = {1, 2};
int compile_run(void) { double m[9] = {0}; return pn_ss_good() + (int)mat3_trace(m); }'
unit compiler/cli cli_modes 'int compile_run(void); int cli_modes_run(void) { return compile_run(); }
int cli_usage(void) { return 2; }'
unit compiler/cli main 'int cli_modes_run(void); int main(void) { return cli_modes_run(); }'

set=dirty
unit runtime ss 'int compile_run(void);
int pn_ss_good(void) { return 0; }
int pn_secret(void) { return 1; }
int ss_helper(void) { return compile_run(); }'
unit compiler geom 'double mat3_trace(const double *m) { return m[0] + m[4] + m[8]; }'
unit compiler compile 'int cli_usage(void); int counter;
int compile_run(void) { return cli_usage() + counter; }'
unit compiler resolve 'int declare_element(int); int resolve_netlist(int n) { return n ? declare_element(n - 1) : 0; }'
unit compiler declare 'int resolve_netlist(int);
int declare_element(int n) { return resolve_netlist(n); }
int fields_read(void) { return 3; }'
unit compiler/cli cli_modes 'int cli_usage(void) { return 2; }'

out=$(LAYERING_ALLOW="$tmp/allow_clean" LAYERING_HEADER="$tmp/portnet.h" \
	sh scripts/check_layering.sh "$tmp/clean" 2>&1)
[ $? -eq 0 ] || { printf '%s\n' "$out"; fail "a clean set of objects was refused"; }

out=$(LAYERING_ALLOW="$tmp/allow_dirty" LAYERING_HEADER="$tmp/portnet.h" \
	sh scripts/check_layering.sh "$tmp/dirty" 2>&1)
status=$?
[ $status -eq 1 ] || { printf '%s\n' "$out"; fail "exit $status on the bad set, not 1"; }
printf '%s\n' "$out" | sed "s|$tmp/||" > "$tmp/actual"
cat > "$tmp/expected" <<'EOF'
layering: runtime/ss.o exports pn_secret, which the public header does not declare (pn_ is the public API; internal names start with pni_)
layering: runtime/ss.o exports ss_helper: the prefix does not name its file (pn_ (in portnet.h) or pni_ss_, or an entry in scripts/layering_allow.txt)
layering: compiler/compile.o exports counter: the prefix does not name its file (compile_, or an entry in scripts/layering_allow.txt)
layering: compiler/declare.o exports fields_read: the prefix does not name its file (declare_, or an entry in scripts/layering_allow.txt)
layering: allow_dirty: entry compiler/gone names no object (stale: remove it)
layering: runtime/ss.o uses compile_run of compiler/compile.o: a lower layer calls a higher one (runtime < compiler < cli)
layering: compiler/compile.o uses cli_usage of compiler/cli/cli_modes.o: a lower layer calls a higher one (runtime < compiler < cli)
layering: cycle between compiler/declare.o compiler/resolve.o:
    compiler/declare.o uses resolve_netlist of compiler/resolve.o
    compiler/resolve.o uses declare_element of compiler/declare.o
layering: 8 finding(s) in 6 objects (scripts/check_layering.sh)
EOF
diff -u "$tmp/expected" "$tmp/actual" || fail "the findings on the bad set differ"
