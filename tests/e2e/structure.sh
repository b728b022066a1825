# Structure of the source tree: the layers include only downwards, and no
# source file grows past 1000 lines. Each rule is first shown to catch a planted
# violation in a scratch tree, then applied to the real src/.
. "$srcdir/tests/bin/testlib.sh"
cd "$TESTTMP" || exit 1

# UI libraries: the core does no terminal I/O (house rules).
ui_system='^(curses|ncurses|ncursesw/[^>]*|ncurses/[^>]*|term|termios|sys/ioctl|readline/[^>]*|editline/[^>]*|histedit)\.h$'

# bad_includes ROOT LAYER ALLOWED...: prints "FILE: #include X" for every include in
# ROOT/src/LAYER that is not a plain name of a file in one of ROOT/src/ALLOWED
# (a path such as "../ui/plot.h" is refused too), or that names a UI library.
bad_includes() {
	_root=$1 _layer=$2
	shift 2
	for _f in "$_root/src/$_layer"/*.c "$_root/src/$_layer"/*.h "$_root/src/$_layer"/*.def; do
		[ -e "$_f" ] || continue
		sed -n 's/^[[:space:]]*#[[:space:]]*include[[:space:]]*\(["<][^">]*[">]\).*/\1/p' "$_f" |
		while IFS= read -r _inc; do
			_name=${_inc#?}
			_name=${_name%?}
			case $_inc in
			\<*)
				if echo "$_name" | grep -Eq "$ui_system"; then
					echo "src/$_layer/${_f##*/}: #include $_inc"
				fi
				continue ;;
			esac
			_found=
			case $_name in
			*/*) ;;
			*) for _d in "$@"; do [ -f "$_root/src/$_d/$_name" ] && _found=1; done ;;
			esac
			[ -n "$_found" ] || echo "src/$_layer/${_f##*/}: #include $_inc"
		done
	done
}

# big_files ROOT MAX: prints "FILE LINES" for every source file under ROOT/src longer
# than MAX lines.
big_files() {
	find "$1/src" -type f \( -name '*.c' -o -name '*.h' -o -name '*.def' \) -exec wc -l {} + |
	    awk -v max="$2" -v root="$1/" '$2 != "total" && $1 > max {
		f = $2; sub("^" root, "", f); print f, $1 }'
}

# The rules catch what they are for, in a scratch tree.
mkdir -p fake/src/core fake/src/cmd fake/src/ui
printf 'int x;\n' > fake/src/core/ok.h
printf 'int y;\n' > fake/src/ui/plot.h
printf 'int z;\n' > fake/src/cmd/session.h
printf '#include <stdio.h>\n#include "ok.h"\n' > fake/src/core/good.c
same "$(bad_includes fake core core)" "" "include check: core headers and libc pass"
printf '#include "plot.h"\n' > fake/src/core/a.c
printf '#  include "session.h"\n' > fake/src/core/b.c
printf '#include "../ui/plot.h"\n' > fake/src/core/c.h
printf '#include <ncursesw/curses.h>\n#include <readline/readline.h>\n' > fake/src/core/d.c
got=$(bad_includes fake core core)
contains "$got" 'src/core/a.c: #include "plot.h"' "include check: a UI header in the core is caught"
contains "$got" 'src/core/b.c: #include "session.h"' "include check: a command-layer header is caught"
contains "$got" 'src/core/c.h: #include "../ui/plot.h"' "include check: a path up into src/ui is caught"
contains "$got" 'src/core/d.c: #include <ncursesw/curses.h>' "include check: curses in the core is caught"
contains "$got" 'src/core/d.c: #include <readline/readline.h>' "include check: readline in the core is caught"
printf '#include "session.h"\n#include "ok.h"\n' > fake/src/cmd/good.c
same "$(bad_includes fake cmd cmd core)" "" "include check: the command layer may include itself and the core"
printf '#include "plot.h"\n' > fake/src/cmd/e.c
contains "$(bad_includes fake cmd cmd core)" 'src/cmd/e.c: #include "plot.h"' \
    "include check: a UI header in the command layer is caught"
awk 'BEGIN { for (i = 0; i < 1001; i++) print "x" }' > fake/src/ui/long.c
awk 'BEGIN { for (i = 0; i < 1000; i++) print "x" }' > fake/src/ui/limit.c
same "$(big_files fake 1000)" "src/ui/long.c 1001" "size check: 1001 lines caught, 1000 allowed"

# The real tree.
[ -d "$srcdir/src/core" ] || { echo "no $srcdir/src/core"; exit 1; }
same "$(bad_includes "$srcdir" core core)" "" \
    "src/core includes nothing from src/cmd or src/ui, and no terminal library"
same "$(bad_includes "$srcdir" cmd cmd core)" "" \
    "src/cmd includes nothing from src/ui, and no terminal library"
# The build gives the command library no UI include path either (tests/unit/t-cmd-link
# shows it links without the UI).
grep -q '^src_cmd_libevcmd_a_CPPFLAGS = $(CMD_CPPFLAGS)$' "$srcdir/Makefile.am"
ok "libevcmd.a is compiled with the command layer's include path"
sed -n '/^CMD_CPPFLAGS =/,/[^\\]$/p;/^AM_CPPFLAGS =/,/[^\\]$/p' "$srcdir/Makefile.am" | grep -q 'src/ui'
[ $? -ne 0 ]; ok "neither AM_CPPFLAGS nor CMD_CPPFLAGS names src/ui"
same "$(big_files "$srcdir" 1000)" "" "no source file in src/ is over 1000 lines"
done_testing
