# Fuzz each target with libFuzzer for a bounded time (30 s each, FUZZ_SECONDS),
# starting from its corpus.
# A crash fails CI; its input is printed so it can become a regression test.
set -e
cd "$CI_ROOT"
command -v clang > /dev/null || apt-get install -y -qq clang > /dev/null
dir=$(mktemp -d)
tests/fuzz/build-fuzzers.sh "$dir" > "$dir/build.log" 2>&1 || { cat "$dir/build.log"; exit 1; }
secs=${FUZZ_SECONDS:-30}
rc=0
for f in "$dir"/fuzz-*; do
	[ -x "$f" ] || continue
	name=${f##*/fuzz-}
	corpus="$dir/corpus-$name"
	mkdir -p "$corpus"
	cp tests/fuzz/corpus/"$name"/* "$corpus"/ 2> /dev/null || true
	if "$f" -max_total_time="$secs" -max_len=4096 -timeout=10 -rss_limit_mb=2048 \
	    -artifact_prefix="$dir/crash-$name-" "$corpus" > "$dir/$name.log" 2>&1; then
		echo "fuzz $name: $(grep -o 'stat::number_of_executed_units: [0-9]*' "$dir/$name.log" || tail -1 "$dir/$name.log")"
	else
		echo "fuzz $name FAILED:"; tail -30 "$dir/$name.log"
		for c in "$dir"/crash-"$name"-*; do [ -e "$c" ] && { echo "input:"; od -c "$c" | head; }; done
		rc=1
	fi
done
rm -rf "$dir"
exit $rc
