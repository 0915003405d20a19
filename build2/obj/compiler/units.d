build2/obj/compiler/units.o: compiler/units.c compiler/units.h \
 compiler/arena.h
compiler/units.h:
compiler/arena.h:
