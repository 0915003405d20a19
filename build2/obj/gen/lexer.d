build2/obj/gen/lexer.o: build2/gen/lexer.c compiler/ast_build.h \
 compiler/ast.h compiler/arena.h compiler/diag.h build2/gen/parser.h
compiler/ast_build.h:
compiler/ast.h:
compiler/arena.h:
compiler/diag.h:
build2/gen/parser.h:
