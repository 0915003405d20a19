build2/obj/compiler/eval.o: compiler/eval.c compiler/eval.h \
 compiler/ast.h compiler/arena.h compiler/diag.h compiler/units.h
compiler/eval.h:
compiler/ast.h:
compiler/arena.h:
compiler/diag.h:
compiler/units.h:
