build2/obj/runtime/mu_descent.o: runtime/mu_descent.c runtime/mu.h \
 runtime/portnet.h runtime/storage.h
runtime/mu.h:
runtime/portnet.h:
runtime/storage.h:
