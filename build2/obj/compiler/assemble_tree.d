build2/obj/compiler/assemble_tree.o: compiler/assemble_tree.c \
 compiler/assemble_internal.h compiler/assemble.h compiler/causality.h \
 compiler/netlist.h compiler/ast.h compiler/arena.h compiler/diag.h \
 compiler/eval.h compiler/units.h compiler/model.h runtime/portnet.h \
 compiler/elements.h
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
