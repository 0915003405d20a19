# portnet — make | make demo | make test | make asan | make coverage | make bench | make golden-update | make clean
# Sources are found by wildcard: a new .c in runtime/, compiler/ or compiler/cli/ joins the
# build by itself.
CC      ?= cc
BUILD   ?= build
CFLAGS  ?= -O2 -g
WARN    := -Wall -Wextra -Wpedantic -Wshadow -Wstrict-prototypes
CPPFLAGS += -std=c11 -D_POSIX_C_SOURCE=200809L
LDLIBS  := -lslicot -lklu -lamd -lcolamd -lbtf -lsuitesparseconfig -larpack -llapacke -llapack -lblas -lm -pthread

# Each layer compiles with only the include paths it may use, so an include against the
# pipeline (the runtime reaching into the compiler, a pass into the tool) is a build error.
INC_RUNTIME  := -Iruntime
INC_COMPILER := -Iruntime -Icompiler -I$(BUILD)/gen
INC_CLI      := -Iruntime -Icompiler -Icompiler/cli
INC_TESTS    := $(INC_COMPILER) -Icompiler/cli

RUNTIME_SRC  := $(wildcard runtime/*.c)
COMPILER_SRC := $(wildcard compiler/*.c)
CLI_SRC      := $(filter-out compiler/cli/main.c,$(wildcard compiler/cli/*.c))
# make MPI=1: parameter studies split across MPI ranks (compiler/cli/mpi_split.c, README
# "Running on a cluster"), built with Open MPI's mpicc, best into a build directory of its own
# (make MPI=1 BUILD=build/mpi; tests/golden/mpi.sh does so when mpicc and mpirun are there).
ifeq ($(MPI),1)
override CC := mpicc
CPPFLAGS += -DPORTNET_MPI
else
CLI_SRC := $(filter-out compiler/cli/mpi_split.c,$(CLI_SRC))
endif
GEN_SRC      := $(BUILD)/gen/parser.c $(BUILD)/gen/lexer.c
GEN_HDR      := $(BUILD)/gen/parser.h $(BUILD)/gen/lexer.h
UNIT_SRC     := $(wildcard tests/unit/test_*.c)

RUNTIME_OBJ  := $(RUNTIME_SRC:%.c=$(BUILD)/obj/%.o)
COMPILER_OBJ := $(COMPILER_SRC:%.c=$(BUILD)/obj/%.o) $(BUILD)/obj/gen/parser.o $(BUILD)/obj/gen/lexer.o
CLI_OBJ      := $(CLI_SRC:%.c=$(BUILD)/obj/%.o)
UNIT_BIN     := $(UNIT_SRC:tests/unit/%.c=$(BUILD)/tests/%)
# What a test or a tool built on the passes links, in link order.
LIBS         := $(BUILD)/libpncli.a $(BUILD)/libpncompiler.a $(BUILD)/libportnet.a

.PHONY: all deps demo test asan coverage fuzz fuzz-cli valgrind bench install golden-update clean
all: $(BUILD)/portnet

deps:
	@./scripts/deps.sh

# Generated parser and lexer (grouped targets: one bison run makes both files).
$(BUILD)/gen/parser.c $(BUILD)/gen/parser.h &: grammar/parser.y
	@mkdir -p $(BUILD)/gen
	bison -Wall -Werror --defines=$(BUILD)/gen/parser.h -o $(BUILD)/gen/parser.c $<
$(BUILD)/gen/lexer.c $(BUILD)/gen/lexer.h &: grammar/lexer.l
	@mkdir -p $(BUILD)/gen
	flex --header-file=$(BUILD)/gen/lexer.h -o $(BUILD)/gen/lexer.c $<

# Code the emitters print, kept as C files (compiler/templates/, docs/CODEGEN.md): checked
# here with the project's warnings, embedded as string literals by scripts/embed.sh.
$(BUILD)/gen/template_%.h: compiler/templates/%.c scripts/embed.sh
	@mkdir -p $(BUILD)/gen
	$(CC) -std=c99 $(WARN) -fsyntax-only $<
	sh scripts/embed.sh $< template_$* > $@.tmp && mv $@.tmp $@
$(BUILD)/gen/template_fmi2.h: compiler/templates/fmi2.h scripts/embed.sh
	@mkdir -p $(BUILD)/gen
	$(CC) -std=c99 $(WARN) -fsyntax-only $<
	sh scripts/embed.sh $< template_fmi2 > $@.tmp && mv $@.tmp $@
$(BUILD)/gen/template_fmu.h: compiler/templates/fmu.c compiler/templates/fmi2.h scripts/embed.sh
	@mkdir -p $(BUILD)/gen
	$(CC) -std=c99 $(WARN) -Icompiler/templates -fsyntax-only $<
	sh scripts/embed.sh $< template_fmu > $@.tmp && mv $@.tmp $@
$(BUILD)/obj/compiler/emit_c.o: $(BUILD)/gen/template_evaluation.h $(BUILD)/gen/template_step.h
$(BUILD)/obj/compiler/emit_fmu.o: $(BUILD)/gen/template_fmu.h $(BUILD)/gen/template_fmi2.h

# Generated code is not held to -Wshadow and friends, only to correctness.
$(BUILD)/obj/gen/%.o: $(BUILD)/gen/%.c | $(GEN_HDR)
	@mkdir -p $(dir $@)
	$(CC) $(CPPFLAGS) $(INC_COMPILER) $(CFLAGS) -Wall -Wno-unused-function -Wno-sign-compare -MMD -MP -c -o $@ $<

# The generated headers are order-only: a first build needs them before parse.c compiles;
# afterwards the dependency files say which objects really include them (only parse.c and
# the generated code), so touching parser.y does not recompile the runtime.
$(BUILD)/obj/runtime/%.o: runtime/%.c
	@mkdir -p $(dir $@)
	$(CC) $(CPPFLAGS) $(INC_RUNTIME) $(CFLAGS) $(WARN) -MMD -MP -c -o $@ $<
$(BUILD)/obj/compiler/cli/%.o: compiler/cli/%.c
	@mkdir -p $(dir $@)
	$(CC) $(CPPFLAGS) $(INC_CLI) $(CFLAGS) $(WARN) -MMD -MP -c -o $@ $<
$(BUILD)/obj/compiler/%.o: compiler/%.c | $(GEN_HDR)
	@mkdir -p $(dir $@)
	$(CC) $(CPPFLAGS) $(INC_COMPILER) $(CFLAGS) $(WARN) -MMD -MP -c -o $@ $<

# Archives are made afresh: `ar r` into an old one keeps the members of removed or renamed
# sources, and the linker may take a stale definition from them.
$(BUILD)/libportnet.a: $(RUNTIME_OBJ)
	rm -f $@
	$(AR) rcs $@ $^
$(BUILD)/libpncompiler.a: $(COMPILER_OBJ)
	rm -f $@
	$(AR) rcs $@ $^
$(BUILD)/libpncli.a: $(CLI_OBJ)
	rm -f $@
	$(AR) rcs $@ $^

$(BUILD)/portnet: $(BUILD)/obj/compiler/cli/main.o $(LIBS)
	$(CC) $(CFLAGS) -o $@ $^ $(LDLIBS)

# Test binaries keep dependency files too, so editing a header a test includes rebuilds it.
$(BUILD)/tests/%: tests/unit/%.c $(LIBS)
	@mkdir -p $(dir $@)
	$(CC) $(CPPFLAGS) $(INC_TESTS) $(CFLAGS) $(WARN) -Itests/unit -MMD -MP -MF $@.d -o $@ $< $(LIBS) -lcmocka $(LDLIBS)

# The oracle test links the independent second-order model and checks the compiler against it.
$(BUILD)/tests/test_oracle: tests/unit/test_oracle.c tests/unit/oracle.c $(LIBS)
	@mkdir -p $(dir $@)
	$(CC) $(CPPFLAGS) $(INC_TESTS) $(CFLAGS) $(WARN) -DORACLE_WITH_COMPILER -Itests/unit -MMD -MP -MF $@.d -o $@ tests/unit/test_oracle.c tests/unit/oracle.c $(LIBS) -lcmocka $(LDLIBS)

# The runtime again with its allocator's fault hook (-DPNI_FAULT_INJECTION, runtime/storage.h),
# linked by test_faults alone: the normal library keeps no global mutable state.
FAULT_OBJ := $(RUNTIME_SRC:%.c=$(BUILD)/fault/%.o)
$(BUILD)/fault/runtime/%.o: runtime/%.c
	@mkdir -p $(dir $@)
	$(CC) $(CPPFLAGS) -DPNI_FAULT_INJECTION $(INC_RUNTIME) $(CFLAGS) $(WARN) -MMD -MP -c -o $@ $<
$(BUILD)/libportnet_fault.a: $(FAULT_OBJ)
	rm -f $@
	$(AR) rcs $@ $^
$(BUILD)/tests/test_faults: tests/unit/test_faults.c $(BUILD)/libportnet_fault.a
	@mkdir -p $(dir $@)
	$(CC) $(CPPFLAGS) -DPNI_FAULT_INJECTION $(INC_RUNTIME) $(CFLAGS) $(WARN) -MMD -MP -MF $@.d -o $@ $< $(BUILD)/libportnet_fault.a -lcmocka $(LDLIBS)

demo: deps
	@$(MAKE) --no-print-directory all
	@./scripts/demo.sh $(BUILD)/portnet

test: $(BUILD)/portnet $(UNIT_BIN)
	@LC_ALL=C ./tests/run.sh $(BUILD)

# The whole suite again, built with AddressSanitizer and UBSan in a separate tree.
asan:
	@$(MAKE) --no-print-directory BUILD=build/asan CC=clang \
		CFLAGS="-O1 -g -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all" test

# Line and branch coverage of the whole suite per layer, built with gcc --coverage in its own
# tree; scripts/coverage.sh reads gcov's summaries (figures in docs/TESTING.md). The counters
# start from zero on every run, so the figures are those of one run of `make test`.
coverage:
	@find build/coverage -name '*.gcda' -exec rm -f {} + 2>/dev/null || true
	@$(MAKE) --no-print-directory BUILD=build/coverage CC=gcc CFLAGS="-O0 -g --coverage" test
	@sh scripts/coverage.sh build/coverage

# libFuzzer over text -> assembled model (fuzz/, docs/TESTING.md) in its own tree, for
# FUZZ_SECONDS, seeded by fuzz/seeds.sh; crashes land in build/fuzz/artifacts/.
FUZZ_SECONDS ?= 60
FUZZ_ARGS    ?=
fuzz:
	@$(MAKE) --no-print-directory BUILD=build/fuzz CC=clang \
		CFLAGS="-O1 -g -fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all" \
		build/fuzz/fuzz_compile
	@./fuzz/seeds.sh build/fuzz/seeds
	@mkdir -p build/fuzz/corpus build/fuzz/artifacts
	build/fuzz/fuzz_compile -max_total_time=$(FUZZ_SECONDS) -dict=fuzz/portnet.dict -max_len=8192 \
		-timeout=10 -rss_limit_mb=2048 -artifact_prefix=build/fuzz/artifacts/ -print_final_stats=1 \
		$(FUZZ_ARGS) build/fuzz/corpus build/fuzz/seeds

$(BUILD)/fuzz_compile: fuzz/fuzz_compile.c fuzz/fuzz_workdir.c $(BUILD)/libpncompiler.a $(BUILD)/libportnet.a
	$(CC) $(CPPFLAGS) $(INC_COMPILER) $(CFLAGS) $(WARN) -fsanitize=fuzzer -o $@ fuzz/fuzz_compile.c fuzz/fuzz_workdir.c \
		$(BUILD)/libpncompiler.a $(BUILD)/libportnet.a $(LDLIBS)

# libFuzzer over command lines and netlists -> every command, its analysis and its writers
# (fuzz/fuzz_cli.c). It runs in a scratch folder, so every path it is given is absolute.
fuzz-cli:
	@$(MAKE) --no-print-directory BUILD=build/fuzz CC=clang \
		CFLAGS="-O1 -g -fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all" \
		build/fuzz/fuzz_cli
	@./fuzz/seeds.sh --cli build/fuzz/seeds_cli
	@mkdir -p build/fuzz/corpus_cli build/fuzz/artifacts_cli
	build/fuzz/fuzz_cli -max_total_time=$(FUZZ_SECONDS) -dict=$(CURDIR)/fuzz/portnet.dict -max_len=8192 \
		-timeout=20 -rss_limit_mb=2048 -close_fd_mask=3 -artifact_prefix=$(CURDIR)/build/fuzz/artifacts_cli/ \
		-print_final_stats=1 $(FUZZ_ARGS) $(CURDIR)/build/fuzz/corpus_cli $(CURDIR)/build/fuzz/seeds_cli

$(BUILD)/fuzz_cli: fuzz/fuzz_cli.c fuzz/fuzz_workdir.c compiler/cli/main.c $(LIBS)
	$(CC) $(CPPFLAGS) $(INC_TESTS) $(CFLAGS) $(WARN) -fsanitize=fuzzer -o $@ fuzz/fuzz_cli.c fuzz/fuzz_workdir.c \
		$(LIBS) $(LDLIBS)

# tests/codegen/run.sh (which `make test` runs through tests/golden/codegen.sh) builds its
# driver with the compiler, flags and libraries of the tree it links against.
export CODEGEN_CC = $(CC)
export CODEGEN_CFLAGS = $(CFLAGS)
export CODEGEN_LDLIBS = $(LDLIBS)

.PHONY: codegen
codegen: $(BUILD)/portnet
	@LC_ALL=C sh tests/codegen/run.sh $(BUILD)

# The whole suite again with every portnet run and unit binary under memcheck (slow; see
# tests/golden/valgrind.sh, whose quick pass is part of make test).
valgrind: $(BUILD)/portnet $(UNIT_BIN)
	@VALGRIND_ALL=1 BUILD=$(BUILD) PORTNET=$(BUILD)/portnet sh tests/golden/valgrind.sh

bench: $(BUILD)/portnet
	@./bench/run.sh $(BUILD)

# make install [PREFIX=/usr/local] [DESTDIR=...]: the tool, the library and its header, a
# pkg-config file (dist/portnet.pc.in) and the man page (docs/portnet.1).
PREFIX  ?= /usr/local
VERSION := $(shell sed -n 's/^\#define PN_VERSION "\(.*\)"/\1/p' runtime/portnet.h)
install: $(BUILD)/portnet $(BUILD)/libportnet.a
	install -d $(DESTDIR)$(PREFIX)/bin $(DESTDIR)$(PREFIX)/lib/pkgconfig $(DESTDIR)$(PREFIX)/include \
		$(DESTDIR)$(PREFIX)/share/man/man1
	install -m 755 $(BUILD)/portnet $(DESTDIR)$(PREFIX)/bin/portnet
	install -m 644 $(BUILD)/libportnet.a $(DESTDIR)$(PREFIX)/lib/libportnet.a
	install -m 644 runtime/portnet.h $(DESTDIR)$(PREFIX)/include/portnet.h
	sed -e 's|@PREFIX@|$(PREFIX)|' -e 's|@VERSION@|$(VERSION)|' dist/portnet.pc.in \
		> $(DESTDIR)$(PREFIX)/lib/pkgconfig/portnet.pc
	install -m 644 docs/portnet.1 $(DESTDIR)$(PREFIX)/share/man/man1/portnet.1

golden-update: $(BUILD)/portnet
	@LC_ALL=C ./tests/run.sh $(BUILD) --update

clean:
	rm -rf build

-include $(shell find $(BUILD)/obj $(BUILD)/fault $(BUILD)/tests -name '*.d' 2>/dev/null)
