build2/obj/runtime/fr_sparse.o: runtime/fr_sparse.c runtime/fr_sparse.h \
 runtime/portnet.h runtime/storage.h
runtime/fr_sparse.h:
runtime/portnet.h:
runtime/storage.h:
