build2/obj/runtime/campbell.o: runtime/campbell.c runtime/portnet.h \
 runtime/storage.h
runtime/portnet.h:
runtime/storage.h:
