# clang with --enable-werror: the program, the unit programs and the fuzz replays
# build without a warning (a VPATH build, so the normal build stays as it is).
set -e
command -v clang > /dev/null || apt-get install -y -qq clang > /dev/null
dir=$(mktemp -d)
cd "$dir"
if "$CI_ROOT"/configure CC=clang --enable-werror > configure.log 2>&1 &&
    make -j2 > build.log 2>&1 && make -j2 check TESTS= > build-tests.log 2>&1; then
	echo "clang --enable-werror: clean ($(clang --version | head -1))"
	rc=0
else
	echo "clang --enable-werror FAILED:"
	tail -30 configure.log build.log build-tests.log 2> /dev/null
	rc=1
fi
cd /
rm -rf "$dir"
exit $rc
