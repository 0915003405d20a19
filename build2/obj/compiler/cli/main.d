build2/obj/compiler/cli/main.o: compiler/cli/main.c compiler/cli/cli.h \
 compiler/compile.h compiler/arena.h compiler/causality.h \
 compiler/netlist.h compiler/ast.h compiler/diag.h compiler/eval.h \
 compiler/units.h compiler/model.h runtime/portnet.h compiler/resolve.h \
 compiler/netlist.h compiler/cli/outfile.h compiler/diag.h \
 compiler/cli/mpi_split.h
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
compiler/cli/mpi_split.h:
