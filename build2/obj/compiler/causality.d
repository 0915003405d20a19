build2/obj/compiler/causality.o: compiler/causality.c \
 compiler/causality.h compiler/netlist.h compiler/ast.h compiler/arena.h \
 compiler/diag.h compiler/eval.h compiler/units.h compiler/elements.h \
 runtime/portnet.h
compiler/causality.h:
compiler/netlist.h:
compiler/ast.h:
compiler/arena.h:
compiler/diag.h:
compiler/eval.h:
compiler/units.h:
compiler/elements.h:
runtime/portnet.h:
