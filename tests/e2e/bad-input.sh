# The bad-input catalogue (tests/bad-input/*.evb): each case must exit with its
# expected status, print its expected message on stderr, never die of a signal and
# never print NaN or Inf.
. "$srcdir/tests/bin/testlib.sh"
work="$TESTTMP/bad"
mkdir -p "$work"
cp -R "$srcdir"/tests/bad-input/. "$work"/
chmod -R u+w "$work"
cd "$work" || exit 1
for f in *.evb; do
	want_status=$(sed -n 's/^# expect-status: //p' "$f")
	want_err=$(sed -n 's/^# expect-stderr: //p' "$f")
	"$EVBENCH" -n -q "$f" > out.txt 2> err.txt
	rc=$?
	name=${f%.evb}
	[ $rc -lt 128 ]; ok "$name: no signal (exit $rc)"
	same "$rc" "$want_status" "$name: exit status"
	if [ -n "$want_err" ]; then contains "$(cat err.txt)" "$want_err" "$name: message"; fi
	if [ $rc -ne 0 ]; then grep -qE '^[^ :]+:[0-9]+: ' err.txt; ok "$name: message starts with FILE:LINE:"; fi
	! grep -qiwE 'nan|-?inf' out.txt; ok "$name: no NaN or Inf in the output"
done
# An error in the middle keeps what was done before it.
grep -q '^set mass 400 kg$' kept-vehicle.evb; ok "a file written before the error is intact"
done_testing
