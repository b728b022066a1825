#!/bin/sh
# Whole-command benchmarks (issue 8), run by `make bench` after the kernel figures:
# forward-looking full-throttle steps/s, Markov profile km/s, dte study wall time and
# peak memory, and the live dashboard's CPU use at its 30 frames per second.
# Usage: bench/commands.sh EVBENCH [DATADIR]
evb=${1:?usage: bench/commands.sh EVBENCH [DATADIR]}
export EVBENCH_DATADIR=${2:-$(dirname "$0")/../data} EVBENCH_HISTFILE=/dev/null
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
line() { printf '%-44s %14s %s\n' "$1" "$2" "$3"; }
# timed NAME COMMANDS: wall seconds and peak RSS of one evbench run
timed() {
	/usr/bin/time -f '%e %M' -o "$tmp/t" "$evb" -n -q -e "$2" > "$tmp/out" 2>&1 || { echo "failed: $2"; cat "$tmp/out"; }
	read -r secs kb < "$tmp/t"
}

# (b) forward-looking full throttle: 100 s at dt = 0.1 ms is 10^6 steps.
timed ft 'set dt 0.0001; run fullthrottle 100 s'
line forward_fullthrottle_steps_per_s "$(awk -v s="$secs" 'BEGIN { printf "%.3g", 1e6 / s }')" steps/s
line forward_fullthrottle_ns_per_step "$(awk -v s="$secs" 'BEGIN { printf "%.1f", s * 1e9 / 1e6 }')" ns

# (c) Markov profile generation, including building the model and storing the series.
timed gen 'markov build; generate 20000 km'
line markov_generate_km_per_s "$(awk -v s="$secs" 'BEGIN { printf "%.3g", 20000 / s }')" km/s

# (d) dte study 1000 with defaults, including training; and memory at larger N.
for th in 1 2; do
	timed study "vehicle use sedan-ev; set threads $th; dte study 1000 seed=42"
	line "dte_study_1000_threads_${th}_wall" "$secs" s
	line "dte_study_1000_threads_${th}_peak_rss" "$(awk -v k="$kb" 'BEGIN { printf "%.1f", k / 1024 }')" MB
done
timed study 'vehicle use sedan-ev; dte study 10000 seed=42'
line dte_study_10000_wall "$secs" s
line dte_study_10000_peak_rss "$(awk -v k="$kb" 'BEGIN { printf "%.1f", k / 1024 }')" MB

# (f) dashboard: CPU time per wall second while the view runs (30 frames per second),
# measured after the discharge is computed, from /proc/PID/stat.
if command -v tmux > /dev/null; then
	sock="$tmp/tmux.sock"
	tmux -S "$sock" new-session -d -x 100 -y 30 -s b "env TERM=xterm EVBENCH_DATADIR=$EVBENCH_DATADIR $evb -n -q -e 'vehicle use sedan-ev; set dte.train_n 20; dte live seed=1 speed=1' -i"
	i=0
	while [ $i -lt 300 ] && ! tmux -S "$sock" capture-pane -p -t b | grep -q 'evbench live DTE'; do sleep 0.1; i=$((i + 1)); done
	pid=$(pgrep -n -f "dte live seed=1 speed=1" | head -1)
	if [ -n "$pid" ]; then
		hz=$(getconf CLK_TCK)
		t0=$(awk '{ print $14 + $15 }' "/proc/$pid/stat"); sleep 5
		t1=$(awk '{ print $14 + $15 }' "/proc/$pid/stat")
		line dashboard_cpu_share_of_one_core "$(awk -v a="$t0" -v b="$t1" -v hz="$hz" 'BEGIN { printf "%.2f", (b - a) / hz / 5 * 100 }')" "% (target < 5)"
	fi
	tmux -S "$sock" kill-server 2> /dev/null
fi
line "startup_and_cpu" "$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')" ""
