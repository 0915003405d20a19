build2/obj/runtime/sigma_jacobi.o: runtime/sigma_jacobi.c \
 runtime/portnet.h runtime/small_matrix.h runtime/storage.h
runtime/portnet.h:
runtime/small_matrix.h:
runtime/storage.h:
