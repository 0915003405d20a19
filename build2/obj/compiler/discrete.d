build2/obj/compiler/discrete.o: compiler/discrete.c compiler/discrete.h \
 runtime/portnet.h
compiler/discrete.h:
runtime/portnet.h:
