build2/obj/compiler/cli/cli_dump.o: compiler/cli/cli_dump.c \
 compiler/cli/cli.h compiler/compile.h compiler/arena.h \
 compiler/causality.h compiler/netlist.h compiler/ast.h compiler/diag.h \
 compiler/eval.h compiler/units.h compiler/model.h runtime/portnet.h \
 compiler/resolve.h compiler/netlist.h compiler/cli/outfile.h \
 compiler/diag.h compiler/escape.h compiler/units.h
compiler/cli/cli.h:
compiler/compile.h:
compiler/arena.h:
compiler/causality.h:
compiler/netlist.h:
compiler/ast.h:
compiler/diag.h:
compiler/eval.h:
compiler/units.h:
compiler/model.h:
runtime/portnet.h:
compiler/resolve.h:
compiler/netlist.h:
compiler/cli/outfile.h:
compiler/diag.h:
compiler/escape.h:
compiler/units.h:
