# The bad-input catalogue (tests/bad-input/*.evb): each case must exit with its
# expected status, print its expected message on stderr (and stdout lines if given),
# never die of a signal, never hang (a per-case timeout) and never print NaN or Inf.
. "$srcdir/tests/bin/testlib.sh"
work="$TESTTMP/bad"
mkdir -p "$work"
cp -R "$srcdir"/tests/bad-input/. "$work"/
chmod -R u+w "$work"
cd "$work" || exit 1
# A sparse 300 MB file: the loaders must refuse it by its size, without reading it.
dd if=/dev/null of=huge.csv bs=1 seek=314572800 2> /dev/null
limit=20
[ -n "${VALGRIND:-}" ] && limit=300
for f in *.evb; do
	want_status=$(sed -n 's/^# expect-status: //p' "$f")
	want_err=$(sed -n 's/^# expect-stderr: //p' "$f")
	opts=$(sed -n 's/^# options: //p' "$f")
	envs=$(sed -n 's/^# env: //p' "$f")
	[ -n "$opts" ] || opts="-n -q"
	name=${f%.evb}
	# shellcheck disable=SC2086
	env $envs timeout $limit "$EVBENCH" $opts "$f" > out.txt 2> err.txt
	rc=$?
	[ $rc -ne 124 ]; ok "$name: finishes within $limit s"
	[ $rc -lt 128 ]; ok "$name: no signal (exit $rc)"
	same "$rc" "$want_status" "$name: exit status"
	if [ -n "$want_err" ]; then contains "$(cat err.txt)" "$want_err" "$name: message"; fi
	sed -n 's/^# expect-stdout: //p' "$f" | while IFS= read -r line; do
		grep -qF -- "$line" out.txt || echo "$name: $line"
	done > missing.txt
	[ ! -s missing.txt ]; ok "$name: expected output$(sed 's/^.*: / missing: /' missing.txt | head -1)"
	if [ $rc -ne 0 ]; then grep -qE '^[^ :]+:[0-9]+: ' err.txt; ok "$name: message starts with FILE:LINE:"; fi
	! grep -qiwE 'nan|-?inf' out.txt; ok "$name: no NaN or Inf in the output"
done
# An error in the middle keeps what was done before it.
grep -q '^set mass 400 kg$' kept-vehicle.evb; ok "a file written before the error is intact"
head -1 kept.model | grep -q '^evbench-markov 1$' && "$EVBENCH" -n -q -e 'markov load kept.model' \
    -e 'generate 30 s' > /dev/null; ok "a Markov model saved before the error is intact and loads"
ls ./*.tmp.* > /dev/null 2>&1; [ $? -ne 0 ]; ok "no temporary files left behind"
done_testing
