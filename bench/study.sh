#!/bin/sh
# dte study: CPU time per discharge and the thread scaling (run by `make bench`).
# Usage: bench/study.sh EVBENCH [DATADIR [BASE_EVBENCH]]
#
# CPU per discharge: one thread, the model trained once and loaded (so training is
# not counted), CPU time (user + sys) of `dte study 2200` minus that of `dte study
# 200`, over 2000; best of RUNS. With BASE_EVBENCH (say the previous build), it is
# measured the same way, interleaved, and the ratio printed.
# Thread scaling: wall time of `dte study 4000` with threads=2 over threads=1 (the
# issue's target is <= 0.55 on two idle cores; on a shared machine it is not).
# STUDY_CALLGRIND=1: also instructions per discharge under callgrind (study 120
# minus study 20, over 100), which other jobs on the machine do not disturb.
evb=${1:?usage: bench/study.sh EVBENCH [DATADIR [BASE_EVBENCH]]}
base=${3:-}
export EVBENCH_DATADIR=${2:-$(dirname "$0")/../data} EVBENCH_HISTFILE=/dev/null
RUNS=${STUDY_RUNS:-3}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
line() { printf '%-44s %14s %s\n' "$1" "$2" "$3"; }
# data BIN: the data folder BIN is run with: a base build's own tree (its presets may
# not know this build's parameters), else this build's.
data() {
	if [ "$1" != "$evb" ] && [ -d "$(dirname "$1")/../data/vehicles" ]; then
		(cd "$(dirname "$1")/../data" && pwd)
	else
		echo "$EVBENCH_DATADIR"
	fi
}
# model BIN: the path of BIN's own trained model (each build reads its own format)
model() {
	_m="$tmp/model-$(echo "$1" | cksum | cut -d' ' -f1).dte"
	[ -f "$_m" ] || EVBENCH_DATADIR=$(data "$1") "$1" -n -q -e "vehicle use sedan-ev; dte train seed=1; dte save $_m" > /dev/null
	echo "$_m"
}
# run BIN THREADS N: sets cpu and wall (seconds) of one study on the saved model
run() {
	EVBENCH_DATADIR=$(data "$1") /usr/bin/time -f '%U %S %e' -o "$tmp/t" "$1" -n -q -e "vehicle use sedan-ev; set threads $2; dte load $(model "$1"); dte study $3 seed=42" > "$tmp/out" 2>&1 ||
		{ echo "failed: $1 dte study $3"; cat "$tmp/out"; exit 1; }
	read -r u s wall < "$tmp/t"
	cpu=$(awk -v u="$u" -v s="$s" 'BEGIN { print u + s }')
}
# per_discharge BIN: prints ms of CPU per discharge (one run)
per_discharge() {
	run "$1" 1 200; c0=$cpu
	run "$1" 1 2200
	awk -v a="$c0" -v b="$cpu" 'BEGIN { printf "%.3f\n", (b - a) / 2000 * 1e3 }'
}
min() { awk -v a="$1" -v b="$2" 'BEGIN { print (a == "" || b + 0 < a + 0) ? b : a }'; }

model "$evb" > /dev/null && [ -f "$(model "$evb")" ] || { echo "bench/study.sh: dte train failed"; exit 1; }
[ -z "$base" ] || [ -f "$(model "$base")" ] || { echo "bench/study.sh: $base: dte train failed"; exit 1; }
best= bbest=
i=0
while [ $i -lt "$RUNS" ]; do
	best=$(min "$best" "$(per_discharge "$evb")")
	[ -n "$base" ] && bbest=$(min "$bbest" "$(per_discharge "$base")")
	i=$((i + 1))
done
line dte_study_cpu_per_discharge "$best" "ms (1 thread, best of $RUNS)"
if [ -n "$base" ]; then
	line dte_study_cpu_per_discharge_base "$bbest" "ms ($base)"
	line dte_study_cpu_base_over_this "$(awk -v a="$bbest" -v b="$best" 'BEGIN { printf "%.2f", a / b }')" "x"
fi
# callgrind BIN: instructions per discharge
callgrind() {
	for k in 20 120; do
		EVBENCH_DATADIR=$(data "$1") valgrind --tool=callgrind --callgrind-out-file="$tmp/cg" "$1" -n -q -e "vehicle use sedan-ev; set threads 1; dte load $(model "$1"); dte study $k seed=42" 2> "$tmp/cgerr" > /dev/null
		sed -n 's/.*Collected : \([0-9]*\).*/\1/p' "$tmp/cgerr" > "$tmp/ir$k"
	done
	awk -v a="$(cat "$tmp/ir20")" -v b="$(cat "$tmp/ir120")" 'BEGIN { printf "%.3f\n", (b - a) / 100 / 1e6 }'
}
if [ "${STUDY_CALLGRIND:-0}" = 1 ] && command -v valgrind > /dev/null; then
	ci=$(callgrind "$evb")
	line dte_study_instructions_per_discharge "$ci" "M (callgrind)"
	if [ -n "$base" ]; then
		cb=$(callgrind "$base")
		line dte_study_instructions_per_discharge_base "$cb" "M (callgrind, $base)"
		line dte_study_instructions_base_over_this "$(awk -v a="$cb" -v b="$ci" 'BEGIN { printf "%.2f", a / b }')" "x"
	fi
fi
w1= w2=
i=0
while [ $i -lt 2 ]; do
	run "$evb" 1 4000; w1=$(min "$w1" "$wall")
	run "$evb" 2 4000; w2=$(min "$w2" "$wall")
	i=$((i + 1))
done
line dte_study_4000_threads_1_wall "$w1" s
line dte_study_4000_threads_2_wall "$w2" s
line dte_study_4000_threads_2_over_1 "$(awk -v a="$w1" -v b="$w2" 'BEGIN { printf "%.2f", b / a }')" "(target <= 0.55 on idle cores)"
line dte_study_load_average "$(cut -d' ' -f1 /proc/loadavg 2> /dev/null)" "(1 min, at the end)"
