# roughgas - build, test, benchmark.
#   make            build build/roughgas
#   make run        install missing Debian packages, build, reproduce the
#                   paper on defaults (roughgas paper --quick)
#   make test       every test (unit, engine, physics, CLI, golden event
#                   streams; unit tests also under AddressSanitizer + UBSan),
#                   in parallel on the cores (JOBS=n to choose); ends
#                   "N passed, N failed, N skipped" (tests/run.sh). Measured
#                   from a fresh clone on this project's 2-core machine,
#                   shared with other work (load about 4): 3 min 39 s wall
#                   with the build (the tests alone 181 s), 3.5 CPU-minutes;
#                   .ci/run (build, make test, make check-long) 5 min 9 s
#   make check-long the long statistical tests, several seeds each (Haff's
#                   cooling rate, rough free cooling, seed independence):
#                   about 25 CPU-seconds; .ci/run runs both
#   make bench      the speed benchmark
#   make fuzz       libFuzzer on every reader, FUZZ_SECONDS (60) each; not in
#                   make test (fuzz/run.sh)
# WERROR=1 turns warnings into errors (CI does).

CC      ?= gcc
OPT     ?= -O2
WARN     = -Wall -Wextra -Wshadow -Wconversion -Wdouble-promotion \
           -Wmissing-prototypes -Wstrict-prototypes
ifeq ($(WERROR),1)
WARN    += -Werror
endif
# -ffp-contract=off: no fused multiply-add, so a seed gives the same bits
# whatever the compiler decides to contract. -fno-math-errno: sqrt becomes
# the bare instruction (same bits), without a branch to the libm call that
# would only set errno (nothing reads it).
CFLAGS  ?= $(OPT) -g
CFLAGS  += -std=c11 -D_XOPEN_SOURCE=700 $(WARN) -ffp-contract=off -fno-math-errno
LDLIBS   = -linih -lm

# the library (src/lib) and the command line (src/cli, which alone prints,
# exits and reads the clock); tools/layers.sh checks that includes point
# only downward
CLI      = $(wildcard src/cli/*.c)
SRC      = $(wildcard src/lib/*.c)
HDR      = $(wildcard src/lib/*.h) $(wildcard src/cli/*.h)
OBJ      = $(patsubst src/lib/%.c,%.o,$(SRC))
CLIOBJ   = $(patsubst src/cli/%.c,cli/%.o,$(CLI))
TESTS    = $(patsubst tests/%.c,%,$(wildcard tests/test_*.c))
UNIT     = test_collide test_predict test_equeue test_engine test_raw test_analysis test_cellobs test_checkpoint test_stats

B        = build
A        = build-asan
# the sanitizer build also runs the engine's checker every 997 events
ASANFLAGS = -O1 -g -fsanitize=address,undefined -fno-omit-frame-pointer \
            -fno-sanitize-recover=all -DRG_CHECK_EVERY=997
ifeq ($(DEBUG),1)
CFLAGS  += -O0 -DRG_CHECK_EVERY=4096
endif

.PHONY: all run test check-long bench deps clean check-format
all: $(B)/roughgas

$(B)/%.o: src/lib/%.c $(HDR) Makefile | $(B)
	$(CC) $(CFLAGS) -c $< -o $@
$(B)/cli/%.o: src/cli/%.c $(HDR) Makefile | $(B)/cli
	$(CC) $(CFLAGS) -Isrc/lib -c $< -o $@
$(B)/libroughgas.a: $(addprefix $(B)/,$(OBJ))
	ar rcs $@ $^
$(B)/roughgas: $(addprefix $(B)/,$(CLIOBJ)) $(B)/libroughgas.a
	$(CC) $(CFLAGS) $^ $(LDLIBS) -o $@
$(B)/test_%: tests/test_%.c tests/harness.h $(B)/libroughgas.a Makefile
	$(CC) $(CFLAGS) -Isrc/lib -Isrc/cli $< $(B)/libroughgas.a $(LDLIBS) -o $@

$(A)/%.o: src/lib/%.c $(HDR) Makefile | $(A)
	$(CC) $(CFLAGS) $(ASANFLAGS) -c $< -o $@
$(A)/libroughgas.a: $(addprefix $(A)/,$(OBJ))
	ar rcs $@ $^
$(A)/test_%: tests/test_%.c tests/harness.h $(A)/libroughgas.a Makefile
	$(CC) $(CFLAGS) $(ASANFLAGS) -Isrc/lib -Isrc/cli $< $(A)/libroughgas.a $(LDLIBS) -o $@

$(B) $(A) $(B)/cli:
	mkdir -p $@

deps:
	@sh tools/deps.sh

run: deps $(B)/roughgas
	$(B)/roughgas paper --quick

# test binaries with a table of long cases (run with --long)
LONG     = test_physics

test: deps $(B)/roughgas $(addprefix $(B)/,$(TESTS)) $(addprefix $(A)/,$(UNIT))
	@sh tests/run.sh test "$(TESTS)" "$(UNIT)"

check-long: deps $(B)/roughgas $(addprefix $(B)/,$(LONG))
	@sh tests/run.sh long "$(LONG)"

bench: $(B)/roughgas
	$(B)/roughgas bench

clean:
	rm -rf $(B) $(A)

# libFuzzer targets of every reader (checkpoint, XYZ, INI, command line),
# each run for FUZZ_SECONDS; needs clang
FUZZ_SECONDS ?= 60
.PHONY: fuzz
fuzz:
	@sh fuzz/run.sh $(FUZZ_SECONDS)
