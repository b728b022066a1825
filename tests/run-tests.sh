#!/bin/sh
# The evbench test runner. Runs the unit programs given as arguments (TAP), every
# self-checking script tests/scripts/*.evb, and every shell test tests/e2e/*.sh and
# tests/security/*.sh (issue 12: attacks that must fail).
# Counts TAP assertions and whole tests; ends with the line "N passed, N failed".
# Exit status 77 from a test means skipped (a tool it needs is missing).
# Environment: srcdir, builddir, EVBENCH (the program under test).
srcdir=$(cd "${srcdir:-.}" && pwd)
mkdir -p "${builddir:-.}"
builddir=$(cd "${builddir:-.}" && pwd)
EVBENCH=${EVBENCH:-$builddir/src/evbench}
export srcdir builddir EVBENCH
export LC_ALL=C TERM=dumb EVBENCH_HISTFILE=/dev/null EVBENCH_DATADIR="$srcdir/data"
tmp=$(mktemp -d "${TMPDIR:-/tmp}/evbench-tests.XXXXXX")
export HOME="$tmp/home" XDG_CONFIG_HOME="$tmp/config" XDG_STATE_HOME="$tmp/state"
mkdir -p "$HOME"
export TESTTMP="$tmp"
passed=0 failed=0 skipped=0
log=$builddir/tests/test-suite.log
mkdir -p "$builddir/tests"
: > "$log"

run_one() { # name, command...
	name=$1; shift
	out="$tmp/.runner-capture.txt"  # not a name a test would use in $TESTTMP
	"$@" > "$out" 2>&1
	rc=$?
	np=$(grep -c '^ok ' "$out")
	nf=$(grep -c '^not ok ' "$out")
	if [ "$rc" -eq 77 ]; then
		skipped=$((skipped + 1))
		echo "SKIP: $name"
	elif [ "$rc" -ne 0 ] || [ "$nf" -gt 0 ]; then
		[ "$nf" -eq 0 ] && nf=1
		failed=$((failed + nf)); passed=$((passed + np))
		echo "FAIL: $name (exit $rc)"
		sed 's/^/    /' "$out" | grep -v '^    ok ' | tail -40
	else
		[ "$np" -eq 0 ] && np=1
		passed=$((passed + np))
		echo "PASS: $name ($np)"
	fi
	{ echo "== $name (exit $rc)"; cat "$out"; } >> "$log"
}

for t in "$@"; do
	run_one "$t" "$builddir/$t"
done
for t in "$srcdir"/tests/scripts/*.evb; do
	[ -e "$t" ] || continue
	run_one "scripts/$(basename "$t")" "$EVBENCH" -n -q "$t"
done
for t in "$srcdir"/tests/e2e/*.sh; do
	[ -e "$t" ] || continue
	run_one "e2e/$(basename "$t")" sh "$t"
done
for t in "$srcdir"/tests/security/*.sh; do
	[ -e "$t" ] || continue
	run_one "security/$(basename "$t")" sh "$t"
done
rm -rf "$tmp"
echo "$passed passed, $failed failed, $skipped skipped" > "$builddir/tests/summary.txt"
echo "$passed passed, $failed failed, $skipped skipped"
[ "$failed" -eq 0 ]
