# The live view's p key through the plot settings: with plot.terminal png it writes
# the dte figure of the discharge on show to plot.dir/dash-RUN.png and says so in the
# view; on the text terminal (no display) the figure is shown in the view until a key,
# and no file appears. Nothing reaches the screen from outside curses. Driven through
# tmux; skipped (77) without tmux or gnuplot, or under valgrind.
. "$srcdir/tests/bin/testlib.sh"
. "$srcdir/tests/bin/pngcheck.sh"
command -v tmux > /dev/null || { echo "# tmux missing"; exit 77; }
command -v gnuplot > /dev/null || { echo "# gnuplot missing"; exit 77; }
[ -n "${VALGRIND:-}" ] && { echo "# not under valgrind"; exit 77; }
cd "$TESTTMP" || exit 1
mkdir -p dashplot && cd dashplot || exit 1
TMUX_SESSION=dp
. "$srcdir/tests/bin/tmuxlib.sh"
T new-session -d -s dp -x 80 -y 24 "env -u DISPLAY -u WAYLAND_DISPLAY TERM=xterm HOME=$HOME EVBENCH_HISTFILE=/dev/null EVBENCH_DATADIR=$EVBENCH_DATADIR $EVBENCH -n -q"
wait_for "evbench>" || { echo "# no prompt"; screen; }
T send-keys -t dp "set plot.terminal png; set plot.dir $TESTTMP/dashplots; set plot.size 640x400" Enter
T send-keys -t dp 'vehicle use sedan-ev; set dte.train_n 20; dte live seed=5 speed=100' Enter
wait_for "evbench live DTE" 300; ok "the dashboard appears"
T send-keys -t dp ' '
wait_for "[paused]" 20
T send-keys -t dp 'p'
wait_for "plot dte: wrote $TESTTMP/dashplots/dash-dte.png" 100; ok "p says where the figure went (plot.terminal png, plot.dir)"
png_ok "$TESTTMP/dashplots/dash-dte.png" 640 400; ok "p wrote plot.dir/dash-dte.png"
! screen | grep -q "^wrote "; ok "nothing printed over the dashboard"
T send-keys -t dp 'q'
wait_for "evbench>" 50; ok "q returns to the prompt"
# The text terminal: the figure inside the view.
T send-keys -t dp "set plot.terminal auto" Enter
T send-keys -t dp 'dte live seed=5 speed=100' Enter
wait_for "evbench live DTE" 300
T send-keys -t dp ' '
wait_for "[paused]" 20
T send-keys -t dp 'p'
wait_for "any key closes it" 100; ok "p on the text terminal: the plot in the view"
s=$(screen)
contains "$s" "distance to empty (km)" "the text plot's axis in words"
contains "$s" "Distance to empty" "the text plot's title"
contains "$s" "plot dte: text (plot.terminal auto, no display)" "says it is a text plot, and why"
[ ! -e dash-dte.png ]; ok "no file written into the current folder"
T send-keys -t dp 'x'
wait_for "true DTE" 20; ok "any key closes the text plot"
! screen | grep -q "any key closes it"; ok "the view is back"
T send-keys -t dp 'q'
wait_for "evbench>" 50
# A Part I view: p plots the run it shows (no dte_true needed).
T send-keys -t dp 'vehicle use ttzero2011; course use tt-mountain; run constspeed 100 km/h live' Enter
wait_for "evbench live run" 100
T send-keys -t dp ' ' 'p'
wait_for "any key closes it" 100; ok "p in a Part I view plots the run"
s=$(screen)
contains "$s" "speed (km/h)" "Part I plot: speed in words"
contains "$s" "battery energy used (kWh)" "Part I plot: the energy used"
case "$s" in *dte_true*) false ;; *) true ;; esac; ok "Part I plot: no complaint about dte_true"
T send-keys -t dp 'q'
wait_for "evbench>" 50
T send-keys -t dp 'run fullthrottle live' Enter
wait_for "evbench live run" 100
T send-keys -t dp ' ' 'p'
wait_for "any key closes it" 100
contains "$(screen)" "Power vs speed" "p in the full-throttle view: its recipe"
T send-keys -t dp 'q' 'quit' Enter
wait_gone
T kill-server 2> /dev/null
# Without gnuplot the reason is longer than the 80-column status line: it wraps
# onto the line above instead of losing its end ("or set EVBENCH_GNUPLOT)").
T new-session -d -s dp -x 80 -y 24 "env -u DISPLAY -u WAYLAND_DISPLAY -u EVBENCH_GNUPLOT PATH=/nonexistent TERM=xterm HOME=$HOME EVBENCH_HISTFILE=/dev/null EVBENCH_DATADIR=$EVBENCH_DATADIR $EVBENCH -n -q -e 'run fullthrottle live'"
wait_for "evbench live run" 100
T send-keys -t dp ' ' 'p'
wait_for "gnuplot not found" 50; ok "p without gnuplot says so"
screen | grep -q '^EVBENCH_GNUPLOT)'; ok "the whole reason is shown, wrapped at a blank"
T send-keys -t dp 'q'
wait_gone
T kill-server 2> /dev/null
done_testing
