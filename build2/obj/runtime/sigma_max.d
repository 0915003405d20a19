build2/obj/runtime/sigma_max.o: runtime/sigma_max.c runtime/portnet.h \
 runtime/small_matrix.h runtime/storage.h
runtime/portnet.h:
runtime/small_matrix.h:
runtime/storage.h:
