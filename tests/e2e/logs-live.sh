# dte live log=FILE: the live DTE dashboard replays a logged trip (the shipped
# LeafSpy drive): its true DTE starts at the trip's 143.3 km, the segment is "-"
# (a log has none), and q returns to the prompt with the replay kept as a run.
. "$srcdir/tests/bin/testlib.sh"
command -v tmux > /dev/null || { echo "# tmux missing"; exit 77; }
[ -n "${VALGRIND:-}" ] && { echo "# not under valgrind"; exit 77; }
cd "$TESTTMP" || exit 1
TMUX_SESSION=logslive
. "$srcdir/tests/bin/tmuxlib.sh"
T new-session -d -s logslive -x 100 -y 30 "env TERM=xterm HOME=$HOME EVBENCH_HISTFILE=/dev/null EVBENCH_DATADIR=$EVBENCH_DATADIR $EVBENCH -n -q"
wait_for "evbench>" || { echo "# no prompt"; screen; }
T send-keys -t logslive 'vehicle use sedan-ev; set dte.train_n 20; dte live log=logs/leafspy_2025-06-29_2109.csv speed=1' Enter
wait_for "evbench live DTE" 300; ok "the dashboard replays the log"
T send-keys -t logslive ' '
wait_for "[paused]" 20; ok "space pauses"
true_dte=$(screen | sed -n 's/.*true DTE *\([0-9.]*\) km.*/\1/p' | head -1)
near "$true_dte" 143.3 1 "true DTE near the start is the trip's 143.3 km ($true_dte)"
screen | grep -q "^ mode  -  *- "; ok "no Markov mode or segment for a log"
T send-keys -t logslive 'q'
wait_for "evbench>" 30; ok "q returns to the prompt"
T send-keys -t logslive 'result log_energy_kWh' Enter
wait_for "20.07" 30; ok "the replay is kept as a run (log_energy_kWh 20.07)"
T send-keys -t logslive 'quit' Enter
wait_gone
T kill-server 2> /dev/null
out=$(evb -e 'dte live log=logs/leafspy_2025-06-29_2109.csv' 2>&1 < /dev/null)
contains "$out" "the live view needs a terminal" "dte live log= refuses without a terminal"
done_testing
