build2/obj/compiler/cli/cli_worst.o: compiler/cli/cli_worst.c \
 compiler/cli/analysis.h compiler/cli/cli.h compiler/compile.h \
 compiler/arena.h compiler/causality.h compiler/netlist.h compiler/ast.h \
 compiler/diag.h compiler/eval.h compiler/units.h compiler/model.h \
 runtime/portnet.h compiler/resolve.h compiler/netlist.h \
 compiler/cli/outfile.h compiler/diag.h compiler/cli/plot.h \
 compiler/arena.h compiler/cli/vary.h compiler/declare_analysis.h \
 compiler/scope.h compiler/geom.h compiler/escape.h compiler/lfr.h
compiler/cli/analysis.h:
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
compiler/cli/plot.h:
compiler/arena.h:
compiler/cli/vary.h:
compiler/declare_analysis.h:
compiler/scope.h:
compiler/geom.h:
compiler/escape.h:
compiler/lfr.h:
