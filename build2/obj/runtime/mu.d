build2/obj/runtime/mu.o: runtime/mu.c runtime/mu.h runtime/portnet.h \
 runtime/storage.h
runtime/mu.h:
runtime/portnet.h:
runtime/storage.h:
