build2/obj/runtime/modes.o: runtime/modes.c runtime/portnet.h \
 runtime/storage.h
runtime/portnet.h:
runtime/storage.h:
