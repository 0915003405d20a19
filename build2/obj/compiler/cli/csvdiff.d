build2/obj/compiler/cli/csvdiff.o: compiler/cli/csvdiff.c \
 compiler/cli/csvdiff.h compiler/arena.h compiler/diag.h
compiler/cli/csvdiff.h:
compiler/arena.h:
compiler/diag.h:
