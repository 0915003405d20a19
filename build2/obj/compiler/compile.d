build2/obj/compiler/compile.o: compiler/compile.c compiler/compile.h \
 compiler/arena.h compiler/causality.h compiler/netlist.h compiler/ast.h \
 compiler/diag.h compiler/eval.h compiler/units.h compiler/model.h \
 runtime/portnet.h compiler/resolve.h compiler/assemble.h \
 compiler/assemble_signals.h compiler/finite.h compiler/scales.h \
 compiler/wiring.h
compiler/compile.h:
compiler/arena.h:
compiler/causality.h:
compiler/netlist.h:
compiler/ast.h:
compiler/diag.h:
compiler/eval.h:
compiler/units.h:
compiler/model.h:
runtime/portnet.h:
compiler/resolve.h:
compiler/assemble.h:
compiler/assemble_signals.h:
compiler/finite.h:
compiler/scales.h:
compiler/wiring.h:
