build2/obj/runtime/sweep.o: runtime/sweep.c runtime/portnet.h \
 runtime/storage.h
runtime/portnet.h:
runtime/storage.h:
