build2/obj/runtime/fr_direct.o: runtime/fr_direct.c runtime/fr_direct.h \
 runtime/small_matrix.h
runtime/fr_direct.h:
runtime/small_matrix.h:
