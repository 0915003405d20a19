build2/obj/runtime/status.o: runtime/status.c runtime/portnet.h
runtime/portnet.h:
