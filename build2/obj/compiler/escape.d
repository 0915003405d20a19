build2/obj/compiler/escape.o: compiler/escape.c compiler/escape.h
compiler/escape.h:
