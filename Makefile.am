# evbench, one non-recursive Makefile. Each feature area lists its own files in a
# fragment under mk/, so adding a module never edits this file.
ACLOCAL_AMFLAGS = -I m4

# Every target sees the core; the command layer also sees itself; only the front
# end (src/evbench's own objects) sees src/ui. An upward #include does not compile.
AM_CPPFLAGS = -I$(srcdir)/src/core \
	-DEVBENCH_PKGDATADIR='"$(pkgdatadir)"' -D_GNU_SOURCE
CMD_CPPFLAGS = $(AM_CPPFLAGS) -I$(srcdir)/src/cmd
AM_CFLAGS = -std=gnu11 -pthread $(WARN_CFLAGS) $(SAN_CFLAGS) $(PREFIX_MAP_CFLAGS)
AM_LDFLAGS = -pthread $(SAN_CFLAGS)

noinst_LIBRARIES = src/core/libevcore.a src/cmd/libevcmd.a
src_core_libevcore_a_SOURCES =
# The command language (src/cmd): its own library, built without src/ui on the
# include path; tests/unit/t-cmd-link links it with the core alone.
src_cmd_libevcmd_a_SOURCES =
src_cmd_libevcmd_a_CPPFLAGS = $(CMD_CPPFLAGS)
bin_PROGRAMS = src/evbench
src_evbench_SOURCES =
src_evbench_CPPFLAGS = $(CMD_CPPFLAGS) -I$(srcdir)/src/ui
src_evbench_CFLAGS = $(AM_CFLAGS) $(READLINE_CFLAGS) $(CURSES_CFLAGS)
src_evbench_LDADD = src/cmd/libevcmd.a src/core/libevcore.a $(READLINE_LIBS) \
	$(CURSES_LIBS) -lm

# Unit tests link only the core library (proving it has no UI dependency).
check_PROGRAMS =
UNIT_TESTS =
CORE_LDADD = src/core/libevcore.a -lm
CMD_LDADD = src/cmd/libevcmd.a src/core/libevcore.a -lm
EXTRA_PROGRAMS =
EXTRA_DIST = README.md HACKING.md COPYING scripts tests/scripts tests/e2e tests/bin \
	tests/bad-input tests/security tests/data man/evbench.1 docs
CLEANFILES =

include mk/base.am
include mk/part1.am
include mk/markov.am
include mk/dte.am
include mk/plot.am
include mk/dash.am
include mk/bench.am
include mk/fuzz.am
include mk/lap.am
include mk/security.am
include mk/logs.am
include mk/calib.am

dist_man_MANS = man/evbench.1

# make check: automake's parallel test harness with its TAP driver, so
# `make -j2 check` runs tests in parallel and `make check TESTS='tests/e2e/plot.sh'`
# runs a subset. The tests:
#  - unit programs (TAP), listed in UNIT_TESTS by the mk/*.am fragments;
#  - every tests/scripts/*.evb (self-checking scripts), every tests/bad-input/*.evb
#    (one test per case of the catalogue), every tests/e2e/*.sh and tests/security/*.sh
#    (attacks that must fail), found by GNU
#    make's $(wildcard): a new file there runs with no registration step.
# Each runs under tests/bin/test-env (a scratch folder of its own; output made TAP,
# exit 77 a SKIP). check-local then adds up the results into the closing line
# "N passed, N failed, N skipped" (also tests/summary.txt).
TEST_GLOBS = tests/scripts/*.evb tests/bad-input/*.evb tests/e2e/*.sh tests/security/*.sh
FOUND_TESTS = @GLOB_TESTS@
TESTS = $(UNIT_TESTS) $(FOUND_TESTS)
TEST_EXTENSIONS = .evb .sh
TEST_SUITE_LOG = tests/test-suite.log
TAP_DRIVER = $(SHELL) $(srcdir)/tests/bin/tap-quiet env AM_TAP_AWK='$(AWK)' $(SHELL) $(top_srcdir)/build-aux/tap-driver.sh
LOG_DRIVER = $(TAP_DRIVER)
EVB_LOG_DRIVER = $(TAP_DRIVER)
SH_LOG_DRIVER = $(TAP_DRIVER)
TEST_ENV = sh $(srcdir)/tests/bin/test-env
LOG_COMPILER = $(TEST_ENV)
EVB_LOG_COMPILER = $(TEST_ENV) sh $(srcdir)/tests/bin/run-evb
SH_LOG_COMPILER = $(TEST_ENV) sh
AM_TESTS_ENVIRONMENT = srcdir='$(abs_srcdir)' builddir='$(abs_builddir)'; export srcdir builddir;

# The test folders are distributed whole: leave out the results of an in-tree run
# (a stale .log in a read-only source would stand for the test in a VPATH build).
dist-hook:
	rm -f $(distdir)/tests/*/*.log $(distdir)/tests/*/*.trs

# check-TESTS fails when a test fails; its errors are ignored so that check-local
# still prints the closing line, and fails in its place.
.IGNORE: check-TESTS
check-local: check-TESTS
	@$(SHELL) $(srcdir)/tests/bin/summary $(TEST_LOGS:.log=.trs)

# Shipped data (presets, cycles, courses, logs) is installed under $(pkgdatadir) by
# automake's data primaries, so make uninstall removes exactly those files. Each
# folder's files are found by glob (a file added to data/ needs no line here).
data_files = $(patsubst $(srcdir)/%,%,$(wildcard $(srcdir)/data/$(1)/*))
vehiclesdir = $(pkgdatadir)/vehicles
dist_vehicles_DATA = $(call data_files,vehicles)
cyclesdir = $(pkgdatadir)/cycles
dist_cycles_DATA = $(call data_files,cycles)
coursesdir = $(pkgdatadir)/courses
dist_courses_DATA = $(call data_files,courses)
logsdir = $(pkgdatadir)/logs
dist_logs_DATA = $(call data_files,logs)
logformatsdir = $(pkgdatadir)/logformats
dist_logformats_DATA = $(call data_files,logformats)

# bash completion (configure --with-bash-completion-dir).
if BASH_COMPLETION
bashcompletiondir = $(BASH_COMPLETION_DIR)
dist_bashcompletion_DATA = completion/evbench
else
EXTRA_DIST += completion/evbench
endif

# The build tree's program finds the source tree's data/ through this file beside
# it (see sess_datadir); it is never installed, so an installed copy cannot.
noinst_DATA = src/evbench-datadir
src/evbench-datadir: Makefile
	$(AM_V_GEN)(cd '$(srcdir)/data' && pwd) > $@
CLEANFILES += src/evbench-datadir

# session.c is compiled with the installed data folder (-DEVBENCH_PKGDATADIR), and
# make does not see a changed flag: this stamp holds the folder, is rewritten only
# when it differs (./configure --prefix=... after a build, make prefix=... install),
# and the object depends on it, so the installed program never looks in the old one.
src/cmd/libevcmd_a-session.$(OBJEXT): src/evbench-pkgdatadir.stamp
src/evbench-pkgdatadir.stamp: evbench-force
	@echo '$(pkgdatadir)' > $@.tmp; \
	if cmp -s $@.tmp $@; then rm -f $@.tmp; else mv $@.tmp $@; fi
.PHONY: evbench-force
evbench-force:
CLEANFILES += src/evbench-pkgdatadir.stamp

# The test runner leaves its log and summary in the build folder.
DISTCLEANFILES = tests/test-suite.log tests/summary.txt
