# The C emitter (issue 5): golden generated text, the paper's netlists compiled with gcc,
# clang and g++ under strict flags and checked against the compiler, refusals, and the
# harmonic-disturbance example. All in tests/codegen/run.sh; $1 is --update or empty.
sh tests/codegen/run.sh "$BUILD" "$1"
