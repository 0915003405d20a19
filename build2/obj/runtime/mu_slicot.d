build2/obj/runtime/mu_slicot.o: runtime/mu_slicot.c runtime/mu.h \
 runtime/portnet.h runtime/storage.h
runtime/mu.h:
runtime/portnet.h:
runtime/storage.h:
