# The layers' rule, checked on the sources: the core and the command layer never
# include a front-end (src/ui) header. (tests/unit/t-cmd-link and t-core-link check
# that the libraries also link without the UI.)
. "$srcdir/tests/bin/testlib.sh"
cd "$srcdir" || exit 1
ls src/ui/*.h > /dev/null 2>&1; ok "src/ui has headers to look for"
for layer in src/core src/cmd; do
	bad=""
	for h in src/ui/*.h; do
		name=$(basename "$h")
		found=$(grep -l "^[[:space:]]*#[[:space:]]*include[[:space:]]*[\"<]\(\.\./ui/\|ui/\)\{0,1\}$name[\">]" \
		    "$layer"/*.c "$layer"/*.h 2> /dev/null)
		[ -n "$found" ] && bad="$bad $found($name)"
	done
	same "$bad" "" "no file in $layer includes a UI header"
done
# The build gives the command library no UI include path either.
grep -q '^src_cmd_libevcmd_a_CPPFLAGS = $(CMD_CPPFLAGS)$' Makefile.am; ok "libevcmd.a is built with the command layer's include path"
sed -n '/^CMD_CPPFLAGS =/,/[^\\]$/p;/^AM_CPPFLAGS =/,/[^\\]$/p' Makefile.am | grep -q 'src/ui'; [ $? -ne 0 ]; ok "neither AM_CPPFLAGS nor CMD_CPPFLAGS names src/ui"
done_testing
