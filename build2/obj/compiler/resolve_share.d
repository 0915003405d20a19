build2/obj/compiler/resolve_share.o: compiler/resolve_share.c \
 compiler/resolve_share.h compiler/scope.h compiler/geom.h \
 compiler/netlist.h compiler/ast.h compiler/arena.h compiler/diag.h \
 compiler/eval.h compiler/units.h compiler/resolve.h
compiler/resolve_share.h:
compiler/scope.h:
compiler/geom.h:
compiler/netlist.h:
compiler/ast.h:
compiler/arena.h:
compiler/diag.h:
compiler/eval.h:
compiler/units.h:
compiler/resolve.h:
