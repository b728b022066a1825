# Completion of the logged-trip commands, driven through tmux: fit <Tab> offers the
# fittable parameters and "to", after "to" the loaded logs and files; log load and
# aux fit offer log files, the shipped ones by the name log load reads them by.
. "$srcdir/tests/bin/testlib.sh"
command -v tmux > /dev/null || { echo "# tmux missing"; exit 77; }
[ -n "${VALGRIND:-}" ] && { echo "# not under valgrind"; exit 77; }
cd "$TESTTMP" || exit 1
mkdir -p cfit && cd cfit || exit 1
printf 't (s),v (km/h)\n0,0\n1,5\n2,9\n' > mytrip.csv
TMUX_SESSION=cfit
. "$srcdir/tests/bin/tmuxlib.sh"
T new-session -d -s cfit -x 160 -y 40 "env TERM=xterm HOME=$HOME EVBENCH_HISTFILE=/dev/null EVBENCH_DATADIR=$EVBENCH_DATADIR $EVBENCH -n"
wait_for "evbench>"; ok "prompt appears"
T send-keys -t cfit 'log load logs/leafspy_2025-06-29_2109.csv as leaf' Enter
wait_prompt 1 100; ok "a log is loaded"
T send-keys -t cfit 'fit ' Tab Tab
wait_for "aux.t_comfort" 30; ok "fit <Tab><Tab>: the fittable parameters"
s=$(screen)
contains "$s" "regen_eff" "fit <Tab><Tab>: regen_eff among them"
echo "$s" | grep -qE "(^| )to( |$)"; ok "fit <Tab><Tab>: and to"
case "$s" in *vmax*|*udds*|*leaf\ *) false ;; *) true ;; esac; ok "fit <Tab><Tab>: no other words"
T send-keys -t cfit C-u 'fit cda to ' Tab Tab
wait_for "mytrip.csv" 30; ok "fit cda to <Tab><Tab>: the files here"
s=$(screen | grep -v "^$" | tail -4)
contains "$s" "leaf" "fit cda to <Tab><Tab>: the loaded log by its name"
case "$s" in *regen_eff*) false ;; *) true ;; esac; ok "fit cda to <Tab><Tab>: no parameters after to"
T send-keys -t cfit C-u 'log load logs/le' Tab
wait_for "evbench> log load logs/leafspy_2025-06-29_2109.csv" 30; ok "log load logs/le<Tab>: the shipped log completes"
T send-keys -t cfit C-u 'log load myt' Tab
wait_for "evbench> log load mytrip.csv" 30; ok "log load myt<Tab>: the file here completes"
T send-keys -t cfit C-u 'aux fit ' Tab Tab
wait_until 'screen | grep -v "^$" | tail -4 | grep -q "mytrip.csv" && screen | grep -v "^$" | tail -4 | grep -q "leaf "' 30
ok "aux fit <Tab><Tab>: loaded logs and files"
T send-keys -t cfit C-u 'quit' Enter
wait_gone
T kill-server 2> /dev/null
done_testing
