# The interactive prompt driven through tmux: tab completion, errors that do not end
# the session, Ctrl-C clearing a line, history written to the state folder.
. "$srcdir/tests/bin/testlib.sh"
command -v tmux > /dev/null || { echo "# tmux missing"; exit 77; }
[ -n "${VALGRIND:-}" ] && { echo "# not under valgrind"; exit 77; }
cd "$TESTTMP" || exit 1
TMUX_SESSION=evb
. "$srcdir/tests/bin/tmuxlib.sh"
unset EVBENCH_HISTFILE
T new-session -d -s evb -x 100 -y 30 "env TERM=xterm HOME=$HOME XDG_STATE_HOME=$XDG_STATE_HOME EVBENCH_DATADIR=$EVBENCH_DATADIR $EVBENCH -n"
wait_for "evbench>"; ok "prompt appears"
T send-keys -t evb 'set mas' Tab ' 400' Enter
T send-keys -t evb 'show mas' Tab Enter
wait_for "mass 400 kg"; ok "tab completes a parameter name (set mas<Tab> -> mass; "ma" is shared with markov.*)"
T send-keys -t evb 'vehicle use sed' Tab Enter 'show mass' Enter
wait_for "mass 1613 kg"; ok "tab completes a preset name"
T send-keys -t evb 'set mass -1' Enter
wait_for "error: set: mass: -1 kg is out of range"; ok "an error is printed"
T send-keys -t evb 'echo still-here' Enter
wait_for "still-here"; ok "the session goes on after an error"
np=$(prompts)
T send-keys -t evb 'echo half-typed' C-c
wait_prompt "$np"
T send-keys -t evb 'echo after-ctrl-c' Enter
wait_for "after-ctrl-c"; ok "Ctrl-C abandons the line and keeps the session"
screen | grep -q '^half-typed'; [ $? -ne 0 ]; ok "the abandoned line did not run"
T send-keys -t evb 'quit' Enter
wait_gone
T has-session -t evb 2> /dev/null; [ $? -ne 0 ]; ok "quit leaves"
hist="$XDG_STATE_HOME/evbench/history"
grep -q '^echo still-here$' "$hist"; ok "history written to \$XDG_STATE_HOME/evbench/history"
T kill-server 2> /dev/null
done_testing
