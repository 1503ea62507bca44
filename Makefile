# roughgas - build, test, benchmark.
#   make            build build/roughgas
#   make run        install missing Debian packages, build, reproduce the
#                   paper on defaults (roughgas paper --quick)
#   make test       every test (unit, engine, physics, CLI, golden event
#                   streams; unit tests also under AddressSanitizer + UBSan),
#                   in parallel on the cores (JOBS=n to choose); ends
#                   "N passed, N failed, N skipped" (tests/run.sh). Measured
#                   from a fresh clone on this project's 2-core machine:
#                   the tests 383 s wall, 633 CPU-seconds; .ci/run (packages,
#                   build, make test, make check-long) 17 min 30 s
#   make check-long the long statistical tests, several seeds each (Haff's
#                   cooling rate, rough free cooling, seed independence),
#                   theta/T against the DSMC oracle (test_dsmc), a fault at
#                   every call site (long_faults.sh) and 100 kills
#                   (long_crash.sh): 606 s wall, 1039 CPU-seconds; .ci/run
#                   runs both
#   make mutate     the mutation score: each entry of tests/mutations/
#                   changed into the source, the tests it names rebuilt and
#                   run (they must fail), the file restored
#                   (tools/mutate.sh; MUT=name for one entry); not in make
#                   test or CI: 18 min for 70 entries on the 2 shared cores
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
# HDF5 (Debian's libhdf5-dev, serial) for the H5MD trajectories
# (src/lib/io/h5md.c); pkg-config's flags, else Debian's paths
H5CFLAGS := $(shell pkg-config --cflags hdf5 2>/dev/null || echo -I/usr/include/hdf5/serial)
H5LIBS   := $(shell pkg-config --libs hdf5 2>/dev/null || echo -lhdf5_serial)
LDLIBS   = -linih $(H5LIBS) -lm

# The layers, each a folder, each including only its own headers and those
# of the layers before it (tools/layers.sh checks the order):
#   src/lib/base      statuses, vectors, byte cursors, rng, durable files
#   src/lib/engine    the collision rules, predictions, calendar, the engine
#   src/lib/analysis  observables, statistics, the estimators, cellobs
#   src/lib/io        extended-XYZ configurations in and out
#   src/lib/run       the run driver, its files, checkpoints, the flat C API
#                     (these five make libroughgas)
#   src/app           the application: sweeps, the process pool, the
#                     paper's study, claims and report data (libroughgas-app.a,
#                     linked by the command line and tests, never installed)
#   src/cli           the command line, which alone prints, exits and reads
#                     the clock
LAYERS   = base engine analysis io run
LIBDIRS  = $(addprefix src/lib/,$(LAYERS))
LIBINC   = $(addprefix -I,$(LIBDIRS)) $(H5CFLAGS)
# each layer sees its own headers and those below (tools/layers.sh)
INC      = $(LIBINC) -Isrc/app -Isrc/cli
SRC      = $(foreach d,$(LIBDIRS),$(wildcard $(d)/*.c))
APPSRC   = $(wildcard src/app/*.c)
CLI      = $(wildcard src/cli/*.c)
HDR      = $(foreach d,$(LIBDIRS) src/app src/cli,$(wildcard $(d)/*.h))
OBJ      = $(patsubst src/%.c,%.o,$(SRC))
APPOBJ   = $(patsubst src/%.c,%.o,$(APPSRC))
CLIOBJ   = $(patsubst src/%.c,%.o,$(CLI))
TESTS    = $(patsubst tests/%.c,%,$(wildcard tests/test_*.c))
UNIT     = test_walls test_box test_gaxis test_drivemix test_collide test_predict test_boundary test_equeue test_engine test_nlist test_raw test_analysis test_cellobs test_cellmix test_checkpoint test_claims test_stats test_capi test_friction test_mixture test_species test_poly test_study test_tailfit test_paperstart test_params test_visco test_flowshare test_h5md test_corpus test_hcsstat test_tmode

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

# one object per source, under the same folders as the source
$(B)/lib/%.o: src/lib/%.c $(HDR) Makefile
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(LIBINC) -c $< -o $@
$(B)/%.o: src/%.c $(HDR) Makefile
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(INC) -c $< -o $@
$(B)/libroughgas.a: $(addprefix $(B)/,$(OBJ))
	rm -f $@ && ar rcs $@ $^
$(B)/libroughgas-app.a: $(addprefix $(B)/,$(APPOBJ))
	rm -f $@ && ar rcs $@ $^
$(B)/roughgas: $(addprefix $(B)/,$(CLIOBJ)) $(B)/libroughgas-app.a $(B)/libroughgas.a
	$(CC) $(CFLAGS) $^ $(LDLIBS) -o $@
$(B)/test_%: tests/test_%.c tests/harness.h $(B)/libroughgas-app.a $(B)/libroughgas.a Makefile
	$(CC) $(CFLAGS) $(INC) $< $(B)/libroughgas-app.a $(B)/libroughgas.a $(LDLIBS) -o $@
# test_checkpoint feeds the option parsers: it links their objects;
# test_params also the sweep's hooks; test_corpus replays the fuzzers'
# corpus through their targets (fuzz/fuzz_*.c, which it includes)
TESTCLI  = cli/cli_opts.o cli/cli.o
TESTSWEEP = cli/cmd_sweep.o $(TESTCLI)
FUZZSRC  = $(wildcard fuzz/fuzz_*.c)
$(B)/test_checkpoint: tests/test_checkpoint.c tests/harness.h $(addprefix $(B)/,$(TESTCLI)) $(B)/libroughgas-app.a $(B)/libroughgas.a Makefile
	$(CC) $(CFLAGS) $(INC) $< $(addprefix $(B)/,$(TESTCLI)) $(B)/libroughgas-app.a $(B)/libroughgas.a $(LDLIBS) -o $@
$(B)/test_corpus: tests/test_corpus.c tests/harness.h $(FUZZSRC) $(addprefix $(B)/,$(TESTCLI)) $(B)/libroughgas-app.a $(B)/libroughgas.a Makefile
	$(CC) $(CFLAGS) $(INC) $< $(addprefix $(B)/,$(TESTCLI)) $(B)/libroughgas-app.a $(B)/libroughgas.a $(LDLIBS) -o $@
$(B)/test_params: tests/test_params.c tests/harness.h $(addprefix $(B)/,$(TESTSWEEP)) $(B)/libroughgas-app.a $(B)/libroughgas.a Makefile
	$(CC) $(CFLAGS) $(INC) $< $(addprefix $(B)/,$(TESTSWEEP)) $(B)/libroughgas-app.a $(B)/libroughgas.a $(LDLIBS) -o $@

# test_dsmc links its own DSMC solver of the Boltzmann equation
$(B)/test_dsmc: tests/test_dsmc.c tests/dsmc.c tests/dsmc.h tests/harness.h $(B)/libroughgas-app.a $(B)/libroughgas.a Makefile
	$(CC) $(CFLAGS) $(INC) $< tests/dsmc.c $(B)/libroughgas-app.a $(B)/libroughgas.a $(LDLIBS) -o $@

$(A)/%.o: src/%.c $(HDR) Makefile
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(ASANFLAGS) $(INC) -c $< -o $@
$(A)/libroughgas.a: $(addprefix $(A)/,$(OBJ))
	rm -f $@ && ar rcs $@ $^
$(A)/libroughgas-app.a: $(addprefix $(A)/,$(APPOBJ))
	rm -f $@ && ar rcs $@ $^
$(A)/test_%: tests/test_%.c tests/harness.h $(A)/libroughgas-app.a $(A)/libroughgas.a Makefile
	$(CC) $(CFLAGS) $(ASANFLAGS) $(INC) $< $(A)/libroughgas-app.a $(A)/libroughgas.a $(LDLIBS) -o $@
$(A)/test_checkpoint: tests/test_checkpoint.c tests/harness.h $(addprefix $(A)/,$(TESTCLI)) $(A)/libroughgas-app.a $(A)/libroughgas.a Makefile
	$(CC) $(CFLAGS) $(ASANFLAGS) $(INC) $< $(addprefix $(A)/,$(TESTCLI)) $(A)/libroughgas-app.a $(A)/libroughgas.a $(LDLIBS) -o $@
$(A)/test_corpus: tests/test_corpus.c tests/harness.h $(FUZZSRC) $(addprefix $(A)/,$(TESTCLI)) $(A)/libroughgas-app.a $(A)/libroughgas.a Makefile
	$(CC) $(CFLAGS) $(ASANFLAGS) $(INC) $< $(addprefix $(A)/,$(TESTCLI)) $(A)/libroughgas-app.a $(A)/libroughgas.a $(LDLIBS) -o $@
$(A)/test_params: tests/test_params.c tests/harness.h $(addprefix $(A)/,$(TESTSWEEP)) $(A)/libroughgas-app.a $(A)/libroughgas.a Makefile
	$(CC) $(CFLAGS) $(ASANFLAGS) $(INC) $< $(addprefix $(A)/,$(TESTSWEEP)) $(A)/libroughgas-app.a $(A)/libroughgas.a $(LDLIBS) -o $@

deps:
	@sh tools/deps.sh

run: deps $(B)/roughgas
	$(B)/roughgas paper --quick

# test binaries with a table of long cases (run with --long)
LONG     = test_physics test_dsmc

# the LD_PRELOAD library of tests/t_faults.sh: counts and fails the calls
# that write files (tests/faultshim.c says how)
$(B)/faultshim.so: tests/faultshim.c Makefile
	@mkdir -p $(@D)
	$(CC) -O2 -g -Wall -Wextra $(filter -Werror,$(WARN)) -fPIC -shared $< -ldl -o $@

test: deps $(B)/roughgas $(B)/faultshim.so $(addprefix $(B)/,$(TESTS)) $(addprefix $(A)/,$(UNIT))
	@sh tests/run.sh test "$(TESTS)" "$(UNIT)"

check-long: deps $(B)/roughgas $(B)/faultshim.so $(addprefix $(B)/,$(LONG))
	@sh tests/run.sh long "$(LONG)"

bench: $(B)/roughgas
	$(B)/roughgas bench

.PHONY: mutate
mutate:
	@MUT='$(MUT)' sh tools/mutate.sh

clean:
	rm -rf $(B) $(A)

# libFuzzer targets of every reader (checkpoint, XYZ, INI, command line),
# each run for FUZZ_SECONDS; needs clang
FUZZ_SECONDS ?= 60
.PHONY: fuzz
fuzz:
	@sh fuzz/run.sh $(FUZZ_SECONDS)

# ---------------------------------------------------------------------------
# The installed library, program and Python package.
#   make shared     build/libroughgas.so.$(VERSION) (objects with -fPIC in
#                   build/pic/), with its soname link libroughgas.so.$(SOMAJOR)
#                   and the link libroughgas.so (for ctypes in the tree)
#   make install    PREFIX (/usr/local), DESTDIR honoured: bin/roughgas,
#                   lib/libroughgas.{a,so*}, include/roughgas.h and
#                   include/roughgas/*.h, lib/pkgconfig/roughgas.pc,
#                   share/roughgas/plots, man1/roughgas.1, bash completion,
#                   the Python package (PYDIR)
#   make uninstall  removes exactly those (PREFIX, DESTDIR as for install)
PREFIX  ?= /usr/local
BINDIR  ?= $(PREFIX)/bin
LIBDIR  ?= $(PREFIX)/lib
INCDIR  ?= $(PREFIX)/include
DATADIR ?= $(PREFIX)/share
MANDIR  ?= $(DATADIR)/man
COMPDIR ?= $(DATADIR)/bash-completion/completions
# Debian's python3 (numpy from python3-numpy), not whatever is first on PATH;
# the folder under PREFIX where it searches packages, as it says itself
# (tools/pydir.py: /usr/local/lib/python3.X/dist-packages,
# /usr/lib/python3/dist-packages, ~/.local/lib/python3.X/site-packages for
# PREFIX=$HOME/.local; elsewhere a line says which PYTHONPATH to set)
PYTHON  ?= /usr/bin/python3
PYDIR   ?= $(shell $(PYTHON) tools/pydir.py $(PREFIX))

VERSION := $(shell sed -n 's/^\#define RG_VERSION "\(.*\)"/\1/p' src/lib/base/version.h)
SOMAJOR := $(firstword $(subst ., ,$(VERSION)))
SONAME   = libroughgas.so.$(SOMAJOR)
# the public headers: those a program includes (with what they include);
# the engine's internals (queue, cells, initialiser, rng, writers) stay out
PUBHDR   = rgdecl.h version.h status.h vec.h collide.h simparams.h sim.h stats.h observe.h wire.h \
           cellobs.h run.h runtypes.h params.h checkpoint.h xyzread.h xyzwrite.h \
           capi.h analysis.h abfit.h cells.h combine.h corr.h flatness.h flowshare.h hcsstat.h tmode.h \
           hist.h lambda.h tailfit.h vdf.h
PYSRC    = $(wildcard python/roughgas/*.py)

$(B)/pic/%.o: src/%.c $(HDR) Makefile
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(LIBINC) -fPIC -fvisibility=hidden -c $< -o $@
$(B)/libroughgas.so.$(VERSION): $(addprefix $(B)/pic/,$(OBJ))
	$(CC) $(CFLAGS) -shared -Wl,-soname,$(SONAME) $^ $(H5LIBS) -lm -o $@
$(B)/$(SONAME) $(B)/libroughgas.so: $(B)/libroughgas.so.$(VERSION)
	ln -sf libroughgas.so.$(VERSION) $@

# Debian packages in build/deb/ (tools/deb.sh): roughgas, libroughgas0,
# libroughgas-dev, python3-roughgas; apt install ./build/deb/*.deb
.PHONY: deb
deb: $(B)/roughgas $(B)/libroughgas.a shared
	@sh tools/deb.sh

.PHONY: shared install uninstall
shared: $(B)/libroughgas.so.$(VERSION) $(B)/$(SONAME) $(B)/libroughgas.so
# the Python tests load the shared library of the tree
test: shared

# roughgas.pc and the Python package's _config.py hold the installed paths
# (without DESTDIR), so they are written at install time
install: $(B)/roughgas $(B)/libroughgas.a shared
	install -d $(DESTDIR)$(BINDIR) $(DESTDIR)$(LIBDIR)/pkgconfig \
	    $(DESTDIR)$(INCDIR)/roughgas $(DESTDIR)$(DATADIR)/roughgas/plots \
	    $(DESTDIR)$(MANDIR)/man1 $(DESTDIR)$(COMPDIR) $(DESTDIR)$(PYDIR)/roughgas
	install -m 755 $(B)/roughgas $(DESTDIR)$(BINDIR)/roughgas
	install -m 644 $(B)/libroughgas.a $(DESTDIR)$(LIBDIR)/libroughgas.a
	install -m 755 $(B)/libroughgas.so.$(VERSION) $(DESTDIR)$(LIBDIR)/
	ln -sf libroughgas.so.$(VERSION) $(DESTDIR)$(LIBDIR)/$(SONAME)
	ln -sf $(SONAME) $(DESTDIR)$(LIBDIR)/libroughgas.so
	install -m 644 include/roughgas.h $(DESTDIR)$(INCDIR)/roughgas.h
	install -m 644 $(foreach h,$(PUBHDR),$(wildcard $(addsuffix /$(h),$(LIBDIRS)))) $(DESTDIR)$(INCDIR)/roughgas/
	sed -e 's|@PREFIX@|$(PREFIX)|' -e 's|@LIBDIR@|$(LIBDIR)|' \
	    -e 's|@INCDIR@|$(INCDIR)|' -e 's|@VERSION@|$(VERSION)|' \
	    -e 's|@H5LIBS@|$(H5LIBS)|' \
	    roughgas.pc.in >$(DESTDIR)$(LIBDIR)/pkgconfig/roughgas.pc
	install -m 644 plots/*.gp plots/README.md $(DESTDIR)$(DATADIR)/roughgas/plots/
	install -m 644 man/roughgas.1 $(DESTDIR)$(MANDIR)/man1/roughgas.1
	install -m 644 completion/roughgas.bash $(DESTDIR)$(COMPDIR)/roughgas
	install -m 644 $(PYSRC) $(DESTDIR)$(PYDIR)/roughgas/
	printf '# written by make install\nLIBDIR = "%s"\nBINDIR = "%s"\nPLOTS = "%s"\n' \
	    '$(LIBDIR)' '$(BINDIR)' '$(DATADIR)/roughgas/plots' \
	    >$(DESTDIR)$(PYDIR)/roughgas/_config.py

# the directories roughgas alone owns go whole (with a __pycache__ Python
# may have written); shared ones (bin, lib, man1, ...) only lose our files
uninstall:
	rm -f $(DESTDIR)$(BINDIR)/roughgas $(DESTDIR)$(LIBDIR)/libroughgas.a \
	    $(DESTDIR)$(LIBDIR)/libroughgas.so $(DESTDIR)$(LIBDIR)/$(SONAME) \
	    $(DESTDIR)$(LIBDIR)/libroughgas.so.$(VERSION) \
	    $(DESTDIR)$(LIBDIR)/pkgconfig/roughgas.pc $(DESTDIR)$(INCDIR)/roughgas.h \
	    $(DESTDIR)$(MANDIR)/man1/roughgas.1 $(DESTDIR)$(COMPDIR)/roughgas
	rm -rf $(DESTDIR)$(INCDIR)/roughgas $(DESTDIR)$(DATADIR)/roughgas \
	    $(DESTDIR)$(PYDIR)/roughgas
