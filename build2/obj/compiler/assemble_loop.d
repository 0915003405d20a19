build2/obj/compiler/assemble_loop.o: compiler/assemble_loop.c \
 compiler/assemble_loop.h runtime/portnet.h
compiler/assemble_loop.h:
runtime/portnet.h:
