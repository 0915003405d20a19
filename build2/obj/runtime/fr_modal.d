build2/obj/runtime/fr_modal.o: runtime/fr_modal.c runtime/fr_modal.h \
 runtime/portnet.h runtime/storage.h
runtime/fr_modal.h:
runtime/portnet.h:
runtime/storage.h:
