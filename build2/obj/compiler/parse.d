build2/obj/compiler/parse.o: compiler/parse.c compiler/ast.h \
 compiler/arena.h compiler/diag.h compiler/ast_build.h \
 build2/gen/parser.h compiler/ast_build.h build2/gen/lexer.h \
 build2/gen/parser.h
compiler/ast.h:
compiler/arena.h:
compiler/diag.h:
compiler/ast_build.h:
build2/gen/parser.h:
compiler/ast_build.h:
build2/gen/lexer.h:
build2/gen/parser.h:
