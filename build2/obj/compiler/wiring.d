build2/obj/compiler/wiring.o: compiler/wiring.c compiler/wiring.h \
 compiler/arena.h compiler/diag.h compiler/netlist.h compiler/ast.h \
 compiler/eval.h compiler/units.h
compiler/wiring.h:
compiler/arena.h:
compiler/diag.h:
compiler/netlist.h:
compiler/ast.h:
compiler/eval.h:
compiler/units.h:
