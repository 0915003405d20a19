build2/obj/compiler/resolve.o: compiler/resolve.c compiler/resolve.h \
 compiler/arena.h compiler/diag.h compiler/netlist.h compiler/ast.h \
 compiler/eval.h compiler/units.h compiler/budget.h compiler/declare.h \
 compiler/scope.h compiler/geom.h compiler/declare_analysis.h \
 compiler/declare_signals.h compiler/resolve_share.h
compiler/resolve.h:
compiler/arena.h:
compiler/diag.h:
compiler/netlist.h:
compiler/ast.h:
compiler/eval.h:
compiler/units.h:
compiler/budget.h:
compiler/declare.h:
compiler/scope.h:
compiler/geom.h:
compiler/declare_analysis.h:
compiler/declare_signals.h:
compiler/resolve_share.h:
