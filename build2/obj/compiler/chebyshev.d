build2/obj/compiler/chebyshev.o: compiler/chebyshev.c \
 compiler/chebyshev.h
compiler/chebyshev.h:
