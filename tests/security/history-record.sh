# Issue 12: history and recordings keep everything. Two prompts open at once both
# keep their history (merged on exit under a lock); closing the terminal (SIGHUP)
# saves it. record appends each command (one write each, instead of rewriting
# the whole file per command), refuses to record into a script being run, and notes the commands a
# sourced script ran. Prompt cases need tmux (else skipped in part).
. "$srcdir/tests/bin/testlib.sh"
cd "$TESTTMP" || exit 1
mkdir -p sec-hr && cd sec-hr || exit 1

# record: appended, never rewritten.
printf 'set mass 400\nset cda 0.5\n' > inc.evb
printf 'record rec2.evb\nset mass 380\nsource inc.evb\nset crr 0.02\n' > sess.evb
evb sess.evb 2>&1
same "$(cat rec2.evb)" "# evbench session recorded by \`record\`; replay with: evbench rec2.evb
set mass 380
#   inc.evb:1: set mass 400
#   inc.evb:2: set cda 0.5
source inc.evb
set crr 0.02" "commands appended; a sourced script's noted as FILE:LINE comments"
same "$(evb rec2.evb -e 'show mass; show cda; show crr' 2>&1)" "mass 400 kg
cda 0.5 m^2
crr 0.02" "the recording replays to the same state"
awk 'BEGIN { print "record big.evb"; for (i = 0; i < 3000; i++) printf "set mass %d\n", 100 + i }' > many.evb
evb many.evb 2>&1
same "$(grep -c '^set mass' big.evb)" "3000" "3000 commands, each recorded once"
evb -e 'record ino2.evb' -e 'set mass 301' -e 'set mass 302' 2>&1
same "$(grep -c '^set mass 30[12]$' ino2.evb)" "2" "each -e command recorded"

# Recording into a script being run is refused; so is running the recording.
printf 'record self.evb\nset mass 500\n' > self.evb
cp self.evb self.orig
same "$(evb self.evb 2>&1)" "self.evb:1: record: self.evb is a script being run; recording into it would rewrite it under its reader" "record into the script being sourced: refused"
cmp -s self.evb self.orig; ok "and the script is untouched"
same "$(evb -e 'record r3.evb; source r3.evb' 2>&1)" "-e:1: source: r3.evb is being recorded into (record stop first)" "source of the file being recorded: refused"

# History: two sessions at once, and SIGHUP.
command -v tmux > /dev/null 2>&1 || { echo "# tmux not installed: history cases skipped"; done_testing; exit $?; }
TMUX_SESSION=sechist
. "$srcdir/tests/bin/tmuxlib.sh"
H="$TESTTMP/sec-hr/hist"
rm -f "$H"
start() { T new-session -d -s "$1" -x 100 -y 20 "env EVBENCH_HISTFILE=$H TERM=xterm $EVBENCH -n -q"; }
TMUX_SESSION=a; start a; wait_prompt 0
TMUX_SESSION=b; start b; wait_prompt 0
TMUX_SESSION=a; T send-keys -t a 'echo from-a-1' Enter; wait_prompt 1
TMUX_SESSION=b; T send-keys -t b 'echo from-b-1' Enter; wait_prompt 1
TMUX_SESSION=a; T send-keys -t a 'quit' Enter; wait_gone
TMUX_SESSION=b; T send-keys -t b 'quit' Enter; wait_gone
same "$(cat "$H")" "echo from-a-1
quit
echo from-b-1
quit" "two sessions at once: both keep their history"
TMUX_SESSION=c; start c; wait_prompt 0
T send-keys -t c 'echo before-hangup' Enter; wait_prompt 1
pid=$(T display-message -p -t c '#{pane_pid}')
kill -HUP "$pid"; wait_gone
tail -1 "$H" > last.txt
same "$(cat last.txt)" "echo before-hangup" "SIGHUP (the terminal closed) saves the history"
same "$(ls -a "$TESTTMP/sec-hr" | grep -c 'hist\.tmp\.')" "0" "no temporary history left"
T kill-server 2> /dev/null
done_testing
