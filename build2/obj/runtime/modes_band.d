build2/obj/runtime/modes_band.o: runtime/modes_band.c runtime/portnet.h \
 runtime/storage.h
runtime/portnet.h:
runtime/storage.h:
