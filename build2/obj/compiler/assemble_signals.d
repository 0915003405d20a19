build2/obj/compiler/assemble_signals.o: compiler/assemble_signals.c \
 compiler/assemble.h compiler/causality.h compiler/netlist.h \
 compiler/ast.h compiler/arena.h compiler/diag.h compiler/eval.h \
 compiler/units.h compiler/model.h runtime/portnet.h \
 compiler/assemble_loop.h compiler/assemble_signals.h compiler/budget.h
compiler/assemble.h:
compiler/causality.h:
compiler/netlist.h:
compiler/ast.h:
compiler/arena.h:
compiler/diag.h:
compiler/eval.h:
compiler/units.h:
compiler/model.h:
runtime/portnet.h:
compiler/assemble_loop.h:
compiler/assemble_signals.h:
compiler/budget.h:
