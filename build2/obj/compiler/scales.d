build2/obj/compiler/scales.o: compiler/scales.c compiler/scales.h \
 compiler/diag.h compiler/netlist.h compiler/ast.h compiler/arena.h \
 compiler/eval.h compiler/units.h
compiler/scales.h:
compiler/diag.h:
compiler/netlist.h:
compiler/ast.h:
compiler/arena.h:
compiler/eval.h:
compiler/units.h:
