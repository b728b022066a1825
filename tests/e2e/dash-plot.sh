# The dashboard's p key through the plot module: without a display it writes the dte
# figure of the discharge on show to plot.dir/dash-RUN.png, and nothing reaches the
# screen. Driven through tmux; skipped (77) without tmux or gnuplot, or under valgrind.
. "$srcdir/tests/bin/testlib.sh"
. "$srcdir/tests/bin/pngcheck.sh"
command -v tmux > /dev/null || { echo "# tmux missing"; exit 77; }
command -v gnuplot > /dev/null || { echo "# gnuplot missing"; exit 77; }
[ -n "${VALGRIND:-}" ] && { echo "# not under valgrind"; exit 77; }
cd "$TESTTMP" || exit 1
TMUX_SESSION=dp
. "$srcdir/tests/bin/tmuxlib.sh"
T new-session -d -s dp -x 80 -y 24 "env -u DISPLAY -u WAYLAND_DISPLAY TERM=xterm HOME=$HOME EVBENCH_HISTFILE=/dev/null EVBENCH_DATADIR=$EVBENCH_DATADIR $EVBENCH -n -q"
wait_for "evbench>" || { echo "# no prompt"; screen; }
T send-keys -t dp "set plot.dir $TESTTMP/dashplots; set plot.size 640x400" Enter
T send-keys -t dp 'vehicle use sedan-ev; set dte.train_n 20; dte live seed=5 speed=100' Enter
wait_for "evbench live DTE" 300; ok "the dashboard appears"
T send-keys -t dp ' '
wait_for "[paused]" 20
T send-keys -t dp 'p'
wait_for "sent the series to gnuplot" 100; ok "p reports the plot as sent"
# gnuplot writes the file after the message: wait for a whole PNG
wait_until 'png_ok "$TESTTMP/dashplots/dash-dte.png" 640 400' 50; ok "p wrote plot.dir/dash-dte.png"
! screen | grep -q "wrote "; ok "nothing printed over the dashboard"
T send-keys -t dp 'q'
wait_for "evbench>" 50; ok "q returns to the prompt"
T kill-server 2> /dev/null
done_testing
