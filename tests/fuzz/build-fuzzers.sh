#!/bin/sh
# Builds every tests/fuzz/fuzz-*.c as a libFuzzer binary with clang (ASan+UBSan) into
# DIR (default build-fuzz/), compiling the core sources directly.
# Usage: tests/fuzz/build-fuzzers.sh [DIR]; then: DIR/fuzz-csv tests/fuzz/corpus/csv
set -e
top=$(cd "$(dirname "$0")/../.." && pwd)
out=${1:-$top/build-fuzz}
mkdir -p "$out"
command -v clang > /dev/null || { echo "clang is needed (apt-get install clang)" >&2; exit 77; }
flags="-g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -D_GNU_SOURCE -I$top/src/core"
core=$(ls "$top"/src/core/*.c)
# Compile the core once into objects without main.
objs=""
for f in $core; do
	o="$out/$(basename "$f" .c).o"
	clang $flags -fsanitize=fuzzer-no-link -c "$f" -o "$o" -DEVBENCH_SRCDATADIR='""' -DEVBENCH_PKGDATADIR='""'
	objs="$objs $o"
done
for t in "$top"/tests/fuzz/fuzz-*.c; do
	name=$(basename "$t" .c)
	clang $flags "$t" $objs -lm -lpthread -o "$out/$name"
	echo "built $out/$name"
done
