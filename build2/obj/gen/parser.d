build2/obj/gen/parser.o: build2/gen/parser.c build2/gen/parser.h \
 compiler/ast_build.h compiler/ast.h compiler/arena.h compiler/diag.h \
 build2/gen/lexer.h
build2/gen/parser.h:
compiler/ast_build.h:
compiler/ast.h:
compiler/arena.h:
compiler/diag.h:
build2/gen/lexer.h:
