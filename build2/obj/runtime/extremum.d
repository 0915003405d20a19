build2/obj/runtime/extremum.o: runtime/extremum.c runtime/portnet.h
runtime/portnet.h:
