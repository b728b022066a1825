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
# The REPL needs GNU readline (7 or later) itself: the callback interface with its
# signal clean-up, line replacement and resizing, history truncation. libedit's
# readline emulation lacks some of these; refuse it here rather than fail at link time.
save_LIBS=$LIBS
LIBS="$READLINE_LIBS $LIBS"
AC_CACHE_CHECK([whether readline is GNU readline with what the REPL uses],
  [evbench_cv_gnu_readline],
  [AC_LINK_IFELSE([AC_LANG_PROGRAM([[#include <stdio.h>
#include <readline/readline.h>
#include <readline/history.h>]], [[
#ifndef RL_READLINE_VERSION
#error not GNU readline
#endif
#if RL_READLINE_VERSION < 0x0700
#error GNU readline older than 7.0
#endif
rl_catch_sigwinch = 0;
rl_completion_suppress_append = 1;
rl_attempted_completion_over = 1;
rl_callback_sigcleanup();
rl_free_line_state();
rl_replace_line("", 0);
rl_resize_terminal();
(void)rl_completion_matches("", NULL);
(void)history_truncate_file("", 1);]])],
    [evbench_cv_gnu_readline=yes], [evbench_cv_gnu_readline=no])])
LIBS=$save_LIBS
AS_IF([test "x$evbench_cv_gnu_readline" != xyes],
  [AC_MSG_ERROR([the readline found ($READLINE_LIBS) is not GNU readline 7 or later, or lacks what the REPL uses (rl_callback_sigcleanup, rl_replace_line, rl_resize_terminal, history_truncate_file; libedit's readline emulation lacks some of them). Install GNU readline: apt-get install libreadline-dev])])
CPPFLAGS=$save_CPPFLAGS

# The bash completion file goes to bash-completion's completions folder: the one its
# pkg-config file names (taken relative to our prefix, so a --prefix install or
# make distcheck stays inside it), else DATADIR/bash-completion/completions.
AC_ARG_WITH([bash-completion-dir],
  [AS_HELP_STRING([--with-bash-completion-dir=DIR],
    [install the bash completion file in DIR (default: from pkg-config bash-completion, else DATADIR/bash-completion/completions; no: do not install it)])],
  [], [with_bash_completion_dir=yes])
AS_CASE([$with_bash_completion_dir],
  [yes], [BASH_COMPLETION_DIR=`$PKG_CONFIG --define-variable=prefix='${prefix}' --variable=completionsdir bash-completion 2>/dev/null`
          AS_IF([test -z "$BASH_COMPLETION_DIR"],
            [BASH_COMPLETION_DIR='${datadir}/bash-completion/completions'])],
  [no], [BASH_COMPLETION_DIR=],
  [BASH_COMPLETION_DIR=$with_bash_completion_dir])
AC_SUBST([BASH_COMPLETION_DIR])
AM_CONDITIONAL([BASH_COMPLETION], [test -n "$BASH_COMPLETION_DIR"])

AC_PATH_PROG([GNUPLOT], [gnuplot], [gnuplot])
AC_DEFINE_UNQUOTED([GNUPLOT_DEFAULT], ["$GNUPLOT"], [gnuplot found at configure time (a hint only)])

WARN_CFLAGS="-Wall -Wextra -Wformat=2 -Wshadow -Wstrict-prototypes -Wmissing-prototypes -Wwrite-strings -Wno-unused-parameter"
AC_ARG_ENABLE([werror],
  [AS_HELP_STRING([--enable-werror], [treat compiler warnings as errors])],
  [AS_IF([test "x$enableval" = xyes], [WARN_CFLAGS="$WARN_CFLAGS -Werror"])])
AC_SUBST([WARN_CFLAGS])

# Reproducible builds: no build folder in the program, not even in its debug
# information (the paths are mapped to "." where the compiler can).
PREFIX_MAP_CFLAGS=
save_CFLAGS=$CFLAGS
CFLAGS="$CFLAGS -ffile-prefix-map=/nonexistent=."
AC_MSG_CHECKING([whether $CC accepts -ffile-prefix-map])
AC_COMPILE_IFELSE([AC_LANG_PROGRAM([], [])],
  [AC_MSG_RESULT([yes])
   PREFIX_MAP_CFLAGS='-ffile-prefix-map=$(abs_top_builddir)=. -ffile-prefix-map=$(abs_top_srcdir)=.'],
  [AC_MSG_RESULT([no])])
CFLAGS=$save_CFLAGS
AC_SUBST([PREFIX_MAP_CFLAGS])

SAN_CFLAGS=
AC_ARG_ENABLE([sanitizers],
  [AS_HELP_STRING([--enable-sanitizers], [build with AddressSanitizer and UndefinedBehaviorSanitizer])],
  [AS_IF([test "x$enableval" = xyes],
    [SAN_CFLAGS="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"])])
AC_SUBST([SAN_CFLAGS])

# gcov line coverage (CI's coverage step); unoptimised so lines map to code.
AC_ARG_ENABLE([coverage],
  [AS_HELP_STRING([--enable-coverage], [build with gcov instrumentation (--coverage -O0)])],
  [AS_IF([test "x$enableval" = xyes], [SAN_CFLAGS="$SAN_CFLAGS --coverage -O0"
     # the .gcda files must keep their absolute paths: no prefix map here
     PREFIX_MAP_CFLAGS=])])

AC_CONFIG_FILES([Makefile])
AC_OUTPUT
