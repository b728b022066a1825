# The progress line of long commands, driven through tmux: on a terminal it appears
# (with the count, the share and the time left), is rewritten in place, and is gone
# when the command ends; with -q, with standard error piped, and in a script run
# without a terminal there is none.
. "$srcdir/tests/bin/testlib.sh"
command -v tmux > /dev/null || { echo "# tmux missing"; exit 77; }
[ -n "${VALGRIND:-}" ] && { echo "# timing assumes a native binary"; exit 77; }
cd "$TESTTMP" || exit 1
TMUX_SESSION=prog
. "$srcdir/tests/bin/tmuxlib.sh"
ENVS="env TERM=xterm HOME=$HOME EVBENCH_HISTFILE=/dev/null EVBENCH_DATADIR=$EVBENCH_DATADIR"
# The study's line: "dte study: 1200/6000 discharges (20 %), about 4 s left".
LINE='dte study: [0-9]+/4000 discharges \([0-9]+ %\), (about [0-9].* left|under 1 s left)'
progress() { screen | grep -oE "$LINE" | tail -1; }
# The long command (two threads: a few seconds even on an idle machine), and a
# shorter one for the cases that must show nothing (over a second all the same).
STUDY='vehicle use sedan-ev; set threads 2; set dte.train_n 20; dte study 4000 seed=3'
SHORT='vehicle use sedan-ev; set threads 2; set dte.train_n 20; dte study 1500 seed=3'

# (1) At the prompt: appears, updates, disappears.
T new-session -d -s prog -x 100 -y 30 "$ENVS $EVBENCH -n"
wait_for "evbench>" || { echo "# no prompt"; screen; }
T send-keys -t prog "$STUDY" Enter
wait_until '[ -n "$(progress)" ]' 300; ok "the progress line appears"
first=$(progress)
echo "# first: $first"
wait_until '[ -n "$(progress)" ] && [ "$(progress)" != "$first" ]' 300
second=$(progress)
echo "# then:  $second"
[ -n "$second" ] && [ "$second" != "$first" ]; ok "it is updated"
n1=$(echo "$first" | sed 's|dte study: \([0-9]*\)/.*|\1|')
n2=$(echo "$second" | sed 's|dte study: \([0-9]*\)/.*|\1|')
[ "${n2:-0}" -gt "${n1:-0}" ]; ok "the count grows ($n1 -> $n2)"
[ "$(screen | grep -cE 'dte study: [0-9]+/')" -eq 1 ]; ok "it stays on one line"
wait_for "regression better in" 600; ok "the study ends"
wait_prompt 2 100
screen | grep -qE 'dte study: [0-9]+/'; [ $? -ne 0 ]; ok "the progress line is gone"
screen | grep -q '^dte study: 4000 discharges'; ok "the study's own output follows"
T send-keys -t prog 'quit' Enter
wait_gone
T kill-server 2> /dev/null

# (2) -q: nothing, all through the command.
T new-session -d -s prog -x 100 -y 30 "$ENVS $EVBENCH -n -q"
wait_for "evbench>" || { echo "# no prompt"; screen; }
T send-keys -t prog "$SHORT" Enter
seen=0
wait_until 'screen | grep -qE "dte study: [0-9]+/" && seen=1; screen | grep -q "regression better in"' 600
ok "-q: the study ends"
same "$seen" 0 "-q: no progress line at any time"
T send-keys -t prog 'quit' Enter
wait_gone
T kill-server 2> /dev/null

# (3) Standard error piped (the terminal shows what went through the pipe): nothing.
T new-session -d -s prog -x 100 -y 30 "$ENVS $EVBENCH -n -e '$SHORT' 2>&1 | cat; echo pipe-done; sleep 30"
seen=0
wait_until 'screen | grep -qE "dte study: [0-9]+/" && seen=1; screen | grep -q pipe-done' 600
ok "piped: the study ends"
same "$seen" 0 "piped: no progress line"
T kill-server 2> /dev/null

# (4) A script without a terminal: standard error holds only the study's messages.
"$EVBENCH" -n -e "$SHORT" > out.txt 2> err.txt < /dev/null
ok "no terminal: the study runs"
grep -q "dte study: [0-9]*/" err.txt; [ $? -ne 0 ]; ok "no terminal: no progress line on standard error"
tr -d -c '\r' < err.txt | wc -c | grep -qx 0; ok "no terminal: no carriage return on standard error"
done_testing
