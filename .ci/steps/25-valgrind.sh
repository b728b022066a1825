# The end-to-end scripts and the bad-input catalogue again with evbench under
# valgrind memcheck (no invalid reads, no definitely lost memory). The tmux-driven
# tests are skipped here (VALGRIND=1): their timing assumes a native binary.
set -e
cd "$CI_ROOT"
command -v valgrind > /dev/null || apt-get install -y -qq valgrind > /dev/null
export VALGRIND=1 EVBENCH_REAL="$CI_ROOT/src/evbench" EVBENCH="$CI_ROOT/tests/bin/valgrind-evbench"
rc=0
# Only the scripts, the shell tests and the catalogue (make expands the TESTS given
# here); the normal run's logs and summary are replaced, after .ci/run has counted them.
make -j2 check TESTS='$(filter tests/scripts/% tests/e2e/% tests/bad-input/%,$(FOUND_TESTS))' \
    > valgrind.log 2>&1 || rc=1
grep -E '^(FAIL|ERROR|SKIP)' valgrind.log || true
tail -1 tests/summary.txt
sed 's/^/valgrind: /' tests/summary.txt >> "$CI_SUMMARIES"
exit $rc
