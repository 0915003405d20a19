build2/obj/compiler/cli/numfmt.o: compiler/cli/numfmt.c \
 compiler/cli/numfmt.h compiler/arena.h
compiler/cli/numfmt.h:
compiler/arena.h:
