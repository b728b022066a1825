# The demo study (scripts/demo.evb) with a file terminal: every expected PNG exists
# and is a valid PNG of the demo's size. Skipped (77) without gnuplot.
. "$srcdir/tests/bin/testlib.sh"
. "$srcdir/tests/bin/pngcheck.sh"
command -v gnuplot > /dev/null 2>&1 || { echo "# gnuplot not installed"; exit 77; }
cd "$TESTTMP" || exit 1
unset DISPLAY WAYLAND_DISPLAY
out=$("$EVBENCH" -n -e "set plot.dir $TESTTMP/demo" "$srcdir/scripts/demo.evb" 2>&1); rc=$?
same "$rc" 0 "demo runs to the end"
# One line per figure the demo writes; add a block's files when it is enabled.
for f in speed_mps-vs-time_s-trip.png; do
	png_ok "demo/$f" 800 500; ok "demo wrote $f, an 800x500 PNG"
	contains "$out" "wrote $TESTTMP/demo/$f" "demo announced $f"
done
same "$(ls demo | grep -c '\.tmp\.')" "0" "demo leaves no temporary files"
done_testing
