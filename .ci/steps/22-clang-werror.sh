# clang with --enable-werror: the program, the unit programs and the fuzz replays
# build without a warning (in a separate clone, so the normal build stays as it is).
set -e
command -v clang > /dev/null || apt-get install -y -qq clang > /dev/null
dir=$(mktemp -d)
git clone -q "$CI_ROOT" "$dir/clang"
cd "$dir/clang"
rc=0
if EVBENCH_NO_INSTALL=1 scripts/bootstrap CC=clang --enable-werror > build.log 2>&1 &&
    make -j2 check TESTS= > build-tests.log 2>&1; then
	echo "clang --enable-werror: clean ($(clang --version | head -1))"
else
	echo "clang --enable-werror FAILED:"
	grep -E 'error|warning' build.log build-tests.log | head -40
	tail -20 build.log
	rc=1
fi
cd /
rm -rf "$dir"
exit $rc
