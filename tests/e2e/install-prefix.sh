# The program looks for its shipped data where it is installed. session.c is compiled
# with that folder (-DEVBENCH_PKGDATADIR) and make does not see a changed flag, so its
# object depends on a stamp holding the folder: ./configure --prefix=... (or
# make prefix=... install) after a build recompiles it instead of installing a
# program that looks in the first prefix's folder.
. "$srcdir/tests/bin/testlib.sh"
bdir=$(cd "$(dirname "$EVBENCH")/.." && pwd)
stamp=$bdir/src/evbench-pkgdatadir.stamp
if [ -f "$stamp" ] && [ -f "$bdir/Makefile" ]; then
	dir=$(cat "$stamp")
	case $dir in /*/evbench) true ;; *) false ;; esac
	ok "the stamp holds an absolute data folder ($dir)"
	grep -aqF "$dir" "$EVBENCH"; ok "the program was compiled with the stamp's folder"
	grep -q '^src/cmd/libevcmd_a-session\.$(OBJEXT): src/evbench-pkgdatadir\.stamp' "$bdir/Makefile"
	ok "session's object depends on the stamp"
	sed -n '/^am_src_cmd_libevcmd_a_OBJECTS =/,/[^\\]$/p' "$bdir/Makefile" |
	    grep -q 'src/cmd/libevcmd_a-session\.$(OBJEXT)'
	ok "that object is the one automake builds session.c into"
else
	skip "data folder stamp" "no build tree beside $EVBENCH"
fi
done_testing
