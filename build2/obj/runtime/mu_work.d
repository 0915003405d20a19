build2/obj/runtime/mu_work.o: runtime/mu_work.c runtime/mu.h \
 runtime/portnet.h
runtime/mu.h:
runtime/portnet.h:
