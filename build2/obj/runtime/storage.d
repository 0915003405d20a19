build2/obj/runtime/storage.o: runtime/storage.c runtime/storage.h
runtime/storage.h:
