# Helpers for the shell end-to-end tests (sourced; POSIX sh). Each check prints a TAP
# line; the runner counts them. $EVBENCH is the program, $TESTTMP a scratch folder.
n=0
fails=0
ok() { # description (status of the previous command)
	_rc=$?
	n=$((n + 1))
	if [ $_rc -eq 0 ]; then echo "ok $n - $1"; else echo "not ok $n - $1"; fails=$((fails + 1)); fi
}
# same GOT WANT DESCRIPTION
same() {
	n=$((n + 1))
	if [ "$1" = "$2" ]; then echo "ok $n - $3"; else
		echo "not ok $n - $3"; echo "#   got:  $1" | head -20; echo "#   want: $2" | head -20
		fails=$((fails + 1)); fi
}
# contains HAYSTACK NEEDLE DESCRIPTION
contains() {
	n=$((n + 1))
	case "$1" in *"$2"*) echo "ok $n - $3" ;; *)
		echo "not ok $n - $3"; echo "#   wanted: $2"; echo "$1" | head -20 | sed 's/^/#   got: /'
		fails=$((fails + 1)) ;; esac
}
# near GOT WANT TOL DESCRIPTION (numbers, by awk)
near() {
	n=$((n + 1))
	if awk -v g="$1" -v w="$2" -v t="$3" 'BEGIN { d = g - w; if (d < 0) d = -d; exit !(g != "" && d <= t) }'; then
		echo "ok $n - $4"; else echo "not ok $n - $4"; echo "#   got $1, want $2 +- $3"; fails=$((fails + 1)); fi
}
# skip DESCRIPTION REASON: a check that cannot run here reports SKIP, never a pass
skip() {
	n=$((n + 1))
	echo "ok $n - $1 # SKIP $2"
}
evb() { "$EVBENCH" -n -q "$@"; }
# shared_root FILE: prints the first shared-data folder holding FILE, looked for in
# $EVBENCH_SHARED, then beside the source ($srcdir/../shared, $srcdir/../../shared);
# prints nothing (status 1) when none does, and the caller skips.
shared_root() {
	for _d in "${EVBENCH_SHARED:-}" "$srcdir/../shared" "$srcdir/../../shared"; do
		if [ -n "$_d" ] && [ -r "$_d/$1" ]; then echo "$_d"; return 0; fi
	done
	return 1
}
done_testing() { echo "1..$n"; [ $fails -eq 0 ]; }
