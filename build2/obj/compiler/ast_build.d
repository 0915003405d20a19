build2/obj/compiler/ast_build.o: compiler/ast_build.c \
 compiler/ast_build.h compiler/ast.h compiler/arena.h compiler/diag.h
compiler/ast_build.h:
compiler/ast.h:
compiler/arena.h:
compiler/diag.h:
