# hct — the optimal-hematocrit toolkit.
#
# One non-recursive GNU Makefile.  Everything is built under $(BUILD):
#   $(BUILD)/libhct.a      the library: src/core src/rheo src/net src/lbm src/fit
#   $(BUILD)/bin/hct-*     one tool per src/tools/hct-*.c; other files in
#                          src/tools/ are front-end code shared by the tools
#   $(BUILD)/tests/        cmocka unit and hard-case tests (tests/unit, tests/hard)
#                          and the slow ones (tests/slow)
# Shell tests in tests/cli/*.sh drive the built tools; tests/bench/*.sh and
# tests/demo/*.sh are the benchmark and demo jobs.  New modules need no edit
# here: drop the file into its folder.
#
# Tests:
#   make check             the fast suite (unit, hard, cli, man-page lint):
#                          seconds, for every change
#   make check-slow        the tests too slow for that (tests/slow: large
#                          meshes); CI runs both
#   make unit | cli | lint-man   one part of make check
#   make check T=test_pries      one test alone, by name: a cmocka program
#                          (fast or slow) or a shell test (T=pries runs
#                          tests/cli/pries.sh); T may list several
#   make unit T=test_tree_hard, make check-slow T=..., make cli T=pries
#                          the same within one suite (memcheck and sanitize
#                          take T too)
#   make sanitize          unit, cli and check-slow under ASan and UBSan
#   make memcheck          the fast cmocka tests under valgrind
#   make fuzz, fuzz-short, fuzz-regress   the libFuzzer harnesses (below)
#
# Other targets:
#   make all               the tools (the default)
#   make deps              the Debian packages the build and the tests need
#   make bench             tests/bench/*.sh into tests/bench/results.md
#                          (BENCH_SH=... runs some of them)
#   make figures           doc/figures/*.png from the built tools
#   make study [QUICK=1]   the 2D study into data/study (QUICK: a coarse one
#                          into $(BUILD)/study-quick)
#   make demo              tests/demo/*.sh
#   make install, uninstall   the tools, man pages and models/ under PREFIX
#                          (/usr/local; BINDIR, MANDIR, DATADIR), DESTDIR
#   make clean             removes $(BUILD), build and build-san

VERSION    = 0.1.0
# The commit the tools are built from (git describe, with -dirty for
# uncommitted changes; nothing outside a git tree) goes into the version
# they print and write into their files' provenance lines: "0.1.0
# (ccc1d5a)".  The objects that use it depend on a stamp rewritten only
# when the commit changes, so that no object keeps an old one.
BUILD_ID  := $(shell git describe --always --dirty 2>/dev/null)
HCT_VERSION_STR = $(VERSION)$(if $(BUILD_ID), ($(BUILD_ID)))
PREFIX    ?= /usr/local
BINDIR    ?= $(PREFIX)/bin
MANDIR    ?= $(PREFIX)/share/man
DATADIR   ?= $(PREFIX)/share/hct
BUILD     ?= build

CC        ?= cc
CFLAGS    ?= -O2 -g
LDFLAGS   ?=
PKG_CONFIG ?= pkg-config

# Required flags live apart from the user's CFLAGS.  No -ffast-math: the
# code relies on isnan/isfinite and on IEEE rounding.
HCT_CFLAGS = -std=c11 -D_POSIX_C_SOURCE=200809L -DHCT_VERSION='"$(HCT_VERSION_STR)"' \
             -Wall -Wextra -Wshadow -Wstrict-prototypes -Wmissing-prototypes \
             -Wno-unused-parameter -fopenmp -Isrc -MMD -MP \
             $(GSL_CFLAGS) $(NLOPT_CFLAGS)

GSL_CFLAGS   := $(shell $(PKG_CONFIG) --cflags gsl 2>/dev/null)
GSL_LIBS     := $(shell $(PKG_CONFIG) --libs gsl 2>/dev/null || echo -lgsl -lgslcblas -lm)
NLOPT_CFLAGS := $(shell $(PKG_CONFIG) --cflags nlopt 2>/dev/null)
NLOPT_LIBS   := $(shell $(PKG_CONFIG) --libs nlopt 2>/dev/null || echo -lnlopt)
CMOCKA_LIBS  := $(shell $(PKG_CONFIG) --libs cmocka 2>/dev/null || echo -lcmocka)
# SUNDIALS ships no pkg-config file on Debian: override on other systems.
SUNDIALS_LIBS ?= -lsundials_kinsol -lsundials_nvecserial \
                 -lsundials_sunlinsolklu -lsundials_sunlinsolspgmr \
                 -lsundials_sunmatrixsparse -lklu -lamd
# SuiteSparse's Cholesky, for the pressure Laplacian of networks.
CHOLMOD_LIBS ?= -lcholmod

LIBS = $(GSL_LIBS) $(NLOPT_LIBS) $(SUNDIALS_LIBS) $(CHOLMOD_LIBS) -fopenmp -lm

LIB_SRC   := $(sort $(wildcard src/core/*.c src/rheo/*.c src/net/*.c src/lbm/*.c src/fit/*.c))
TOOL_SRC  := $(sort $(wildcard src/tools/hct-*.c))
FRONT_SRC := $(sort $(filter-out $(TOOL_SRC),$(wildcard src/tools/*.c)))
TEST_SRC  := $(sort $(wildcard tests/unit/test_*.c tests/hard/test_*.c))
SLOW_SRC  := $(sort $(wildcard tests/slow/test_*.c))
CLI_SRC   := $(sort $(filter-out %/lib.sh %/run.sh,$(wildcard tests/cli/*.sh)))
BENCH_SRC := $(sort $(wildcard tests/bench/*.c))

LIB_OBJ   := $(LIB_SRC:%.c=$(BUILD)/obj/%.o)
FRONT_OBJ := $(FRONT_SRC:%.c=$(BUILD)/obj/%.o)
TOOLS     := $(TOOL_SRC:src/tools/%.c=$(BUILD)/bin/%)
TESTS     := $(TEST_SRC:tests/%.c=$(BUILD)/tests/%)
SLOW      := $(SLOW_SRC:tests/%.c=$(BUILD)/tests/%)
BENCHES   := $(BENCH_SRC:tests/bench/%.c=$(BUILD)/bench/%)
MANPAGES  := $(sort $(wildcard man/*.[157]))
LIBHCT    := $(BUILD)/libhct.a
FRONT     := $(BUILD)/libhct-front.a

.PHONY: all check check-slow unit cli lint-man bench demo install uninstall clean deps \
        sanitize memcheck figures study \
        fuzz fuzz-short fuzz-regress fuzz-build fuzz-bins fuzz-corpus fuzz-clean

# The objects of the tools, tests and benchmarks are reached only through
# the pattern rules that link them: without this make would delete them
# after the first build, and rebuild them all the next time.
.SECONDARY: $(TOOL_SRC:%.c=$(BUILD)/obj/%.o) $(TEST_SRC:%.c=$(BUILD)/obj/%.o) \
            $(SLOW_SRC:%.c=$(BUILD)/obj/%.o) $(BENCH_SRC:%.c=$(BUILD)/obj/%.o)

all: $(TOOLS)

VERSION_OBJ := $(patsubst %.c,$(BUILD)/obj/%.o,$(shell grep -l HCT_VERSION src/*/*.c 2>/dev/null))
$(VERSION_OBJ): $(BUILD)/version.stamp
$(BUILD)/version.stamp: FORCE
	@mkdir -p $(@D)
	@echo '$(HCT_VERSION_STR)' >$@.tmp
	@if cmp -s $@.tmp $@; then rm -f $@.tmp; else mv $@.tmp $@; fi
.PHONY: FORCE
FORCE:

$(BUILD)/obj/%.o: %.c
	@mkdir -p $(@D)
	$(CC) $(HCT_CFLAGS) $(CFLAGS) -c $< -o $@

# The cells' kernels take square roots of many nodes in vector
# instructions: without errno (never set there: no negative argument) and
# with selects that ignore the floating-point flags (never read).  The
# values are the same correctly rounded ones.
$(BUILD)/obj/src/lbm/ibm.o $(BUILD)/obj/src/lbm/membrane.o $(BUILD)/obj/src/lbm/cells.o: \
  HCT_CFLAGS += -fno-math-errno -fno-trapping-math

$(LIBHCT): $(LIB_OBJ)
	@mkdir -p $(@D)
	rm -f $@ && $(AR) rcs $@ $^

$(FRONT): $(FRONT_OBJ)
	@mkdir -p $(@D)
	rm -f $@ && $(AR) rcs $@ $^

$(BUILD)/bin/%: $(BUILD)/obj/src/tools/%.o $(FRONT) $(LIBHCT)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(LDFLAGS) -o $@ $< $(FRONT) $(LIBHCT) $(LIBS)

$(BUILD)/tests/%: $(BUILD)/obj/tests/%.o $(LIBHCT)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(LDFLAGS) $(TEST_WRAP) -o $@ $< $(LIBHCT) $(CMOCKA_LIBS) $(LIBS)

# the fit's failures that good data never reach, with a wrapped model
$(BUILD)/tests/unit/test_calibrate_fail: TEST_WRAP := -Wl,--wrap=hct_twofluid_eval
# the fixed point's lagged pressure solves failing, with a wrapped iteration
$(BUILD)/tests/unit/test_netsolve_fail: TEST_WRAP := -Wl,--wrap=hct_laplace_solve_cg

$(BUILD)/bench/%: $(BUILD)/obj/tests/bench/%.o $(FRONT) $(LIBHCT)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(LDFLAGS) -o $@ $< $(FRONT) $(LIBHCT) $(LIBS)

# ---- tests ---------------------------------------------------------------
# The names of the cmocka tests are unique across the suites, so that
# MEMCHECK_SKIP and T (see the header) name one program.
TEST_DUPS := $(foreach n,$(sort $(notdir $(TESTS) $(SLOW))),\
               $(if $(word 2,$(filter %/$(n),$(TESTS) $(SLOW))),$(n)))
ifneq ($(strip $(TEST_DUPS)),)
$(error cmocka tests of the same name in two folders: $(strip $(TEST_DUPS)))
endif
pick = $(if $(T),$(filter $(addprefix %/,$(T) $(addsuffix .sh,$(T))),$(1)),$(1))
UNIT_RUN := $(call pick,$(TESTS))
SLOW_RUN := $(call pick,$(SLOW))
CLI_RUN  := $(call pick,$(CLI_SRC))

# run-tests LIST,SUITE: every program of LIST, then fail if one failed
define run-tests
@sh tests/run-unit.sh $(1) || { echo "$(2) tests FAILED"; exit 1; }
endef
# nothing-named SUITE: a T that names no test of the suite is an error
nothing-named = @echo "$(1): no test named '$(T)'"; exit 2

ifeq ($(T),)
check: unit cli lint-man
else
# one test or a few, from whichever suite has them
check: $(UNIT_RUN) $(SLOW_RUN) $(if $(CLI_RUN),$(TOOLS))
	$(if $(UNIT_RUN)$(SLOW_RUN)$(CLI_RUN),,$(call nothing-named,check))
	$(if $(UNIT_RUN)$(SLOW_RUN),$(call run-tests,$(UNIT_RUN) $(SLOW_RUN),cmocka))
	$(if $(CLI_RUN),@HCT_BIN=$(abspath $(BUILD)/bin) sh tests/cli/run.sh $(CLI_RUN))
endif

unit: $(UNIT_RUN)
	$(if $(UNIT_RUN),$(call run-tests,$(UNIT_RUN),unit),$(call nothing-named,unit))

check-slow: $(SLOW_RUN)
	$(if $(SLOW_RUN),$(call run-tests,$(SLOW_RUN),slow),$(call nothing-named,check-slow))

cli: $(TOOLS)
	$(if $(CLI_RUN),,$(call nothing-named,cli))
	@HCT_BIN=$(abspath $(BUILD)/bin) sh tests/cli/run.sh $(CLI_RUN)

-include $(SLOW_SRC:%.c=$(BUILD)/obj/%.d)

lint-man:
	@fail=0; for m in $(MANPAGES); do \
	  out=$$(mandoc -Tlint -W warning $$m 2>&1); \
	  if [ -n "$$out" ]; then echo "$$out"; fail=1; fi; done; \
	test $$fail = 0 && echo "man pages: $(words $(MANPAGES)) lint clean" || \
	  { echo "man pages: lint FAILED"; exit 1; }

# The cmocka and shell tests, the slow ones too, under AddressSanitizer
# and UBSan, in their own build tree.
sanitize:
	$(MAKE) BUILD=build-san \
	  CFLAGS='-O1 -g -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer' \
	  LDFLAGS='-fsanitize=address,undefined' $(if $(T),check,unit cli check-slow)

# Benchmarks: tests/bench/*.sh (or those named in BENCH_SH), with the
# tools in HCT_BIN and the bench programs built from tests/bench/*.c in
# HCT_BENCH.  Each job's output, headed by the date, the version and
# commit and the machine, replaces its section of $(BENCH_RESULTS) and
# the other sections stay (tests/bench/merge.awk); the file is committed:
# the README quotes it.
BENCH_SH      ?= $(sort $(wildcard tests/bench/*.sh))
BENCH_RESULTS  = tests/bench/results.md
bench: $(TOOLS) $(BENCHES)
	@out=$(BUILD)/bench-results.md; new=$(BUILD)/bench-new.md; sec=$(BUILD)/bench-section.txt; \
	when="hct $(VERSION) ($$(git describe --always --dirty 2>/dev/null || echo 'not a git tree')), $$(uname -sm), $$(nproc) cores, $$(sed -n 's/^model name[^:]*: //p' /proc/cpuinfo | head -n 1)"; \
	: >$$new; \
	for b in $(BENCH_SH); do echo "== $$b"; \
	  HCT_BIN=$(abspath $(BUILD)/bin) HCT_BENCH=$(abspath $(BUILD)/bench) sh $$b >$$sec || \
	    { cat $$sec; echo "bench FAILED: $$b"; exit 1; }; \
	  cat $$sec; { echo "## $$b ($$(date -u '+%Y-%m-%d %H:%M') UTC, $$when)"; echo; echo '```'; \
	    cat $$sec; echo '```'; echo; } >>$$new; done; \
	{ echo "# hct benchmark results"; echo; \
	  echo "Written by \`make bench\`, each section by the last run of its job (\`make bench"; \
	  echo "BENCH_SH=...\` replaces the sections of the jobs it runs and keeps the others):"; \
	  echo "its heading says when, on which commit and on which machine.  Each section says"; \
	  echo "what its times are (medians of N runs, or one run a row); compare times of one"; \
	  echo "run only."; \
	  awk -v order="$(sort $(wildcard tests/bench/*.sh))" -f tests/bench/merge.awk $$new \
	    $$(test -f $(BENCH_RESULTS) && echo $(BENCH_RESULTS) || echo /dev/null); } >$$out; \
	cp $$out $(BENCH_RESULTS) && echo "bench: results in $(BENCH_RESULTS)"

# Figures: each doc/figures/NAME.gp draws doc/figures/NAME.png with
# gnuplot from runs of the built tools (doc/figures/setup.gnuplot holds
# the terminal and the common style).
FIGURE_GP := $(sort $(wildcard doc/figures/*.gp))
figures: $(TOOLS)
	@for g in $(FIGURE_GP); do \
	  gnuplot -e "bin='$(abspath $(BUILD)/bin)'; out='$${g%.gp}.png'" $$g || exit 1; \
	  echo "figure $${g%.gp}.png"; done

# The 2D study (models/study.sh): hct-lbm sweeps over H_t at several
# widths and capillary numbers, fitted by hct-calibrate, into data/study
# (QUICK=1: a coarse version into build/study-quick).  Resumable: run it
# again after an interruption.
study: $(TOOLS)
	HCT_BIN=$(abspath $(BUILD)/bin) bash models/study.sh \
	  $(if $(QUICK),$(BUILD)/study-quick quick,data/study full)

demo: $(TOOLS)
	@for d in $(sort $(wildcard tests/demo/*.sh)); do \
	  HCT_BIN=$(abspath $(BUILD)/bin) sh $$d || exit 1; done

# ---- install -------------------------------------------------------------
# The tools, their pages, and models/ (the scenes, parameter sets and
# scripts the pages' examples use) into $(DATADIR)/models.
MODEL_FILES := $(sort $(wildcard models/*))
install: $(TOOLS)
	mkdir -p $(DESTDIR)$(BINDIR) $(DESTDIR)$(DATADIR)/models
	cp -f $(TOOLS) $(DESTDIR)$(BINDIR)/
	for m in $(MANPAGES); do s=$${m##*.}; \
	  mkdir -p $(DESTDIR)$(MANDIR)/man$$s; \
	  cp -f $$m $(DESTDIR)$(MANDIR)/man$$s/; done
	cp -f $(MODEL_FILES) $(DESTDIR)$(DATADIR)/models/

uninstall:
	for t in $(notdir $(TOOLS)); do rm -f $(DESTDIR)$(BINDIR)/$$t; done
	for m in $(MANPAGES); do s=$${m##*.}; \
	  rm -f $(DESTDIR)$(MANDIR)/man$$s/$$(basename $$m); done
	for f in $(notdir $(MODEL_FILES)); do rm -f $(DESTDIR)$(DATADIR)/models/$$f; done
	-rmdir $(DESTDIR)$(DATADIR)/models $(DESTDIR)$(DATADIR) 2>/dev/null

# Reads of uninitialised memory, which the sanitizers do not see, under
# valgrind's memcheck: every unit and hard test but those named in
# MEMCHECK_SKIP; not tests/slow, whose meshes would take valgrind many
# minutes (a product with uninitialised garbage times 0 broke a CG solve
# once, and only on some machines).
MEMCHECK_SKIP =
memcheck: $(UNIT_RUN)
	@n=0; for t in $(UNIT_RUN); do \
	  case " $(MEMCHECK_SKIP) " in *" $${t##*/} "*) continue;; esac; \
	  valgrind -q --error-exitcode=9 $$t >/dev/null 2>$(BUILD)/memcheck.log || \
	    { cat $(BUILD)/memcheck.log; echo "memcheck FAILED: $$t"; exit 1; }; \
	  n=$$((n + 1)); done; echo "memcheck: $$n tests clean"

clean:
	rm -rf $(BUILD) build build-san

# ---- dependencies (Debian 12) ---------------------------------------------
DEBIAN_PKGS = build-essential pkg-config libgsl-dev libnlopt-dev \
              libsundials-dev libsuitesparse-dev libcmocka-dev gnuplot-nox mandoc \
              valgrind clang libclang-rt-14-dev libomp-dev parallel

deps:
	@missing=$$(for p in $(DEBIAN_PKGS); do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q 'ok installed' || echo $$p; done); \
	if [ -z "$$missing" ]; then echo "deps: all Debian packages present"; exit 0; fi; \
	if [ "$$(id -u)" = 0 ]; then sudo=; else sudo=sudo; fi; \
	echo "deps: installing $$missing"; \
	$$sudo apt-get update -q && \
	DEBIAN_FRONTEND=noninteractive $$sudo apt-get install -y -q $$missing

# ---- fuzzing (libFuzzer) -------------------------------------------------
# make fuzz        builds the harnesses tests/fuzz/fuzz_*.c with clang under
#                  libFuzzer, AddressSanitizer (LeakSanitizer on) and UBSan,
#                  library included, in $(FUZZ_BUILD)/ (apart from build/);
#                  assembles seed corpora from models/, data/, a native
#                  network written by hct-network, a checkpoint written by
#                  hct-lbm and number strings; then runs each harness for
#                  FUZZ_TIME seconds with -seed=FUZZ_SEED, keeping what it
#                  finds in $(FUZZ_BUILD)/corpus/TARGET for the next run.
# make fuzz-short  deterministic, for CI (about a minute): fuzz-regress, then a fresh corpus,
#                  one process, -seed=FUZZ_SEED -runs=FUZZ_SHORT_RUNS each,
#                  address randomisation off (libFuzzer's comparison tables
#                  hash code addresses: with ASLR the same seed mutates
#                  differently); `make fuzz FUZZ_RUNS=N` is the same with N.
# make fuzz-regress  each harness on its saved inputs, tests/fuzz/crashes/TARGET/.
# make fuzz-clean  removes $(FUZZ_BUILD)/ (make clean leaves it).
# FUZZ_TARGETS='netflow parse' picks harnesses (TARGET in fuzz_TARGET.c).
# A failing input is written to $(FUZZ_BUILD)/artifacts/TARGET/; replay it
# from the top of the tree with  $(FUZZ_BUILD)/fuzz/fuzz_TARGET FILE,
# shrink it with -minimize_crash=1 -runs=10000, and keep it in
# tests/fuzz/crashes/TARGET/ with a line in the README there.
FUZZ_BUILD      ?= build-fuzz
FUZZ_CC         ?= clang
FUZZ_TIME       ?= 60
FUZZ_RUNS       ?=
FUZZ_SHORT_RUNS ?= 30000
FUZZ_SEED       ?= 1
FUZZ_OPTS       ?= -max_len=131072 -timeout=20 -rss_limit_mb=2048 -print_final_stats=1
FUZZ_SRC        := $(sort $(wildcard tests/fuzz/fuzz_*.c))
FUZZ_TARGETS    ?= $(FUZZ_SRC:tests/fuzz/fuzz_%.c=%)
FUZZ_BINS       := $(FUZZ_SRC:tests/fuzz/%.c=$(BUILD)/fuzz/%)
FUZZ_SAN        = -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
FUZZ_SEEDS      = $(FUZZ_BUILD)/seeds
FUZZ_NUMBERS    = 0 1 0.45 -2.5 1e-3 6.02e23 1e308 1e-310 0x1p-3 \
                  0.1,0.2,0.3 5:25:5 1:1000:4:log 0:1:11 2:2:1 -1,0,1 1e5:1e-5:7:log

fuzz: fuzz-build fuzz-corpus
	@fail=0; norand=; \
	if setarch $$(uname -m) -R true 2>/dev/null; then norand="setarch $$(uname -m) -R"; fi; \
	for t in $(FUZZ_TARGETS); do \
	  c=$(FUZZ_BUILD)/corpus/$$t; a=$(FUZZ_BUILD)/artifacts/$$t; \
	  if [ -n "$(FUZZ_RUNS)" ]; then rm -rf $$c; lim=-runs=$(FUZZ_RUNS); \
	  else lim=-max_total_time=$(FUZZ_TIME); fi; \
	  mkdir -p $$c $$a; dict=; \
	  if [ -f tests/fuzz/$$t.dict ]; then dict=-dict=tests/fuzz/$$t.dict; fi; \
	  echo "== fuzz $$t ($$lim -seed=$(FUZZ_SEED))"; \
	  if OMP_NUM_THREADS=1 $$norand $(FUZZ_BUILD)/fuzz/fuzz_$$t -seed=$(FUZZ_SEED) $$lim $$dict \
	       $(FUZZ_OPTS) -artifact_prefix=$$a/ $$c $(FUZZ_SEEDS)/$$t \
	       >$(FUZZ_BUILD)/$$t.log 2>&1; then \
	    grep -E 'DONE |^Done' $(FUZZ_BUILD)/$$t.log; \
	  else tail -n 30 $(FUZZ_BUILD)/$$t.log; \
	    echo "fuzz $$t FAILED: input in $$a/, log $(FUZZ_BUILD)/$$t.log"; fail=1; fi; \
	done; test $$fail = 0

fuzz-short: fuzz-regress
	@$(MAKE) --no-print-directory fuzz FUZZ_RUNS=$(FUZZ_SHORT_RUNS)

fuzz-regress: fuzz-build
	@fail=0; for t in $(FUZZ_TARGETS); do \
	  set -- $$(ls tests/fuzz/crashes/$$t/* 2>/dev/null | grep -v README); \
	  [ $$# = 0 ] && continue; \
	  for f in "$$@"; do OMP_NUM_THREADS=1 $(FUZZ_BUILD)/fuzz/fuzz_$$t $$f \
	    >$(FUZZ_BUILD)/regress.log 2>&1 || { echo "fuzz-regress: $$f FAILED"; fail=1; }; \
	  done; echo "fuzz-regress $$t: $$# inputs"; done; test $$fail = 0

# The library and harnesses, built by the rules above in their own tree.
fuzz-build:
	@$(MAKE) --no-print-directory BUILD=$(FUZZ_BUILD) CC=$(FUZZ_CC) \
	  CFLAGS='-O1 -g $(FUZZ_SAN) -fsanitize=fuzzer-no-link -Wno-pass-failed' \
	  LDFLAGS='$(FUZZ_SAN) -fsanitize=fuzzer' fuzz-bins

fuzz-bins: $(FUZZ_BINS)
.SECONDARY: $(FUZZ_SRC:%.c=$(BUILD)/obj/%.o)

$(BUILD)/fuzz/%: $(BUILD)/obj/tests/fuzz/%.o $(LIBHCT)
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(LDFLAGS) -o $@ $< $(LIBHCT) $(LIBS)

# Seeds, one directory per harness, made afresh from the tree's files and
# the tools' output (the normal build's hct-lbm and hct-network).
fuzz-corpus: $(BUILD)/bin/hct-lbm $(BUILD)/bin/hct-network
	@rm -rf $(FUZZ_SEEDS) $(FUZZ_BUILD)/ckpt-run
	@for t in $(FUZZ_TARGETS); do mkdir -p $(FUZZ_SEEDS)/$$t; done
	@mkdir -p $(FUZZ_SEEDS)/ini $(FUZZ_SEEDS)/scene $(FUZZ_SEEDS)/netnative \
	  $(FUZZ_SEEDS)/netflow $(FUZZ_SEEDS)/checkpoint $(FUZZ_SEEDS)/parse
	cp models/*.scene tests/fuzz/checkpoint.scene $(FUZZ_SEEDS)/scene/
	cp models/*.scene models/default.params tests/fuzz/checkpoint.scene $(FUZZ_SEEDS)/ini/
	cp data/rat-mesentery-netflow.dat $(FUZZ_SEEDS)/netflow/
	printf '%s\n' 'tiny bifurcation' '300. 100. 20. box dimensions in microns' \
	  '3 1 1 number of tissue points in x,y,z directions' '100. outer bound distance' \
	  '150. max. segment length' '4 maximum number of segments per node' \
	  '3 total number of segments' 'SegName Type StartNode EndNode Diam Flow[nl/min] Hd' \
	  '1 5 1 2 20 1.0 0.45' '2 5 2 3 15 0.5 0.45' '3 4 2 4 10 0.5 0.45' \
	  '4 number of nodes' 'Name x y z' '1 0 0 0' '2 100 0 0' '3 200 50 0' '4 200 -50 0' \
	  '3 Total number of boundary nodes' 'Node Bctype Press/Flow HD PO2' \
	  '1 0 40 0.45 40' '3 0 20 0.45 40' '4 2 -0.5 0.45 40' >$(FUZZ_SEEDS)/netflow/tiny.dat
	sed -n '/^hct-network 1$$/,/^\.Ed$$/p' man/hct-network.5 | grep -v '^\.' \
	  >$(FUZZ_SEEDS)/netnative/man-example.net
	$(BUILD)/bin/hct-network --generate tree --levels 3 >$(FUZZ_SEEDS)/netnative/tree.net
	$(BUILD)/bin/hct-network --generate mesh --segments 20 >$(FUZZ_SEEDS)/netnative/mesh.net
	printf 'hct-network 1\nunits Pa ul/min\nnode 1 0 0 0\nnode 2 100 0 0\nnode 3 0 80 0\nseg 1 1 2 10 -\nseg 2 1 3 8 120\nflow 1 0.5 0.45\npressure 2 10\npressure 3 12\n' \
	  >$(FUZZ_SEEDS)/netnative/nodes.net
	$(BUILD)/bin/hct-lbm tests/fuzz/checkpoint.scene -o $(FUZZ_BUILD)/ckpt-run -q >/dev/null
	cp $(FUZZ_BUILD)/ckpt-run/seed.ckpt $(FUZZ_SEEDS)/checkpoint/
	@k=0; for n in $(FUZZ_NUMBERS); do k=$$((k + 1)); \
	  printf '%s' "$$n" >$(FUZZ_SEEDS)/parse/n$$k; done

fuzz-clean:
	rm -rf $(FUZZ_BUILD)

-include $(FUZZ_SRC:%.c=$(BUILD)/obj/%.d)

-include $(LIB_OBJ:.o=.d) $(FRONT_OBJ:.o=.d) $(TOOL_SRC:src/tools/%.c=$(BUILD)/obj/src/tools/%.d) \
         $(TEST_SRC:%.c=$(BUILD)/obj/%.d) $(BENCH_SRC:%.c=$(BUILD)/obj/%.d)
