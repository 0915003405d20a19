build2/obj/compiler/sha256.o: compiler/sha256.c compiler/sha256.h
compiler/sha256.h:
