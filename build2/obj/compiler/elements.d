build2/obj/compiler/elements.o: compiler/elements.c compiler/elements.h \
 compiler/netlist.h compiler/ast.h compiler/arena.h compiler/diag.h \
 compiler/eval.h compiler/units.h runtime/portnet.h compiler/geom.h
compiler/elements.h:
compiler/netlist.h:
compiler/ast.h:
compiler/arena.h:
compiler/diag.h:
compiler/eval.h:
compiler/units.h:
runtime/portnet.h:
compiler/geom.h:
