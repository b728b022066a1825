# Helpers for the tests that drive evbench in a detached tmux session (sourced after
# testlib.sh; POSIX sh). Set TMUX_SESSION to the session name first.
tmux_sock="$TESTTMP/tmux-${TMUX_SESSION:?set TMUX_SESSION}.sock"
T() { tmux -S "$tmux_sock" "$@"; }
screen() { T capture-pane -p -t "$TMUX_SESSION"; }
# wait_for TEXT [TENTHS]: until TEXT is on the screen, at most TENTHS/10 s (default 10 s)
wait_for() {
	i=0
	while [ $i -lt "${2:-100}" ]; do screen | grep -qF -- "$1" && return 0; sleep 0.1; i=$((i + 1)); done
	return 1
}
