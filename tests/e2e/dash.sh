# The live DTE dashboard driven through tmux: it appears, pauses, steps, shows every
# estimator, survives a resize and a too-small terminal, and q returns to the prompt
# with the run kept.
. "$srcdir/tests/bin/testlib.sh"
command -v tmux > /dev/null || { echo "# tmux missing"; exit 77; }
[ -n "${VALGRIND:-}" ] && { echo "# not under valgrind"; exit 77; }
cd "$TESTTMP" || exit 1
TMUX_SESSION=dash
. "$srcdir/tests/bin/tmuxlib.sh"
field() { screen | sed -n "s/^ $1 *\([-0-9.]*\).*/\1/p" | head -1; }
T new-session -d -s dash -x 80 -y 24 "env TERM=xterm HOME=$HOME EVBENCH_HISTFILE=/dev/null EVBENCH_DATADIR=$EVBENCH_DATADIR $EVBENCH -n -q"
wait_for "evbench>" || { echo "# no prompt"; screen; }
T send-keys -t dash 'vehicle use sedan-ev; set dte.train_n 20; dte live seed=5 speed=100' Enter
wait_for "evbench live DTE" 300; ok "the dashboard appears"
for e in "true DTE" "1 km" "running" "long-term" "blended" "regression"; do
	screen | grep -qF "$e"; ok "shows $e"
done
screen | grep -q "DTE (km) versus distance"; ok "shows the strip chart"
# At 80 columns the adaptive row still ends in its confidence (it was cut off).
screen | grep -qE '6 adaptive +[0-9.]+ +[-+][0-9.]+ +[0-9]+%$'; ok "80 columns: the adaptive regression's confidence fits on its row"
screen | grep -qE 'estimator +DTE km +err km conf$'; ok "the header names the units and the confidence column"
T send-keys -t dash ' '
wait_for "[paused]" 20; ok "space pauses"
d1=$(field distance); sleep 0.5; d2=$(field distance)
same "$d1" "$d2" "paused: the distance does not move"
T send-keys -t dash 'N'
wait_until '[ "$(field distance)" != "$d2" ]' 20
d3=$(field distance)
awk -v a="$d2" -v b="$d3" 'BEGIN { exit !(b - a >= 0.99 && b - a < 1.5) }'; ok "N steps one kilometre ($d2 -> $d3)"
T send-keys -t dash 'n'
wait_until '[ "$(field distance)" != "$d3" ]' 20
d4=$(field distance)
awk -v a="$d3" -v b="$d4" 'BEGIN { exit !(b > a && b - a < 0.15) }'; ok "n steps one sample ($d3 -> $d4)"
T send-keys -t dash '+'
wait_for "x200" 20; ok "+ doubles the time scale"
T send-keys -t dash '?'
wait_for "back to the prompt" 20; ok "? shows the key help"
T send-keys -t dash '?'
T resize-window -t dash -x 100 -y 30
# redrawn for the new size: a line wider than the old 80 columns
wait_until 'screen | grep -q "^.\{81\}"' 20
screen | grep -qF "evbench live DTE"; ok "survives a resize to 100x30"
T resize-window -t dash -x 40 -y 15
wait_for "terminal too small" 20; ok "says when the terminal is too small"
screen | grep -qF "the dashboard needs 80x24"; ok "and what it needs, on a line of its own (not cut at 40 columns)"
T resize-window -t dash -x 80 -y 24
wait_for "true DTE" 20; ok "redraws when large enough again"
T send-keys -t dash 'q'
wait_for "evbench>" 30; ok "q returns to the prompt"
T send-keys -t dash 'result distance_km' Enter
wait_until "screen | grep -qE '^[0-9]+\.[0-9]+\$'" 30; ok "the discharge is kept as a run"
T send-keys -t dash 'quit' Enter
wait_gone
T kill-server 2> /dev/null
# run ... live: a Part I run replayed the same way.
T new-session -d -s dash -x 80 -y 24 "env TERM=xterm HOME=$HOME EVBENCH_HISTFILE=/dev/null EVBENCH_DATADIR=$EVBENCH_DATADIR $EVBENCH -n -q"
wait_for "evbench>" || true
T send-keys -t dash 'run fullthrottle live' Enter
wait_for "evbench live run" 100; ok "run fullthrottle live appears"
wait_for "current-limited" 50; ok "shows the controller's current limit"
screen | grep -q "motor current"; ok "shows the motor current"
T send-keys -t dash 'q'
wait_for "evbench>" 30; ok "q returns to the prompt"
T send-keys -t dash 'quit' Enter
wait_gone
T kill-server 2> /dev/null
out=$(evb -e 'run fullthrottle live' 2>&1 < /dev/null)
contains "$out" "the live view needs a terminal" "run ... live refuses without a terminal"
out=$(evb -e 'vehicle use sedan-ev; dte live' 2>&1 < /dev/null)
contains "$out" "the live view needs a terminal" "refuses without a terminal, pointing to dte run"
contains "$out" "use dte run" "names dte run"
done_testing
