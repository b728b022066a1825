# evbench, one non-recursive Makefile. Each feature area lists its own files in a
# fragment under mk/, so adding a module never edits this file.
ACLOCAL_AMFLAGS = -I m4

AM_CPPFLAGS = -I$(srcdir)/src/core -I$(srcdir)/src/cmd -I$(srcdir)/src/ui \
	-DEVBENCH_SRCDATADIR='"$(abs_top_srcdir)/data"' \
	-DEVBENCH_PKGDATADIR='"$(pkgdatadir)"' -D_GNU_SOURCE
AM_CFLAGS = -std=gnu11 -pthread $(WARN_CFLAGS) $(SAN_CFLAGS)
AM_LDFLAGS = -pthread $(SAN_CFLAGS)

noinst_LIBRARIES = src/core/libevcore.a
src_core_libevcore_a_SOURCES =
bin_PROGRAMS = src/evbench
src_evbench_SOURCES =
src_evbench_CFLAGS = $(AM_CFLAGS) $(READLINE_CFLAGS) $(CURSES_CFLAGS)
src_evbench_LDADD = src/core/libevcore.a $(READLINE_LIBS) $(CURSES_LIBS) -lm

# Unit tests link only the core library (proving it has no UI dependency).
check_PROGRAMS =
UNIT_TESTS =
CORE_LDADD = src/core/libevcore.a -lm
EXTRA_PROGRAMS =
EXTRA_DIST = README.md COPYING scripts data tests/scripts tests/e2e tests/bin \
	tests/run-tests.sh tests/bad-input man/evbench.1 docs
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

dist_man_MANS = man/evbench.1

# The whole suite: unit programs (TAP), self-checking .evb scripts, shell end-to-end
# tests. The runner ends with the line "N passed, N failed".
check-local: $(check_PROGRAMS) $(bin_PROGRAMS)
	@srcdir='$(srcdir)' builddir='$(abs_builddir)' EVBENCH='$(abs_builddir)/src/evbench' \
	  $(SHELL) $(srcdir)/tests/run-tests.sh $(UNIT_TESTS)

# Shipped data (presets, cycles, courses) is installed under $(pkgdatadir).
install-data-local:
	$(MKDIR_P) '$(DESTDIR)$(pkgdatadir)'
	cp -R $(srcdir)/data/. '$(DESTDIR)$(pkgdatadir)/'
	chmod -R u+w '$(DESTDIR)$(pkgdatadir)'
uninstall-local:
	rm -rf '$(DESTDIR)$(pkgdatadir)'

# The test runner leaves its log and summary in the build folder.
DISTCLEANFILES = tests/test-suite.log tests/summary.txt
