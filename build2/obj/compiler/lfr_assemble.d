build2/obj/compiler/lfr_assemble.o: compiler/lfr_assemble.c \
 compiler/assemble_internal.h compiler/assemble.h compiler/causality.h \
 compiler/netlist.h compiler/ast.h compiler/arena.h compiler/diag.h \
 compiler/eval.h compiler/units.h compiler/model.h runtime/portnet.h \
 compiler/elements.h compiler/lfr_internal.h compiler/lfr.h \
 compiler/resolve.h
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
compiler/lfr_internal.h:
compiler/lfr.h:
compiler/resolve.h:
