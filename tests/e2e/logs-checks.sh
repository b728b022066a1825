#!/bin/sh
# Logged trips checked against the vehicle and the model: run log counts what the
# vehicle cannot drive and says when its pack runs empty; aux=log needs an aux
# channel; fit applies only well-determined estimates; dte replay says when the
# ambient is assumed and when the trip lies outside the regression's training.
. "$srcdir/tests/bin/testlib.sh"
cd "$TESTTMP" || exit 1
leaf=$srcdir/data/logs/leafspy_2025-06-29_2109.csv

# A trip the pack cannot hold: sedan-ev on the 143 km LeafSpy trip asks more than
# its pack holds; the SoC below 0 is said, with where.
out=$("$EVBENCH" -n -e "vehicle use sedan-ev; run log $leaf; result soc_end_pct; result pack_empty; result pack_empty_km" 2>&1)
end=$(echo "$out" | tail -3 | head -1); km=$(echo "$out" | tail -1)
awk -v x="$end" 'BEGIN { exit !(x < 0) }'; ok "sedan-ev on LeafSpy: the model's SoC ends below 0 ($end %)"
same "$(echo "$out" | tail -2 | head -1)" 1 "pack_empty 1"
awk -v x="$km" 'BEGIN { exit !(x > 100 && x < 143.3) }'; ok "empty at km $km, before the trip's 143.3 km"
contains "$out" "warning: the pack is empty at km $(printf %.1f "$km") of 143.3" "the warning names where"
out=$(evb -e "vehicle use sedan-ev; set cells_parallel 3; run log $leaf; result pack_empty" 2>&1)
same "$(echo "$out" | tail -1)" 0 "a pack large enough: pack_empty 0"

# aux=log on a log without an aux channel is refused, not replaced by aux_power.
mkdir -p xdg/evbench/logformats
printf 'time=t\nspeed=v\nspeed.unit=km/h\npower=p\npower.unit=kW\n' > xdg/evbench/logformats/tvp.evb
awk 'BEGIN { print "t,v,p"; for (i = 0; i <= 1200; i++) {
	v = (i % 300 < 150) ? 100 * (i % 300) / 150 : 100 * (300 - i % 300) / 150
	printf "%d,%.3f,%.3f\n", i, v, 2 + v * v / 500 } }' > fast.csv
out=$(XDG_DATA_HOME="$PWD/xdg" evb -e "log load fast.csv; run log aux=log" 2>&1)
contains "$out" "fast has no aux channel (heater/A/C power); aux=model or aux=const" \
    "run log aux=log refuses a log with no aux channel"
out=$(XDG_DATA_HOME="$PWD/xdg" evb -e "log load fast.csv; run log aux=const; result energy_kWh" 2>&1)
awk -v x="$(echo "$out" | tail -1)" 'BEGIN { exit !(x > 0) }'; ok "aux=const still runs"

# The ttzero2011 bike (full-throttle top speed 139.8 km/h) drives the 100 km/h
# trace above, but not 160 km/h: every step at 160 is beyond its top speed.
awk 'BEGIN { print "t,v,p"; for (i = 0; i <= 600; i++) {
	v = i < 100 ? 1.6 * i : 160
	printf "%d,%.3f,%.3f\n", i, v, 20 } }' > top.csv
out=$(XDG_DATA_HOME="$PWD/xdg" "$EVBENCH" -n -e "vehicle use ttzero2011; log load top.csv; run log; result beyond_full_throttle_steps; result infeasible_steps" 2>&1)
b=$(echo "$out" | tail -2 | head -1); inf=$(echo "$out" | tail -1)
awk -v b="$b" 'BEGIN { exit !(b >= 500) }'; ok "ttzero2011 at 160 km/h (top 139.8): $b steps beyond full throttle"
awk -v b="$b" -v i="$inf" 'BEGIN { exit !(i >= b) }'; ok "and counted in infeasible_steps ($inf)"
contains "$out" "warning: $inf steps asked more than the motor or pack can give" "said as a warning"
out=$(XDG_DATA_HOME="$PWD/xdg" evb -e "vehicle use ttzero2011; log load fast.csv; run log aux=const; result infeasible_steps" 2>&1)
same "$(echo "$out" | tail -1)" 0 "the bike drives the 100 km/h trace: infeasible_steps 0"

# dte replay of a log with no ambient channel: the temperature is assumed, said so.
out=$(XDG_DATA_HOME="$PWD/xdg" "$EVBENCH" -n -e "vehicle use sedan-ev; set dte.hist_temp 15 degC; dte replay fast.csv; result temp_assumed; result temp_degC" 2>&1)
contains "$out" "assumed (dte.hist_temp) ambient 15.0 degC" "replay header: the ambient is assumed"
contains "$out" "note: fast has no ambient channel: its temperature is assumed, dte.hist_temp 15.0 degC" \
    "and a note says so"
same "$(echo "$out" | tail -2 | head -1)" 1 "temp_assumed 1"
near "$(echo "$out" | tail -1)" 15 1e-9 "temp_degC is the parameter's 15"
# The LeafSpy trip (24.2 degC, 103 km/h mean) lies outside the default training.
out=$("$EVBENCH" -n -e "vehicle use sedan-ev; dte replay $leaf; result out_of_range; result temp_assumed" 2>&1)
contains "$out" "ambient 24.2 degC is outside the regression's training temperatures 0.0..22.0 degC" \
    "replay: out-of-range ambient named with the range"
contains "$out" "mean speed 102.7 km/h is far above the training profiles'" "replay: out-of-range speed named"
same "$(echo "$out" | tail -2 | tr '\n' ' ')" "1 0 " "out_of_range 1, temp_assumed 0"

shared=$(shared_root data/logs/summary.csv) && shared=$shared/data/logs/bmw_i3_tum
if [ -z "$shared" ]; then
	skip "fit on TUM trips" "no shared data beside the source (set EVBENCH_SHARED)"
	done_testing; exit
fi
# Two 600 s windows cannot determine cda: not applied, said why, apply=yes forces it.
out=$("$EVBENCH" -n -e "vehicle use i3-tum; fit cda to $shared/TripA01.csv window=600; result applied; show cda" 2>&1)
contains "$out" "warning: not applied: the fit is not well determined (2 windows for 1 parameter" \
    "2 windows: not applied, said why"
contains "$out" "apply=yes forces it" "and how to force it"
same "$(echo "$out" | tail -2 | head -1)" 0 "applied 0"
contains "$(echo "$out" | tail -1)" "cda 0.47" "the vehicle keeps its cda"
out=$("$EVBENCH" -n -e "vehicle use i3-tum; fit cda to $shared/TripA01.csv window=600 apply=yes; result applied; show cda" 2>&1)
contains "$out" "warning: apply=yes: set although not well determined" "apply=yes forces it, with a warning"
same "$(echo "$out" | tail -2 | head -1)" 1 "applied 1"
out=$(evb -e "vehicle use i3-tum; fit cda to $shared/TripA32.csv; result applied" 2>&1)
same "$(echo "$out" | tail -1)" 1 "a well-determined fit (A32, 10 s windows) is applied"

# A channel beyond its physical limits is named in the units log show prints: a SoC
# logged 50 points too high (130 %) against 0 to 102 %, a power of 700 kW against
# +-600 kW, not the fractions and watts the program keeps inside.
printf 'time=t\nspeed=v\nspeed.unit=km/h\npower=p\npower.unit=kW\nsoc=s\nsoc.unit=%%\n' \
    > xdg/evbench/logformats/tvps.evb
awk 'BEGIN { print "t,v,p,s"; for (i = 0; i <= 100; i++) print i ",50," (i == 7 ? 700 : 10) "," (130 - i / 10) }' > lim.csv
out=$(XDG_DATA_HOME="$PWD/xdg" "$EVBENCH" -n -e "log load lim.csv" 2>&1)
contains "$out" "soc: 101 values beyond 0 to 102 %, up to 130 % (lines 2-102)" "a SoC beyond its limits is said in %"
contains "$out" "power: 1 value beyond -600 to 600 kW, up to 700 kW (line 9)" "a power beyond its limits is said in kW"
contains "$out" "power: frozen at 10 kW for 92.0 s (lines 10-102)" "a frozen power is said in kW, as logged"
# fit's window= is a time: window=1min compares the same 60 s windows as window=60,
# and the summary prints 2.5 s as 2.5, not rounded to 2.
w60=$(evb -e "vehicle use sedan-ev; fit cda to $leaf window=60 apply=no; result windows; result cda" 2>&1)
w1m=$(evb -e "vehicle use sedan-ev; fit cda to $leaf window=1min apply=no; result windows; result cda" 2>&1)
same "$w1m" "$w60" "fit window=1min is window=60"
same "$(echo "$w60" | tail -2 | head -1)" 80 "fit window=60 on the LeafSpy trip: 80 windows"
out=$(evb -e "vehicle use sedan-ev; fit cda to $leaf window=2.5 apply=no" 2>&1)
contains "$out" "windows of 2.5 s:" "fit window=2.5: the summary says 2.5 s"
# A channel the format names but the header lacks is said on load; an aux sum
# missing one of its terms is left out, not read as the heater alone (1.5 kW here).
printf 'time=t\nspeed=v\nspeed.unit=km/h\npower=p\npower.unit=kW\naux=heat + ac\naux.unit=kW\nvoltage=volts\nvoltage.unit=V\n' \
    > xdg/evbench/logformats/auxsum.evb
awk 'BEGIN { print "t,v,p,heat"; for (i = 0; i <= 100; i++) print i ",50," 10 + i % 3 "," 1 + i % 2 }' > auxpart.csv
out=$(XDG_DATA_HOME="$PWD/xdg" "$EVBENCH" -n -e "log load auxpart.csv format=auxsum; log show" 2>&1)
contains "$out" 'warning: auxpart: voltage: format auxsum names column "volts", not in the header: no voltage channel' \
    "a named column the header lacks is said on load"
contains "$out" 'warning: auxpart: aux: the header has no "ac" of format auxsum'"'"'s sum of 2 columns: no aux channel' \
    "an aux sum missing a term is said on load"
contains "$out" "aux_mean_kW          -    (no such channel)" "and is no channel, not the heater alone"
contains "$out" 'artefact aux: the header has no "ac"' "log show lists it among the artefacts"
out=$(XDG_DATA_HOME="$PWD/xdg" "$EVBENCH" -n -e "log load auxpart.csv format=auxsum; run log aux=log" 2>&1)
contains "$out" "has no aux channel" "run log aux=log refuses it rather than take the part"
# A row with more cells than the header: "1,5" in a comma file shifts the columns
# after it (here the SoC would be read as the power); refused with its line. Empty
# cells a logger leaves at the end of its rows are not.
awk 'BEGIN { print "t,v,p,s"; for (i = 0; i <= 20; i++) print i ",50," (i == 7 ? "1,5" : "10") ",80" }' > shifted.csv
out=$(XDG_DATA_HOME="$PWD/xdg" "$EVBENCH" -n -e "log load shifted.csv format=tvps" 2>&1)
contains "$out" "shifted.csv:9: 5 fields, but the header has 4: a cell holding the delimiter ',' (a decimal comma?)" \
    "a row with a cell more than the header is refused, with its line"
awk 'BEGIN { print "t,v,p,s"; for (i = 0; i <= 20; i++) print i ",50,10,80,," }' > trailing.csv
out=$(XDG_DATA_HOME="$PWD/xdg" "$EVBENCH" -n -e "log load trailing.csv format=tvps; log show" 2>&1)
contains "$out" "energy_kWh           0.0555556 kWh" "empty cells at the end of every row are not (10 kW for 20 s)"
awk 'BEGIN { print "t,v,p,s"; for (i = 0; i <= 20; i++) print i ",50," (i == 7 ? "0x10" : "10") ",80" }' > hex.csv
out=$(XDG_DATA_HOME="$PWD/xdg" "$EVBENCH" -n -e "log load hex.csv format=tvps" 2>&1)
contains "$out" 'hex.csv:9: column 3 ("p"): "0x10" is not a number' "a hexadecimal cell is not read as a number"
# A time gap is warned of with what the totals take across it: 600 s at 36 km/h and
# 10 kW at both ends are 6 km and 10 kW x 600 s = 1.667 kWh, interpolated.
awk 'BEGIN { print "t,v,p,s"; for (i = 0; i <= 100; i++) print (i > 50 ? i + 599 : i) ",36,10,80" }' > gapped.csv
out=$(XDG_DATA_HOME="$PWD/xdg" "$EVBENCH" -n -e "log load gapped.csv format=tvps" 2>&1)
contains "$out" "time: 1 gap of more than 10 s (the usual step is 1 s), up to 600.0 s, before line 53; the distance across it, 6.000 km (and 1.667 kWh), is interpolated between its ends" \
    "a gap says the distance and energy interpolated across it"
done_testing
