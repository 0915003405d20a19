build2/obj/compiler/cli/outfile.o: compiler/cli/outfile.c \
 compiler/cli/outfile.h compiler/diag.h
compiler/cli/outfile.h:
compiler/diag.h:
