build2/obj/compiler/lfr.o: compiler/lfr.c compiler/lfr_internal.h \
 compiler/causality.h compiler/netlist.h compiler/ast.h compiler/arena.h \
 compiler/diag.h compiler/eval.h compiler/units.h compiler/lfr.h \
 compiler/model.h runtime/portnet.h compiler/resolve.h compiler/compile.h \
 compiler/elements.h
compiler/lfr_internal.h:
compiler/causality.h:
compiler/netlist.h:
compiler/ast.h:
compiler/arena.h:
compiler/diag.h:
compiler/eval.h:
compiler/units.h:
compiler/lfr.h:
compiler/model.h:
runtime/portnet.h:
compiler/resolve.h:
compiler/compile.h:
compiler/elements.h:
