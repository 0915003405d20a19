build2/obj/runtime/mu_upper.o: runtime/mu_upper.c runtime/mu.h \
 runtime/portnet.h runtime/storage.h
runtime/mu.h:
runtime/portnet.h:
runtime/storage.h:
