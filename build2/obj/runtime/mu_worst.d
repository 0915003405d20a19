build2/obj/runtime/mu_worst.o: runtime/mu_worst.c runtime/mu.h \
 runtime/portnet.h runtime/storage.h
runtime/mu.h:
runtime/portnet.h:
runtime/storage.h:
