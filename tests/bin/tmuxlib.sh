# Helpers for the tests that drive evbench in a detached tmux session (sourced after
# testlib.sh; POSIX sh). Set TMUX_SESSION to the session name first. Tests wait for
# what they expect with these (polling every 0.1 s up to a timeout), never for a
# fixed time.
tmux_sock="$TESTTMP/tmux-${TMUX_SESSION:?set TMUX_SESSION}.sock"
T() { tmux -S "$tmux_sock" "$@"; }
screen() { T capture-pane -p -t "$TMUX_SESSION"; }
# wait_until 'CONDITION' [TENTHS]: until the shell CONDITION holds, at most TENTHS/10 s
# (default 10 s)
wait_until() {
	_i=0
	while [ $_i -lt "${2:-100}" ]; do eval "$1" && return 0; sleep 0.1; _i=$((_i + 1)); done
	return 1
}
# wait_for TEXT [TENTHS]: until TEXT is on the screen
wait_for() {
	_text=$1
	wait_until 'screen | grep -qF -- "$_text"' "${2:-100}"
}
# prompts: how many evbench> prompts the screen shows (to wait for the next one)
prompts() { screen | grep -c 'evbench>'; }
# wait_prompt N [TENTHS]: until the screen shows more than N prompts
wait_prompt() {
	_np=$1
	wait_until '[ "$(prompts)" -gt "$_np" ]' "${2:-100}"
}
# wait_busy [TENTHS]: until evbench has taken the line typed and runs it. readline
# keeps the terminal out of canonical mode while it reads a line and gives it back
# (icanon) while the command runs.
wait_busy() {
	_tty=$(T display-message -p -t "$TMUX_SESSION" '#{pane_tty}')
	wait_until 'stty -F "$_tty" -a 2> /dev/null | grep -qE "(^| )icanon( |$)"' "${1:-100}"
}
# wait_gone [TENTHS]: until the program has left and the session with it (default 5 s)
wait_gone() {
	wait_until '! T has-session -t "$TMUX_SESSION" 2> /dev/null' "${1:-50}"
}
