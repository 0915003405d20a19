build2/obj/compiler/emit_c_discrete.o: compiler/emit_c_discrete.c \
 compiler/emit_c.h compiler/chebyshev.h compiler/discrete.h \
 runtime/portnet.h compiler/model.h compiler/netlist.h compiler/ast.h \
 compiler/arena.h compiler/diag.h compiler/eval.h compiler/units.h
compiler/emit_c.h:
compiler/chebyshev.h:
compiler/discrete.h:
runtime/portnet.h:
compiler/model.h:
compiler/netlist.h:
compiler/ast.h:
compiler/arena.h:
compiler/diag.h:
compiler/eval.h:
compiler/units.h:
