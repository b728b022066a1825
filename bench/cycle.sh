#!/bin/sh
# make bench: the run cycle table. A 1.2 M-step trace (bench/peers/trace-demo.csv,
# 1200 s at 1 Hz, repeated 1000 times with increasing time) with the sedan of
# bench/peers/sedan.params; CPU time (user + system) of whole processes, runs
# interleaved, RUNS of each (default 3), the range shown. Usage:
#   bench/cycle.sh EVBENCH EVBENCH-CYCLE BACKSIM_REF PEERS_DIR [RUNS]
evb=${1:?usage: bench/cycle.sh EVBENCH EVBENCH-CYCLE BACKSIM_REF PEERS_DIR [RUNS]}
helper=${2:?}; ref=${3:?}; peers=${4:?}; runs=${5:-3}
export EVBENCH_HISTFILE=/dev/null
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
awk -F, 'BEGIN { n = 0 } FNR > 1 { t[n] = $1; v[n] = $2; n++ }
    END { print "time_s,speed_mps"; for (r = 0; r < 1000; r++) for (i = 0; i < n; i++)
    printf "%d,%s\n", r * 1200 + t[i], v[i] }' "$peers/trace-demo.csv" > "$tmp/trace.csv"
steps=$(($(wc -l < "$tmp/trace.csv") - 1))
bytes=$(wc -c < "$tmp/trace.csv")
# sedan.params in evbench's terms (bench/peers/README.md: its eta_regen multiplies the
# drive efficiencies again, its v_bn is a constant pack OCV, rho 1.2, g 9.81).
# sedan.params has no motor, so the car starts from the sedan-ev preset's (80 kW): with
# the default vehicle's race-bike motor, a tenth of the steps are beyond its full
# throttle, which run cycle counts and the reference cannot. The energy is the same.
awk -F'[=#]' '/=/ { gsub(/ /, "", $1); gsub(/ /, "", $2); k[$1] = $2 }
    END { printf "vehicle use sedan-ev\n"
      printf "set mass %s kg\nset wheel_mass %s kg\nset cda %s m^2\nset crr %s\n",
        k["mass_kg"], k["wheel_mass_kg"], k["cda_m2"], k["crr"]
      printf "set eta_mc %s\nset eta_m %s\nset eta_d %s\nset regen_eff %.6g\n",
        k["eta_mc"], k["eta_m"], k["eta_d"], k["eta_regen"] * k["eta_mc"] * k["eta_m"] * k["eta_d"]
      printf "set aux_power %s W\nset cells_series %s\nset cells_parallel %s\n",
        k["aux_w"], k["cells_series"], k["cells_parallel"]
      printf "set r_cell %g mohm\nset ocv_curve \"50:%.6g\"\nset rho 1.2 kg/m^3\nset gravity 9.81 m/s^2\n",
        k["r_cell_ohm"] * 1000, k["v_bn"] / k["cells_series"] }' "$peers/sedan.params" > "$tmp/sedan.evb"

cpu() { "$helper" cpu "$@" || exit 1; }
i=0
while [ $i -lt "$runs" ]; do
	cpu "$evb" -n -q -e "source $tmp/sedan.evb" >> "$tmp/start"
	cpu "$evb" -n -q -e "source $tmp/sedan.evb; run cycle $tmp/trace.csv" >> "$tmp/evb"
	"$helper" csv "$tmp/trace.csv" >> "$tmp/csv" || exit 1
	cpu "$ref" "$peers/sedan.params" "$tmp/trace.csv" >> "$tmp/ref"
	i=$((i + 1))
done
energy=$("$evb" -n -q -e "source $tmp/sedan.evb; run cycle $tmp/trace.csv; results" |
    awk '$1 == "energy_kWh" { print $2 }')
ref_wh=$("$ref" "$peers/sedan.params" "$tmp/trace.csv" | sed 's/.*energy_Wh=\([^ ]*\).*/\1/')
paste "$tmp/start" "$tmp/evb" "$tmp/csv" "$tmp/ref" | awk -v n="$steps" -v bytes="$bytes" \
    -v e="$energy" -v rw="$ref_wh" -v runs="$runs" '
function lo(x) { return x < 1e300 ? x : 0 }
{
	evb = ($3 - $1) * 1e9 / n; csv = $5; ref = $7 * 1e9 / n
	rss = $4; ratio = ref / evb
	if (NR == 1 || evb < evmin) evmin = evb; if (NR == 1 || evb > evmax) evmax = evb
	if (NR == 1 || csv < cmin) cmin = csv; if (NR == 1 || csv > cmax) cmax = csv
	if (NR == 1 || ref < rmin) rmin = ref; if (NR == 1 || ref > rmax) rmax = ref
	if (NR == 1 || ratio < qmin) qmin = ratio; if (NR == 1 || ratio > qmax) qmax = ratio
	if (NR == 1 || rss > rssmax) rssmax = rss
}
END {
	printf "run cycle, %d steps (trace-demo.csv x 1000, %.1f MB), sedan.params; CPU ns/step, %d interleaved runs\n", n, bytes / 1e6, runs
	printf "%-62s %-13s %s\n", "", "this build", "issue 17 (before)"
	printf "%-62s %5.0f-%-7.0f %s\n", "evbench run cycle, whole process minus start-up", evmin, evmax, "650-780"
	printf "%-62s %5.0f-%-7.0f %s\n", "  of which reading the CSV (columns_load)", cmin, cmax, "290-330"
	printf "%-62s %5.0f-%-7.0f %s\n", "C reference backsim_ref.c -O2, whole process (fscanf read)", rmin, rmax, "170-230"
	printf "%-62s %5.2f-%-7.2f %s\n", "ratio reference / evbench, same run (goal >= 3)", qmin, qmax, "0.26-0.30"
	printf "%-62s %5.0f MB (%.1fx) %s\n", "evbench peak memory (file size x; goal <= 3x)", rssmax / 1024, rssmax * 1024 / bytes, "176 MB (11.5x)"
	printf "%-62s %s kWh (reference, its own scheme: %.6g kWh)\n", "energy", e, rw / 1000
}'
