build2/obj/compiler/finite.o: compiler/finite.c compiler/finite.h \
 compiler/diag.h compiler/model.h runtime/portnet.h compiler/netlist.h \
 compiler/ast.h compiler/arena.h compiler/eval.h compiler/units.h
compiler/finite.h:
compiler/diag.h:
compiler/model.h:
runtime/portnet.h:
compiler/netlist.h:
compiler/ast.h:
compiler/arena.h:
compiler/eval.h:
compiler/units.h:
