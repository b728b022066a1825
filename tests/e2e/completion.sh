# Completion at the interactive prompt offers the right kind of word, driven through
# tmux: run cycle <Tab> lists the shipped cycles and the files here (no units), dte
# run <Tab> the sub-command's options (temp= seed=), a unit after a number.
. "$srcdir/tests/bin/testlib.sh"
command -v tmux > /dev/null || { echo "# tmux missing"; exit 77; }
[ -n "${VALGRIND:-}" ] && { echo "# not under valgrind"; exit 77; }
cd "$TESTTMP" || exit 1
mkdir -p compl/traces && cd compl || exit 1
printf 't (s),v (km/h)\n0,0\n1,5\n2,9\n' > mytrace.csv
TMUX_SESSION=cpl
. "$srcdir/tests/bin/tmuxlib.sh"
T new-session -d -s cpl -x 120 -y 30 "env TERM=xterm HOME=$HOME EVBENCH_HISTFILE=/dev/null EVBENCH_DATADIR=$EVBENCH_DATADIR $EVBENCH -n"
wait_for "evbench>"; ok "prompt appears"
T send-keys -t cpl 'run cycle ' Tab Tab
wait_for "mytrace.csv" 30; ok "run cycle <Tab><Tab>: the CSV file here is offered"
s=$(screen)
contains "$s" "udds" "run cycle <Tab><Tab>: the shipped cycles too"
contains "$s" "traces/" "run cycle <Tab><Tab>: folders, with a slash"
case "$s" in *" km/h "*|*" mph "*|*" kW "*) false ;; *) true ;; esac; ok "run cycle <Tab><Tab>: no units"
T send-keys -t cpl 'myt' Tab
wait_for "evbench> run cycle mytrace.csv" 30; ok "run cycle myt<Tab>: the file name completes"
T send-keys -t cpl C-u 'dte run ' Tab Tab
wait_until 'screen | grep -q "temp=.*" && screen | grep -q "seed="' 30; ok "dte run <Tab><Tab>: temp= and seed= offered"
s=$(screen | grep -v "^$" | tail -3)
case "$s" in *udds*) false ;; *) true ;; esac; ok "dte run <Tab><Tab>: no cycles"
T send-keys -t cpl 'te' Tab
wait_for "evbench> dte run temp=" 30; ok "dte run te<Tab>: temp= (no space, the value follows)"
T send-keys -t cpl C-u 'run constspeed 100 k' Tab Tab
wait_until 'screen | grep -v "^$" | tail -2 | grep -q "^km/h  *kmh  *kph *$"' 30; ok "run constspeed 100 k<Tab><Tab>: the speed units only"
# Loaded logs complete by name (run log, fit ... to, log show).
T send-keys -t cpl C-u 'log load logs/leafspy_2025-06-29_2109.csv as mylog' Enter
wait_for "evbench> $" 30
T send-keys -t cpl 'run log myl' Tab
wait_for "evbench> run log mylog" 30; ok "run log myl<Tab>: a loaded log's name"
T send-keys -t cpl C-u 'fit cda to myl' Tab
wait_for "evbench> fit cda to mylog" 30; ok "fit cda to myl<Tab>: a loaded log after to"
T send-keys -t cpl C-u 'quit' Enter
wait_gone
T kill-server 2> /dev/null
done_testing
