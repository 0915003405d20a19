build2/obj/runtime/mu_lower.o: runtime/mu_lower.c runtime/mu.h \
 runtime/portnet.h runtime/storage.h
runtime/mu.h:
runtime/portnet.h:
runtime/storage.h:
