# Line coverage: the suite on a gcov build (--enable-coverage) in a separate clone,
# then the share of the lines of src/ that it ran, per file in coverage.log and as
# one figure on the last line.
set -e
dir=$(mktemp -d)
git clone -q "$CI_ROOT" "$dir/cov"
cd "$dir/cov"
command -v gcov > /dev/null || apt-get install -y -qq gcc > /dev/null
EVBENCH_NO_INSTALL=1 scripts/bootstrap --enable-coverage > build.log 2>&1 || { tail -30 build.log; exit 1; }
rc=0
make -j2 check > check.log 2>&1 || { grep -E '^(FAIL|ERROR)' check.log; rc=1; }
tail -1 tests/summary.txt
sed 's/^/coverage: /' tests/summary.txt >> "$CI_SUMMARIES"
# gcov -n prints "File 'F'" then "Lines executed:P% of N" for each source; a header
# seen from several objects counts once (the best of them).
find src -name '*.gcda' | while read -r g; do
	(cd "$(dirname "$g")" && gcov -n "$(basename "$g")" 2> /dev/null)
done | awk -F"'" '/^File / { f = $2; next }
	f ~ /(^|\/)src\// && /^Lines executed:/ {
		split($0, a, /[:% ]+/); p = a[3]; n = a[5]; hit = p * n / 100
		if (!(f in total) || hit > done[f]) { total[f] = n; done[f] = hit }
		f = "" }
	END {
		for (f in total) { T += total[f]; D += done[f]
			printf "%6.1f%% of %5d lines  %s\n", 100 * done[f] / total[f], total[f], f > "/dev/stderr" }
		printf "line coverage of src/: %.1f%% (%d of %d lines)\n", T ? 100 * D / T : 0, D + 0.5, T }' \
	2> "$CI_ROOT/coverage.log"
cd /
rm -rf "$dir"
exit $rc
