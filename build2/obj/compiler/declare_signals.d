build2/obj/compiler/declare_signals.o: compiler/declare_signals.c \
 compiler/declare_signals.h compiler/scope.h compiler/geom.h \
 compiler/netlist.h compiler/ast.h compiler/arena.h compiler/diag.h \
 compiler/eval.h compiler/units.h compiler/resolve.h compiler/budget.h \
 compiler/fields.h
compiler/declare_signals.h:
compiler/scope.h:
compiler/geom.h:
compiler/netlist.h:
compiler/ast.h:
compiler/arena.h:
compiler/diag.h:
compiler/eval.h:
compiler/units.h:
compiler/resolve.h:
compiler/budget.h:
compiler/fields.h:
