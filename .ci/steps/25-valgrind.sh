# The end-to-end scripts and the bad-input catalogue again with evbench under
# valgrind memcheck (no invalid reads, no definitely lost memory). The tmux-driven
# tests are skipped here (VALGRIND=1): their timing assumes a native binary.
set -e
cd "$CI_ROOT"
command -v valgrind > /dev/null || apt-get install -y -qq valgrind > /dev/null
export VALGRIND=1 EVBENCH_REAL="$CI_ROOT/src/evbench" EVBENCH="$CI_ROOT/tests/bin/valgrind-evbench"
rc=0
# builddir is the normal build (the e2e tests use its unit programs); only the shell
# tests run, so the normal run's log and summary are replaced, after being counted.
srcdir=$CI_ROOT builddir=$CI_ROOT sh tests/run-tests.sh > valgrind.log 2>&1 || rc=1
grep -E '^(FAIL|SKIP)' valgrind.log || true
tail -1 valgrind.log
sed 's/^/valgrind: /' tests/summary.txt >> "$CI_SUMMARIES"
exit $rc
