build2/obj/compiler/cli/plot.o: compiler/cli/plot.c compiler/cli/plot.h \
 compiler/arena.h compiler/escape.h compiler/cli/outfile.h \
 compiler/diag.h
compiler/cli/plot.h:
compiler/arena.h:
compiler/escape.h:
compiler/cli/outfile.h:
compiler/diag.h:
