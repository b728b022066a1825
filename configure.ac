# evbench: EV design and Distance-to-Empty workbench.
AC_PREREQ([2.69])
AC_INIT([evbench], [0.1.0], [], [evbench])
AC_CONFIG_AUX_DIR([build-aux])
AC_CONFIG_MACRO_DIR([m4])
AC_CONFIG_SRCDIR([src/core/params.c])
AC_CONFIG_HEADERS([config.h])
# -Wno-portability: the test list is found with GNU make's $(wildcard) (see Makefile.am).
AM_INIT_AUTOMAKE([foreign subdir-objects -Wall -Wno-portability no-dist-gzip dist-xz tar-ustar])
# make check runs automake's parallel harness with its TAP driver.
AC_REQUIRE_AUX_FILE([tap-driver.sh])
# The tests of make check found by glob (TEST_GLOBS in Makefile.am), expanded by GNU
# make when it runs, so a new test file needs no registration. It is substituted here
# because automake cannot parse a make function in TESTS.
AC_SUBST([GLOB_TESTS],
  ['$(patsubst $(srcdir)/%,%,$(wildcard $(addprefix $(srcdir)/,$(TEST_GLOBS))))'])
AM_SUBST_NOTMAKE([GLOB_TESTS])
AM_SILENT_RULES([yes])

AC_PROG_CC
AM_PROG_AR
AC_PROG_RANLIB
AC_PROG_SED
AC_PROG_AWK
PKG_PROG_PKG_CONFIG

AC_SEARCH_LIBS([sqrt], [m])
AC_SEARCH_LIBS([pthread_create], [pthread])

# ncurses: prefer the wide-character build.
PKG_CHECK_MODULES([CURSES], [ncursesw], [],
  [PKG_CHECK_MODULES([CURSES], [ncurses], [],
    [AC_MSG_ERROR([ncurses was not found. On Debian/Ubuntu install it with: apt-get install libncurses-dev])])])

# GNU readline.
PKG_CHECK_MODULES([READLINE], [readline], [],
  [AC_CHECK_LIB([readline], [readline], [READLINE_LIBS=-lreadline],
    [AC_MSG_ERROR([GNU readline was not found. On Debian/Ubuntu install it with: apt-get install libreadline-dev])])])
save_CPPFLAGS=$CPPFLAGS
CPPFLAGS="$CPPFLAGS $READLINE_CFLAGS"
AC_CHECK_HEADER([readline/readline.h], [],
  [AC_MSG_ERROR([readline/readline.h was not found. Install it with: apt-get install libreadline-dev])])
CPPFLAGS=$save_CPPFLAGS

AC_PATH_PROG([GNUPLOT], [gnuplot], [gnuplot])
AC_DEFINE_UNQUOTED([GNUPLOT_DEFAULT], ["$GNUPLOT"], [gnuplot found at configure time (a hint only)])

WARN_CFLAGS="-Wall -Wextra -Wformat=2 -Wshadow -Wstrict-prototypes -Wmissing-prototypes -Wwrite-strings -Wno-unused-parameter"
AC_ARG_ENABLE([werror],
  [AS_HELP_STRING([--enable-werror], [treat compiler warnings as errors])],
  [AS_IF([test "x$enableval" = xyes], [WARN_CFLAGS="$WARN_CFLAGS -Werror"])])
AC_SUBST([WARN_CFLAGS])

SAN_CFLAGS=
AC_ARG_ENABLE([sanitizers],
  [AS_HELP_STRING([--enable-sanitizers], [build with AddressSanitizer and UndefinedBehaviorSanitizer])],
  [AS_IF([test "x$enableval" = xyes],
    [SAN_CFLAGS="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"])])
AC_SUBST([SAN_CFLAGS])

AC_CONFIG_FILES([Makefile])
AC_OUTPUT
