build2/obj/compiler/geom.o: compiler/geom.c compiler/geom.h
compiler/geom.h:
