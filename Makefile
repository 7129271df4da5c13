# jetsim (engine/), jetsweep (runner/) and jetplot (engine/tools/). `make help` lists the targets.
CC      := gcc
PKGS    := hdf5 inih gsl sqlite3
# Every pkg-config call is deferred (=, never :=) to the recipes that use it: `make demo` and
# `make test` install the packages first (deps), and the flags must be read after that, not
# when make reads this file (tests/check-makefile.sh fails if that ever changes).
CFLAGS  ?= -O3 -g -fno-math-errno
override CFLAGS += -std=c17 -D_POSIX_C_SOURCE=200809L -D_DEFAULT_SOURCE -Wall -Wextra -Werror -fopenmp \
           $(shell pkg-config --cflags $(PKGS) 2>/dev/null) -I/usr/include/hdf5/serial
LDLIBS   = $(shell pkg-config --libs $(PKGS) 2>/dev/null) -lm
override LDFLAGS += -fopenmp
BUILD   ?= build
BIN     ?= bin

ENGINE_SRC := $(filter-out engine/main.c,$(wildcard engine/*.c))
ENGINE_OBJ := $(ENGINE_SRC:%.c=$(BUILD)/%.o)
TEST_SRC   := $(wildcard tests/test_*.c)
TEST_OBJ   := $(TEST_SRC:%.c=$(BUILD)/%.o) $(BUILD)/tests/helpers.o

.PHONY: debug all deps check-makefile check-keys check-man check-includes check-vector check-sql-docs check-python-docs check-install check-demo check-sizes check-paraview check-schema install test test-unit asan fuzz-build fuzz-seeds fuzz-smoke fuzz validate stress test-slurm bench accuracy accuracy-half demo format format-check clean help

all: $(BIN)/jetsim $(BIN)/jetplot $(BIN)/jetsweep

help:
	@echo "make            build bin/jetsim (engine), bin/jetsweep (runner), bin/jetplot (pictures)"
	@echo "make test       install missing packages, build, run the unit tests, the"
	@echo "                ASan+UBSan build of them, 30 s of fuzzing, the LIGGGHTS cross-checks, the hard"
	@echo "                cases, the Slurm backend, and the checks of the docs and the format"
	@echo "make demo       install missing packages, build, run studies/quick.study with jetsweep"
	@echo "                (3 densities x 3 seeds at H = 0, the beta fit, pictures of one jet; ~1 min)"
	@echo "make check-makefile  the Makefile reads no library flags before the packages are installed"
	@echo "make check-schema results/schema.sql's results table is engine/result_table.c's (tests/check-schema.sh --update)"
	@echo "make check-keys doc/keys.md is what jetsim keys prints (tests/check-keys.sh --update)"
	@echo "make fuzz       the scene, study, grain-file and checkpoint readers under libFuzzer for FUZZ_SECONDS (600; make test runs 30)"
	@echo "make validate   cross-checks against liggghts (two-sphere and sphere-plane impacts; the jet from one pile, without and with its contact history; the poured pile; the preparation stage by stage)"
	@echo "make stress     the hard cases: the jet process at the corners of the paper's ranges and beyond"
	@echo "make test-slurm jetsweep's Slurm backend on a single-node Slurm started for it (root)"
	@echo "make bench      speed: jetsim 1/2 threads against LAMMPS and LIGGGHTS (packing, jet, dilute cloud),"
	@echo "                effect costs, cost against grain count, sharing a busy machine, the whole quick-scene run against"
	@echo "                LIGGGHTS on the same protocol (~14 min; BENCH_ONLY=... picks sections)"
	@echo "make accuracy   what accuracy costs: studies/accuracy.study and its report (~16 min)"
	@echo "make accuracy-half  what the time step costs in V_jet on the half scene (studies/accuracy-half.study, ~30 min)"
	@echo "make debug      jetsim and jetsweep with the JS_ASSERT invariant checks, in build-debug/bin"
	@echo "make check-man  the man pages name every option of --help"
	@echo "make check-includes  no include cycle; the runner and tools use the engine through engine/jetsim.h"
	@echo "make check-vector    the batched contact law's AVX-512 and AVX2 clones hold packed vector instructions"
	@echo "make check-sql-docs  every SQL block of results/README.md runs against results/schema.sql"
	@echo "make check-python-docs  the Python example of doc/jetsweep.md runs on an export"
	@echo "make check-paraview ParaView (pvbatch, python3-paraview) opens a process run's run.xdmf"
	@echo "make check-sizes    no function in engine/ or runner/ over 80 lines, no file over 600"
	@echo "make check-demo     make demo's study: every run with a jet, beta through the origin with R^2 >= 0.9"
	@echo "make check-install  make install into a scratch PREFIX; the installed programs run an installed study"
	@echo "make install    PREFIX=DIR (default /usr/local): bin/, the man pages, PREFIX/share/jetsim/studies"
	@echo "make format     clang-format the sources"

deps:
	@bash .ci/install-deps

$(BUILD)/%.o: %.c
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) -MMD -MP -c $< -o $@

# The batched contact law (engine/batch.c says why): no value changes, only vector code.
$(BUILD)/engine/batch.o: override CFLAGS += -fno-trapping-math -ffp-contract=off

$(BUILD)/libjetsim.a: $(ENGINE_OBJ)
	ar rcs $@ $^

$(BIN)/jetsim: $(BUILD)/engine/main.o $(BUILD)/libjetsim.a
	@mkdir -p $(BIN)
	$(CC) $(LDFLAGS) -o $@ $^ $(LDLIBS)

RUNNER_SRC := $(wildcard runner/*.c)
RUNNER_OBJ := $(RUNNER_SRC:%.c=$(BUILD)/%.o)

# results/schema.sql compiled in as a C string, so the database and its documentation agree
$(BUILD)/schema_sql.h: results/schema.sql
	@mkdir -p $(dir $@)
	{ printf '#define SW_SCHEMA_SQL \\\n'; sed -e 's/\\/\\\\/g' -e 's/"/\\"/g' -e 's/^/  "/' -e 's/$$/\\n" \\/' $<; echo '  ""'; } > $@

$(BUILD)/runner/%.o: override CFLAGS += -Iengine -I$(BUILD)
$(BUILD)/runner/db.o: $(BUILD)/schema_sql.h

$(BUILD)/librunner.a: $(filter-out $(BUILD)/runner/main.o,$(RUNNER_OBJ))
	ar rcs $@ $^

$(BIN)/jetsweep: $(BUILD)/runner/main.o $(BUILD)/librunner.a $(BUILD)/libjetsim.a
	@mkdir -p $(BIN)
	$(CC) $(LDFLAGS) -o $@ $^ $(LDLIBS) -lsqlite3

# The tests' jetsweep: bin/jetsweep with its test hooks compiled in (runner/ledger.c's fault points)
$(BUILD)/runner/ledger_hooks.o: runner/ledger.c
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) -DSW_TEST_HOOKS -MMD -MP -c $< -o $@
$(BUILD)/jetsweep-hooks: $(BUILD)/runner/main.o $(BUILD)/runner/ledger_hooks.o $(BUILD)/librunner.a $(BUILD)/libjetsim.a
	$(CC) $(LDFLAGS) -o $@ $^ $(LDLIBS) -lsqlite3

$(BIN)/jetplot: $(BUILD)/engine/tools/jetplot.o $(BUILD)/libjetsim.a
	@mkdir -p $(BIN)
	$(CC) $(LDFLAGS) -o $@ $^ $(LDLIBS)

$(BUILD)/engine/tools/%.o: override CFLAGS += -Iengine

$(BUILD)/tests/%.o: override CFLAGS += -Iengine -Irunner -Itests
$(BUILD)/unit_tests: $(TEST_OBJ) $(BUILD)/librunner.a $(BUILD)/libjetsim.a
	$(CC) $(LDFLAGS) -o $@ $^ $(LDLIBS) -lsqlite3 -lcriterion

# allocation-failure injection for the runner's tests (tests/fault/failmalloc.c, LD_PRELOAD)
$(BUILD)/failmalloc.so: tests/fault/failmalloc.c
	@mkdir -p $(dir $@)
	$(CC) -std=c17 -O1 -Wall -Wextra -Werror -shared -fPIC -o $@ $<

test-unit: $(BIN)/jetsim $(BIN)/jetplot $(BIN)/jetsweep $(BUILD)/jetsweep-hooks $(BUILD)/unit_tests $(BUILD)/failmalloc.so
	JETSIM=$(abspath $(BIN)/jetsim) JETSIM_SANITIZED=$(JETSIM_SANITIZED) JETSWEEP_HOOKS=$(abspath $(BUILD)/jetsweep-hooks) \
	  FAILMALLOC=$(abspath $(BUILD)/failmalloc.so) \
	  LSAN_OPTIONS=suppressions=$(abspath tests/lsan.supp) \
	  $(BUILD)/unit_tests --jobs 2

# The same tests built with AddressSanitizer and UndefinedBehaviorSanitizer, and with the
# JS_ASSERT invariant checks (engine/error.h) compiled in.
asan:
	$(MAKE) BUILD=build-asan BIN=build-asan/bin \
	  CFLAGS="-O1 -g -DJS_DEBUG -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined" \
	  LDFLAGS="-fsanitize=address,undefined" JETSIM_SANITIZED=1 test-unit

# jetsim and jetsweep with the JS_ASSERT checks, unoptimised enough to debug, in build-debug/bin.
debug:
	$(MAKE) BUILD=build-debug BIN=build-debug/bin CFLAGS="-O1 -g -DJS_DEBUG" all

VALIDATE_OBJ := $(patsubst %.c,$(BUILD)/%.o,$(wildcard tests/validate/*.c)) $(BUILD)/tests/helpers.o \
  $(BUILD)/tests/liggghts_deck.o
$(BUILD)/validate_tests: $(VALIDATE_OBJ) $(BUILD)/libjetsim.a
	$(CC) $(LDFLAGS) -o $@ $^ $(LDLIBS) -lcriterion

validate: $(BIN)/jetsim $(BUILD)/validate_tests
	$(BUILD)/validate_tests --jobs 2 --verbose

$(BUILD)/stress_tests: $(BUILD)/tests/stress/test_stress.o $(BUILD)/tests/helpers.o $(BUILD)/libjetsim.a
	$(CC) $(LDFLAGS) -o $@ $^ $(LDLIBS) -lcriterion

stress: $(BIN)/jetsim $(BUILD)/stress_tests
	JETSIM=$(abspath $(BIN)/jetsim) $(BUILD)/stress_tests --jobs 2 --verbose

# One test at a time: each starts its own single-node cluster on fixed ports.
$(BUILD)/slurm_tests: $(BUILD)/tests/slurm/test_slurm.o $(BUILD)/tests/helpers.o $(BUILD)/libjetsim.a
	$(CC) $(LDFLAGS) -o $@ $^ $(LDLIBS) -lsqlite3 -lcriterion

test-slurm: $(BIN)/jetsim $(BIN)/jetsweep $(BUILD)/slurm_tests
	JETSIM=$(abspath $(BIN)/jetsim) $(BUILD)/slurm_tests --jobs 1 --verbose

test: deps
	$(MAKE) check-makefile
	$(MAKE) all
	$(MAKE) check-keys
	$(MAKE) check-schema
	$(MAKE) check-man
	$(MAKE) check-includes
	$(MAKE) check-sizes
	$(MAKE) check-vector
	$(MAKE) check-sql-docs
	$(MAKE) check-python-docs
	$(MAKE) check-install
	$(MAKE) check-demo
	$(MAKE) format-check
	$(MAKE) test-unit
	$(MAKE) asan
	$(MAKE) fuzz-smoke
	$(MAKE) validate
	$(MAKE) stress
	$(MAKE) test-slurm

$(BUILD)/bench: $(BUILD)/tests/bench/bench.o $(BUILD)/tests/bench/whole_run.o $(BUILD)/tests/liggghts_deck.o \
  $(BUILD)/libjetsim.a
	$(CC) $(LDFLAGS) -o $@ $^ $(LDLIBS)

# BENCH_STEPS and BENCH_ROUNDS set the length of each measurement and their number;
# BENCH_ONLY picks sections (packing jet cloud effects scaling shared whole; default all);
# BENCH_WHOLE_SCENE the scene of the whole-run row (default studies/scenes/quick.scene).
BENCH_STEPS ?= 2000
BENCH_ROUNDS ?= 3
bench: deps
	$(MAKE) all $(BUILD)/bench
	$(BUILD)/bench studies/scenes $(BENCH_STEPS) $(BENCH_ROUNDS) $(BENCH_ONLY)

accuracy: deps
	$(MAKE) all
	$(BIN)/jetsweep run studies/accuracy.study -j 2
	$(BIN)/jetsweep report accuracy studies/accuracy.study

accuracy-half: deps
	$(MAKE) all
	$(BIN)/jetsweep run studies/accuracy-half.study -j 2
	$(BIN)/jetsweep report accuracy studies/accuracy-half.study

demo: deps
	$(MAKE) all
	bash tests/demo.sh $(BIN)

# ParaView's XDMF reader opens a process run's run.xdmf (not in make test: Debian's paraview and
# python3-paraview are large, and the C tests check the file's frames and meshes)
check-paraview: $(BIN)/jetsim
	@rm -rf $(BUILD)/paraview-run
	@$(BIN)/jetsim run studies/scenes/test-process.scene --out $(BUILD)/paraview-run --quiet \
	  --set jet.snapshot_interval=1e-3 --set output.snapshot_interval=0.02
	@pvbatch tests/xdmf_paraview.py $(BUILD)/paraview-run

# no function in engine/ or runner/ longer than 80 lines, no file longer than 600
check-sizes:
	@python3 tests/check_sizes.py

# make demo's study runs whole with a jet in every run and a fit through the origin of R^2 >= 0.9
check-demo: $(BIN)/jetsim $(BIN)/jetsweep $(BIN)/jetplot
	@bash tests/check-demo.sh $(BIN)

# The first `make demo` on a machine without the packages must work: nothing may read the
# libraries' flags before deps has installed them.
check-makefile:
	@bash tests/check-makefile.sh

# the results table of results/schema.sql is engine/result_table.c's (tests/check-schema.sh --update)
$(BUILD)/results_schema: $(BUILD)/tests/results_schema.o $(BUILD)/libjetsim.a
	$(CC) $(LDFLAGS) -o $@ $^ $(LDLIBS)
check-schema: $(BUILD)/results_schema
	@BUILD=$(BUILD) bash tests/check-schema.sh

check-keys: $(BIN)/jetsim
	@bash tests/check-keys.sh $(BIN)/jetsim

# every documented query runs against the schema, and every code fence is closed
check-sql-docs:
	@python3 tests/check_sql_docs.py results/schema.sql results/README.md

# the Python example of doc/jetsweep.md runs on an export of the jetsweep just built
check-python-docs: $(BIN)/jetsweep
	@python3 tests/check_python_docs.py $(BIN)/jetsweep results/schema.sql doc/jetsweep.md

# no include cycle in engine/ or runner/; runner/ and engine/tools/ use the engine through jetsim.h
check-vector: $(BUILD)/engine/batch.o
	@bash tests/check-vector.sh $(BUILD)/engine/batch.o

check-includes:
	@bash tests/check-includes.sh

# the man pages name every option and command of --help
check-man: $(BIN)/jetsim $(BIN)/jetsweep
	@bash tests/check-man.sh $(BIN)

# make install PREFIX=DIR: the three programs in DIR/bin, the man pages in DIR/share/man/man1
PREFIX ?= /usr/local
# the programs, their man pages, and the studies with their scenes (a study names its scene
# relative to itself, so the two directories keep their layout)
install: all
	install -d $(DESTDIR)$(PREFIX)/bin $(DESTDIR)$(PREFIX)/share/man/man1 \
	  $(DESTDIR)$(PREFIX)/share/jetsim/studies/scenes
	install -m 755 $(BIN)/jetsim $(BIN)/jetsweep $(BIN)/jetplot $(DESTDIR)$(PREFIX)/bin/
	install -m 644 doc/jetsim.1 doc/jetsweep.1 $(DESTDIR)$(PREFIX)/share/man/man1/
	install -m 644 studies/*.study $(DESTDIR)$(PREFIX)/share/jetsim/studies/
	install -m 644 studies/scenes/*.scene $(DESTDIR)$(PREFIX)/share/jetsim/studies/scenes/

# an installed jetsweep plans an installed study from another directory, and jetsim reads its scene
check-install: all
	@bash tests/check-install.sh

format:
	clang-format -i engine/*.c engine/*.h engine/tools/*.c runner/*.c runner/*.h tests/*.c tests/*.h tests/*/*.c

format-check:
	@clang-format --dry-run --Werror engine/*.c engine/*.h engine/tools/*.c runner/*.c runner/*.h tests/*.c tests/*.h tests/*/*.c && echo "format: ok"

# The readers of scenes, studies, grain files and checkpoints under libFuzzer (tests/fuzz/fuzz_parsers.c), built with clang,
# AddressSanitizer and UndefinedBehaviorSanitizer. fuzz-smoke runs it briefly in `make test`
# from the files in studies/ as seeds; `make fuzz FUZZ_SECONDS=N` runs it longer (default 10
# min) and keeps what it finds in build-fuzz/corpus. A finding is written as build-fuzz/crash-*.
FUZZ_SECONDS ?= 600
FUZZ_SMOKE_SECONDS ?= 30
FUZZ_CFLAGS := -O1 -g -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined \
               -fno-omit-frame-pointer
$(BUILD)/fuzz_parsers: $(BUILD)/tests/fuzz/fuzz_parsers.o $(BUILD)/librunner.a $(BUILD)/libjetsim.a
	$(CC) -fsanitize=fuzzer,address,undefined $(LDFLAGS) -o $@ $^ $(LDLIBS) -lsqlite3

fuzz-build:
	$(MAKE) CC=clang BUILD=build-fuzz BIN=build-fuzz/bin CFLAGS="$(FUZZ_CFLAGS)" build-fuzz/fuzz_parsers

# seeds: the first byte picks the reader (mod 4: scene, study, grain file, checkpoint), as the target
# reads it; tests/fuzz/seeds holds a grain file, a sealed checkpoint of 20 grains and the bad inputs
# found by hand (long lines, NUL, hex, BOM, ...)
fuzz-seeds:
	@rm -rf build-fuzz/seeds && mkdir -p build-fuzz/seeds build-fuzz/corpus
	@for f in studies/scenes/*.scene; do { printf '\000'; cat "$$f"; } > build-fuzz/seeds/$$(basename $$f); done
	@for f in studies/*.study; do { printf '\001'; cat "$$f"; } > build-fuzz/seeds/$$(basename $$f); done
	@cp tests/fuzz/seeds/* build-fuzz/seeds/

fuzz-smoke: fuzz-build fuzz-seeds
	build-fuzz/fuzz_parsers -max_total_time=$(FUZZ_SMOKE_SECONDS) -artifact_prefix=build-fuzz/ \
	  -print_final_stats=1 build-fuzz/corpus build-fuzz/seeds

fuzz: fuzz-build fuzz-seeds
	build-fuzz/fuzz_parsers -max_total_time=$(FUZZ_SECONDS) -artifact_prefix=build-fuzz/ \
	  -print_final_stats=1 build-fuzz/corpus build-fuzz/seeds

clean:
	rm -rf build build-asan build-debug build-fuzz bin

# every object's header dependencies, the bench's too (without them a changed struct in engine/
# leaves a stale object linked against the new library)
-include $(BUILD)/runner/ledger_hooks.d $(ENGINE_OBJ:.o=.d) $(TEST_OBJ:.o=.d) $(VALIDATE_OBJ:.o=.d) $(BUILD)/engine/main.d $(RUNNER_OBJ:.o=.d) \
  $(BUILD)/tests/slurm/test_slurm.d $(BUILD)/tests/stress/test_stress.d \
  $(BUILD)/tests/bench/bench.d $(BUILD)/tests/bench/whole_run.d
