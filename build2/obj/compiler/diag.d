build2/obj/compiler/diag.o: compiler/diag.c compiler/diag.h \
 compiler/arena.h
compiler/diag.h:
compiler/arena.h:
