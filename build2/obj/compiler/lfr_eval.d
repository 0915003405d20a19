build2/obj/compiler/lfr_eval.o: compiler/lfr_eval.c compiler/lfr.h \
 compiler/model.h runtime/portnet.h compiler/resolve.h compiler/arena.h \
 compiler/diag.h compiler/netlist.h compiler/ast.h compiler/eval.h \
 compiler/units.h
compiler/lfr.h:
compiler/model.h:
runtime/portnet.h:
compiler/resolve.h:
compiler/arena.h:
compiler/diag.h:
compiler/netlist.h:
compiler/ast.h:
compiler/eval.h:
compiler/units.h:
