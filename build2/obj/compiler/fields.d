build2/obj/compiler/fields.o: compiler/fields.c compiler/fields.h \
 compiler/scope.h compiler/geom.h compiler/netlist.h compiler/ast.h \
 compiler/arena.h compiler/diag.h compiler/eval.h compiler/units.h \
 compiler/resolve.h
compiler/fields.h:
compiler/scope.h:
compiler/geom.h:
compiler/netlist.h:
compiler/ast.h:
compiler/arena.h:
compiler/diag.h:
compiler/eval.h:
compiler/units.h:
compiler/resolve.h:
