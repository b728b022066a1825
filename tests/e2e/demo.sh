# The demo study (scripts/demo.evb) with a file terminal: every expected PNG exists
# and is a valid PNG of the demo's size. Skipped (77) without gnuplot.
. "$srcdir/tests/bin/testlib.sh"
. "$srcdir/tests/bin/pngcheck.sh"
command -v gnuplot > /dev/null 2>&1 || { echo "# gnuplot not installed"; exit 77; }
# Under valgrind the demo's 200-discharge study takes minutes; plot.sh covers the paths.
[ -n "${VALGRIND:-}" ] && { echo "# skipped under valgrind"; exit 77; }
cd "$TESTTMP" || exit 1
unset DISPLAY WAYLAND_DISPLAY
out=$("$EVBENCH" -n -e "set plot.dir $TESTTMP/demo; set plot.size 640x400" "$srcdir/scripts/demo.evb" 2>&1); rc=$?
same "$rc" 0 "demo runs to the end"
# Every figure the demo writes (one per plot line of scripts/demo.evb).
for f in fullthrottle.png sweep.png energy.png lap.png speed-e_b-power-e_b.png tpm.png \
    profile.png dte.png keyon.png errcurve.png speed_mps-vs-time_s-trip.png; do
	png_ok "demo/$f" 640 400; ok "demo wrote $f, a 640x400 PNG (plot.size)"
	contains "$out" "wrote $TESTTMP/demo/$f" "demo announced $f"
done
same "$(ls demo | grep -c '\.tmp\.')" "0" "demo leaves no temporary files"
same "$(ls demo | wc -l | tr -d ' ')" "11" "demo writes eleven figures (lap.png of issue 19), no more"
done_testing
