build2/obj/runtime/ss.o: runtime/ss.c runtime/portnet.h runtime/storage.h
runtime/portnet.h:
runtime/storage.h:
