build2/obj/compiler/model.o: compiler/model.c compiler/model.h \
 runtime/portnet.h
compiler/model.h:
runtime/portnet.h:
