build2/obj/compiler/assemble_common.o: compiler/assemble_common.c \
 compiler/assemble_internal.h compiler/assemble.h compiler/causality.h \
 compiler/netlist.h compiler/ast.h compiler/arena.h compiler/diag.h \
 compiler/eval.h compiler/units.h compiler/model.h runtime/portnet.h \
 compiler/elements.h compiler/budget.h compiler/finite.h
compiler/assemble_internal.h:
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
compiler/elements.h:
compiler/budget.h:
compiler/finite.h:
