# The whole suite again under AddressSanitizer + UndefinedBehaviorSanitizer, in a
# separate clone so the normal build stays as it is.
set -e
dir=$(mktemp -d)
git clone -q "$CI_ROOT" "$dir/san"
cd "$dir/san"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
EVBENCH_NO_INSTALL=1 scripts/bootstrap --enable-sanitizers > build.log 2>&1 || { tail -30 build.log; exit 1; }
rc=0
make -j2 check || rc=1
sed 's/^/sanitizers: /' tests/summary.txt >> "$CI_SUMMARIES"
rm -rf "$dir"
exit $rc
