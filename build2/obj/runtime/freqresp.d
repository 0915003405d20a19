build2/obj/runtime/freqresp.o: runtime/freqresp.c runtime/portnet.h \
 runtime/fr_direct.h runtime/fr_modal.h runtime/fr_sparse.h \
 runtime/small_matrix.h runtime/storage.h
runtime/portnet.h:
runtime/fr_direct.h:
runtime/fr_modal.h:
runtime/fr_sparse.h:
runtime/small_matrix.h:
runtime/storage.h:
