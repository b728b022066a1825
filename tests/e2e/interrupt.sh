# Ctrl-C (SIGINT) during long commands: the command stops with "interrupted", a script
# run exits 130 without running the rest, files written before stay intact, and at
# the prompt the session goes on with its earlier runs.
. "$srcdir/tests/bin/testlib.sh"
[ -n "${VALGRIND:-}" ] && { echo "# timing assumes a native binary"; exit 77; }
cd "$TESTTMP" || exit 1
# intr SECONDS ARGS...: runs evbench in the background, sends SIGINT after SECONDS;
# sets rc, took (seconds from the signal to the exit, whole), out.txt and err.txt.
intr() {
	d=$1; shift
	"$EVBENCH" -n -q "$@" > out.txt 2> err.txt &
	pid=$!
	sleep "$d"
	kill -INT $pid
	t0=$(date +%s)
	wait $pid
	rc=$?
	took=$(($(date +%s) - t0))
}
# A generated profile of 100000 km takes many seconds: stopped at once.
intr 1 -e 'generate 100000 km' -e 'echo not-reached'
same "$rc" 130 "generate: interrupted script exits 130"
contains "$(cat err.txt)" "-e:1: generate: interrupted" "generate: says it was interrupted"
! grep -q not-reached out.txt; ok "generate: later -e commands do not run"
[ "$took" -le 2 ]; ok "generate: stops within 2 s of the signal (took $took s)"
# size on a 100000 km course: the root finding's simulations stop too.
intr 1 -e 'course flat 100000' -e 'size 100 km/h'
same "$rc" 130 "size: interrupted script exits 130"
contains "$(cat err.txt)" "-e:2: size: interrupted" "size: says it was interrupted"
[ "$took" -le 2 ]; ok "size: stops within 2 s of the signal (took $took s)"
# A script: what it did before stays done; the rest does not run.
# 10 km/h: the fast kernel drives 100000 km at 100 km/h in about a second, which
# raced the signal sent after one; at 10 km/h the run takes about 12 s.
cat > long.evb << 'EOS'
set mass 321
vehicle save kept.evb
course flat 100000
run constspeed 10 km/h
echo not-reached
EOS
intr 1 long.evb
same "$rc" 130 "script: interrupted constspeed run exits 130"
contains "$(cat err.txt)" "long.evb:4: run: interrupted" "script: names the line it stopped"
[ "$took" -le 2 ]; ok "script: a one-segment 100000 km run stops within 2 s (took $took s)"
! grep -q not-reached out.txt; ok "script: the rest of the script does not run"
grep -q '^set mass 321 kg$' kept.evb; ok "script: the file saved before the interrupt is intact"
ls kept.evb.tmp.* > /dev/null 2>&1; [ $? -ne 0 ]; ok "script: no temporary file left behind"
# sweep: each value is a long run; stopped inside the first.
intr 1 -e 'course flat 100000' -e 'sweep mass 300 400 50 run constspeed 10 km/h'
same "$rc" 130 "sweep: interrupted script exits 130"
contains "$(cat err.txt)" "interrupted" "sweep: says it was interrupted"
[ "$took" -le 2 ]; ok "sweep: stops within 2 s of the signal (took $took s)"
# At the prompt (tmux): Ctrl-C stops the run and the session keeps its runs.
if command -v tmux > /dev/null; then
	TMUX_SESSION=evb
	. "$srcdir/tests/bin/tmuxlib.sh"
	T new-session -d -s evb -x 120 -y 30 "env TERM=xterm HOME=$HOME XDG_STATE_HOME=$XDG_STATE_HOME EVBENCH_DATADIR=$EVBENCH_DATADIR $EVBENCH -n"
	wait_for "evbench>"; ok "prompt appears"
	T send-keys -t evb 'course flat 5' Enter 'run constspeed 50 km/h as first' Enter
	T send-keys -t evb 'course flat 100000' Enter 'run constspeed 10 km/h as second' Enter
	wait_for "as second" && wait_busy
	T send-keys -t evb C-c
	wait_for "run: interrupted"; ok "prompt: Ctrl-C stops a long run"
	T send-keys -t evb 'runs' Enter 'echo still-here' Enter
	wait_for "still-here"; ok "prompt: the session goes on"
	T capture-pane -p -t evb | grep -q 'first.*constspeed'; ok "prompt: the earlier run is kept"
	T capture-pane -p -t evb | grep -q 'second.*constspeed'; [ $? -ne 0 ]
	ok "prompt: the interrupted run was not stored"
	T send-keys -t evb 'quit' Enter
	wait_gone
	T kill-server 2> /dev/null
else
	skip "Ctrl-C at the prompt" "tmux not installed"
fi
done_testing
