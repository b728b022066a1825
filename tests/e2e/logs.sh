#!/bin/sh
# Logged trips: log load/show/list on the shipped LeafSpy log and, when the project's
# shared data is beside the source tree (../shared, or $EVBENCH_SHARED), on the
# eight TUM BMW i3 trips, against the per-trip figures of its summary.csv.
. "$srcdir/tests/bin/testlib.sh"
cd "$TESTTMP" || exit 1

# The shipped LeafSpy trip: mph, ft, degF and SOC x 10000 converted (PROVENANCE:
# 143.26 km from GPS speed over the epoch stamps; the Date/Time stamps used here
# give 143.29 km), V*I energy 20.06 kWh.
out=$(evb -e 'log load logs/leafspy_2025-06-29_2109.csv as leaf; log show leaf' 2>&1)
val() { echo "$out" | sed -n "s/^$1  *\([-0-9.e]*\) .*/\1/p"; }
near "$(val distance_km)" 143.26 0.07 "LeafSpy: distance from GPS speed in mph is 143.3 km"
near "$(val energy_kWh)" 20.062 0.05 "LeafSpy: V*I energy 20.06 kWh"
near "$(val soc_start_pct)" 86.972 1e-9 "LeafSpy: SOC x 10000 read as 86.972 %"
near "$(val soc_end_pct)" 34.363 1e-9 "LeafSpy: end SOC 34.363 %"
near "$(val ambient_mean_degC)" 24.24 0.01 "LeafSpy: Ambient degF to a mean of 24.24 degC"
near "$(val aux_mean_kW)" 0.367 0.001 "LeafSpy: climate power in 250 W counts, mean 0.367 kW"
contains "$out" "format leafspy" "LeafSpy: format detected from the header"
contains "$out" "artefacts: none found" "LeafSpy: no artefacts"
out=$(evb -e 'log load logs/leafspy_2025-06-29_2109.csv as a; log load logs/leafspy_2025-06-29_2109.csv as b; log list')
same "$(echo "$out" | awk '{ print $1 }' | tr '\n' ' ')" "a *b " "log list: both names, the last marked"
out=$(evb -e 'help logs')
for f in tum-i3 leafspy teslamate ovms; do contains "$out" "$f" "help logs lists $f"; done

# A user format without C: the user's data folder's logformats/ is read too.
mkdir -p xdg/evbench/logformats
printf 'description=my logger\ntime=secs\nspeed=kph\nspeed.unit=km/h\npower=watts\npower.unit=W\n' \
    > xdg/evbench/logformats/mine.evb
printf 'secs,kph,watts\n0,36,1000\n10,36,3000\n' > mine.csv
# help logs names both folders as they are here, and the description= key.
out=$(XDG_DATA_HOME="$PWD/xdg" evb -e 'help logs')
contains "$out" "or in $PWD/xdg/evbench/logformats" "help logs names the user's format folder"
contains "$out" "description=TEXT" "help logs lists description="
contains "$out" "  mine       my logger" "help logs lists the user's format by its description"
out=$(XDG_DATA_HOME="$PWD/xdg" evb -e 'log show mine.csv' 2>&1)
contains "$out" "format mine" "a user's format file is detected"
near "$(val distance_km)" 0.1 1e-12 "user format: 10 m/s for 10 s"
near "$(val energy_kWh)" "$(awk 'BEGIN { printf "%.9g", 20000 / 3.6e6 }')" 1e-8 \
    "user format: trapezoid of the power column"

# run log drives the same backward step as run cycle: a log of the UDDS trace (a
# user format over time_s,speed_mps; no SoC, elevation or ambient) gives run
# cycle's cell energy to the last digit.
printf 'time=time_s\nspeed=speed_mps\nspeed.unit=m/s\n' > xdg/evbench/logformats/plain.evb
want=$(evb -e 'run cycle udds; result energy_kWh')
got=$(XDG_DATA_HOME="$PWD/xdg" evb -e "log load $srcdir/data/cycles/udds.csv; run log; result cell_energy_kWh")
same "$got" "$want" "run log of the UDDS trace: run cycle's energy $want kWh"
out=$(XDG_DATA_HOME="$PWD/xdg" "$EVBENCH" -n -e "log load $srcdir/data/cycles/udds.csv; run log" 2>&1)
contains "$out" "note: grade: the grade parameter (0 %): the log has no elevation" \
    "run log notes the grade it used"
contains "$out" "nothing to compare with" "run log notes a log without battery power"

# plot logpower: the recipe the help and README offer (a merge once dropped its row).
if command -v gnuplot > /dev/null; then
	out=$(evb -e 'vehicle use sedan-ev; log load logs/leafspy_2025-06-29_2109.csv; run log; set plot.terminal dumb; plot logpower' 2>&1)
	contains "$out" "logged battery power (kW)" "plot logpower draws the logged battery power"
	contains "$out" "time (s)" "plot logpower: against time"
else
	skip "plot logpower draws the logged battery power" "gnuplot missing"
	skip "plot logpower: against time" "gnuplot missing"
fi
# One trip named twice is refused; two files of one name each keep their own log
# (a reload used to free the log the command still held: garbage, a use after free).
L=$srcdir/data/logs/leafspy_2025-06-29_2109.csv
out=$(evb -e "vehicle use sedan-ev; fit cda to $L $L apply=no" 2>&1)
contains "$out" "are the same log (leafspy_2025-06-29_2109): name each trip once" \
    "fit: one trip named twice is refused"
mkdir -p twin1 twin2 && cp "$L" twin1/t.csv && cp "$L" twin2/t.csv
out=$("$EVBENCH" -n -e 'log load twin1/t.csv as x; log load twin2/t.csv as x; log show x' 2>&1)
contains "$out" "note: log x now holds twin2/t.csv (was twin1/t.csv)" "a reload under a taken name says so"
out=$(evb -e 'vehicle use sedan-ev; fit cda to twin1/t.csv twin2/t.csv apply=no' 2>&1)
contains "$out" "cda" "fit over two files of one name reads both"
! echo "$out" | grep -q '\\x'; ok "fit over two files of one name: no garbage in its messages"
# help wraps a long option description instead of cutting it
out=$(evb -e 'help run log' 2>&1)
contains "$out" "or const (aux_power)" "help run log shows aux=const (the description wraps, whole)"
# energy_err_pct is (model - log) / log of the energies printed, and the series
# along the trip end at those energies.
out=$("$EVBENCH" -n -e 'vehicle use sedan-ev; log load logs/leafspy_2025-06-29_2109.csv as leaf; run log leaf aux=log as rl; export rl.csv' 2>&1)
rv() { echo "$out" | sed -n "s/^$1  *\([-0-9.e]*\).*/\1/p" | head -1; }
em=$(rv energy_kWh); el=$(rv log_energy_kWh)
near "$el" 20.062 0.05 "run log: the log's energy is log show's 20.06 kWh"
near "$(rv energy_err_pct)" "$(awk -v m="$em" -v l="$el" 'BEGIN { printf "%.10g", (m - l) / l * 100 }')" 1e-6 \
    "run log: energy_err_pct = (energy_kWh - log_energy_kWh) / log_energy_kWh"
last=$(tail -1 rl.csv)
near "$(echo "$last" | cut -d, -f7)" "$el" 1e-6 "run log: series e_b_log ends at log_energy_kWh"
near "$(echo "$last" | cut -d, -f6)" "$em" 1e-6 "run log: series e_b ends at energy_kWh"
same "$(head -1 rl.csv)" "t (s),x (km),v (km/h),p_b (kW),p_b_log (kW),e_b (kWh),e_b_log (kWh),p_aux (kW),soc (%),soc_log (%)" \
    "run log: series along the trip"
same "$(wc -l < rl.csv | tr -d ' ')" 965 "run log: one row per sample (964) and the header"

# dte replay: a trip at a constant 36 km/h and 5 kW uses 138.9 Wh/km throughout, so
# once the running average has 1 km behind it, it is the rest of the trip's exactly
# (no over- or underestimate in the middle and end thirds); the key-on error of the
# future consumption is x_f / (x_f + e) - 1.
awk 'BEGIN { print "secs,kph,watts"; for (i = 0; i <= 2000; i++) print i ",36,5000" }' > const.csv
out=$(XDG_DATA_HOME="$PWD/xdg" evb -e 'vehicle use sedan-ev; dte replay const.csv' \
    -e 'result log_wh_per_km; result over_running_middle_km; result under_running_end_km; result over_1km_end_km; result keyon_err_long_km; result keyon_pf_err_long_pct; result distance_km')
r() { echo "$out" | tail -7 | sed -n "$1p"; }	# the 7 results after the table
contains "$out" "dte replay of log const (mine): 20.00 km, 2.778 kWh logged (138.9 Wh/km)" \
    "dte replay: the trip's distance and logged energy"
near "$(r 1)" 138.8888889 1e-6 "dte replay: 5 kW at 10 m/s is 138.9 Wh/km"
near "$(r 2)" 0 1e-9 "dte replay: running average exact in the middle third"
near "$(r 3)" 0 1e-9 "dte replay: running average exact in the end third"
near "$(r 4)" 0 1e-9 "dte replay: 1 km average exact in the end third"
near "$(r 6)" "$(awk -v e="$(r 5)" 'BEGIN { printf "%.10g", (20 / (20 + e) - 1) * 100 }')" 1e-6 \
    "dte replay: key-on p_f error from the key-on DTE error"
same "$(r 7)" 20 "dte replay: 20 km"
case "$out" in *"consumption was 0 or less"*) false ;; *) true ;; esac
ok "dte replay: no unbounded-DTE warning on a trip that never gives energy back"
# The same trip giving back 2 kW from 10 to 12 km (a regenerating descent): the
# last km's energy is 0 or less from x = 10 + 5/7 km to 12 + 2/7 km, 15 of the
# 200 points at 100 m, where the 1 km average's DTE is e / 1e-3 J/m. Said, not
# left as a 2-million-km over-estimate without comment.
awk 'BEGIN { print "secs,kph,watts"; for (i = 0; i <= 2000; i++)
    print i ",36," ((i >= 1000 && i < 1200) ? -2000 : 5000) }' > regen.csv
out=$(XDG_DATA_HOME="$PWD/xdg" "$EVBENCH" -n -e 'vehicle use sedan-ev; dte replay regen.csv' 2>&1)
contains "$out" "warning: 1km: at 15 of 200 points the estimated consumption was 0 or less" \
    "dte replay: the 1 km average's unbounded points are counted and warned"
[ "$(echo "$out" | grep -c 'consumption was 0 or less')" = 1 ]
ok "dte replay: only the 1 km average is warned of (the others stay positive)"

# markov build takes logs: a loaded log by name, or a file a log format reads. The
# LeafSpy trip's 5.2 s steps are gaps under markov.max_gap 10 s: one piece of its
# 5024 s at 1 Hz (5025 samples).
out=$(evb -e 'log load logs/leafspy_2025-06-29_2109.csv as leaf; set markov.max_gap 10; markov build leaf; markov show' 2>&1)
contains "$out" "markov model from 1 file: 1 pieces, 5025 s" "markov build from a loaded log"
out=$("$EVBENCH" -n -e "set markov.max_gap 10; markov build $srcdir/data/logs/leafspy_2025-06-29_2109.csv" 2>&1)
contains "$out" "the speed of log leafspy_2025-06-29_2109 (format leafspy)" \
    "markov build reads a LeafSpy file through its log format (mph)"

# A format may declare the vehicle its logs come from; run log, dte replay and fit
# then warn, naming both, when the current vehicle is another (the default racing
# motorcycle against a sedan's log), and say vehicle_matches_log. A modelled energy
# more than 30 % off the logged one is flagged too.
printf 'time=sec\nspeed=kmh\nspeed.unit=km/h\npower=pw\npower.unit=W\nvehicle=sedan-ev\n' \
    > xdg/evbench/logformats/sedanlog.evb
awk 'BEGIN { print "sec,kmh,pw"; for (i = 0; i <= 600; i++) print i ",36,40000" }' > sed.csv
X() { XDG_DATA_HOME="$PWD/xdg" evb "$@" 2>&1; }
out=$(X -e 'run log sed.csv; result vehicle_matches_log')
contains "$out" "warning: log sed (format sedanlog) comes from vehicle sedan-ev, the current vehicle is ttzero2011: these figures are for another car (vehicle use sedan-ev)" \
    "run log: a log of another vehicle is warned, naming both"
same "$(echo "$out" | tail -1)" 0 "run log: vehicle_matches_log 0"
out=$(X -e 'vehicle use sedan-ev; run log sed.csv; result vehicle_matches_log')
case "$out" in *"comes from vehicle"*) false ;; *) true ;; esac
ok "run log: no vehicle warning on the logged vehicle"
same "$(echo "$out" | tail -1)" 1 "run log: vehicle_matches_log 1"
contains "$out" "off the logged one (more than 30 %): check the vehicle's parameters" \
    "run log: 40 kW at 36 km/h is far beyond the sedan's model: flagged"
out=$(X -e 'dte replay sed.csv; result vehicle_matches_log')
contains "$out" "comes from vehicle sedan-ev, the current vehicle is ttzero2011" "dte replay warns too"
same "$(echo "$out" | tail -1)" 0 "dte replay: vehicle_matches_log 0"
out=$(X -e 'log load sed.csv as a; log load sed.csv as b; fit aux_power to a b apply=no; result vehicle_matches_log')
contains "$out" "warning: log a (format sedanlog) and 1 more come from vehicle sedan-ev" \
    "fit: one warning for the logs of another vehicle"
# fit completes the fittable parameters and "to", then files and logs; its LOG
# arguments go through the central pattern expansion (a glob of any length).
out=$("$EVBENCH" --complete='fit c')
same "$(echo $out)" "cda crr crr.per_degc" "fit c<Tab>: the fittable parameters"
out=$("$EVBENCH" --complete='fit ')
contains "$(echo $out)" "aux.t_comfort mass loss_kc loss_ki loss_kw loss_c to apply=" "fit <Tab>: every fittable parameter, and to"
case "$out" in *"(files)"*|*rho*) false ;; *) true ;; esac
ok "fit <Tab>: no files and no unfittable parameter before to"
contains "$("$EVBENCH" --complete='fit cda to ')" "(files)" "fit cda to <Tab>: files after to"
cp sed.csv sedb.csv; cp sed.csv sedc.csv
out=$(X -e 'vehicle use sedan-ev; fit aux_power to sed*.csv apply=no; result trips')
same "$(echo "$out" | tail -1)" 3 "fit ... to sed*.csv: the pattern gives the 3 logs"
out=$(X -e 'fit aux_power to nosuch*.csv')
contains "$out" "no file matches nosuch*.csv" "fit: a pattern matching nothing is refused"
# dte train logs=: the regression trained on logged trips (Sec. 8.4 with real
# drives), refused when there are too few of them or they cannot fill the history.
out=$(X -e 'dte train logs=sed.csv,sedb.csv')
contains "$out" "dte train: training on logs needs at least 3 trips (300 samples, one per 1 % of each trip's energy), got 2" \
    "dte train logs=: two trips refused, saying how many are needed"
out=$(X -e 'dte train logs=sed.csv,sedb.csv,sedc.csv')
contains "$out" "the history logs cover 18.0 km, the long-term window (dte.long_window) is 300.0 km: set dte.long_window 18.0 km or less" \
    "dte train logs=: a history shorter than the long-term window refused"
out=$(X -e 'dte train history=sed.csv')
contains "$out" "history= goes with logs=" "dte train: history= alone refused"
out=$(X -e 'dte train 5 logs=sed.csv,sedb.csv,sedc.csv')
contains "$out" "logs=: N, temps=, seed= and seeds= are for simulated training" \
    "dte train: logs= with N refused"
# One trip named twice would count its samples twice (narrower standard errors).
out=$(X -e 'log load sed.csv as s1; dte train logs=s1,sedb.csv,sed.csv')
contains "$out" "sed.csv is named twice (log s1): name each trip once" \
    "dte train logs=: a trip named twice is refused, by name and file alike"
out=$(X -e 'dte train logs=sed.csv,sedb.csv,sedc.csv history=sedb.csv,sedb.csv')
contains "$out" "sedb.csv is named twice" "dte train history=: likewise"
out=$(X -e 'dte train logs=sed.csv,nosuch.csv,sedc.csv')
contains "$out" "nosuch" "dte train logs=: a missing log named"
# logs= and history= expand patterns like every file argument (args_expand_files).
out=$(X -e 'dte train logs=sed*.csv')
contains "$out" "the history logs cover 18.0 km" "dte train logs=sed*.csv: the pattern gives the 3 logs (3 x 6 km)"
out=$(X -e 'dte train logs=sed.csv,sedb.csv history=sed?.csv')
contains "$out" "at least 3 trips" "logs= without a pattern is left as written (2 trips)"
out=$(X -e 'dte train logs=sed.csv,nosuch*.csv,sedc.csv')
contains "$out" "no file matches nosuch*.csv (in logs)" "logs=: a pattern matching nothing is refused, named"
out=$(X -e 'dte train logs=sed.csv,sedb.csv,sedc.csv history=zz*.csv')
contains "$out" "no file matches zz*.csv (in history)" "history=: likewise"
out=$(X -e 'log load mine.csv; run log mine; results')
case "$out" in *vehicle_matches_log*) false ;; *) true ;; esac
ok "run log: no vehicle_matches_log when the format declares none"

shared=$(shared_root data/logs/summary.csv) && shared=$shared/data/logs
if [ -z "$shared" ]; then
	skip "TUM trips reproduce summary.csv" "no shared data beside the source (set EVBENCH_SHARED)"
	done_testing
	exit
fi
# summary.csv columns: 3 file, 11 distance_km, 21 battery_energy_VI_kWh, 22 Wh_per_km
# (the TUM rows hold no quoted commas before column 22).
grep '^TUM' "$shared/summary.csv" | cut -d, -f3,11,21,22 > tum.txt
ntrips=0
while IFS=, read -r file dist energy whkm; do
	ntrips=$((ntrips + 1))
	out=$(evb -e "log show $shared/$file" 2>&1)
	t=$(basename "$file" .csv)
	near "$(val distance_km)" "$dist" "$(awk -v w="$dist" 'BEGIN { print 0.005 * w }')" \
	    "$t: distance $dist km within 0.5 %"
	near "$(val energy_kWh)" "$energy" "$(awk -v w="$energy" 'BEGIN { print 0.005 * w }')" \
	    "$t: V*I energy $energy kWh within 0.5 %"
	near "$(val wh_per_km)" "$whkm" "$(awk -v w="$whkm" 'BEGIN { print 0.005 * w }')" \
	    "$t: $whkm Wh/km within 0.5 %"
	rl=$(evb -e "vehicle use i3-tum; log load $shared/$file; run log aux=log; result log_energy_kWh; result energy_err_pct" 2>&1)
	case "$rl" in *"comes from vehicle"*) false ;; *) true ;; esac
	ok "$t: no vehicle warning on i3-tum, the vehicle its format declares"
	rl=$(echo "$rl" | grep -v '^warning:')
	near "$(echo "$rl" | sed -n 1p)" "$energy" "$(awk -v w="$energy" 'BEGIN { print 0.005 * w }')" \
	    "$t: run log compares with the logged $energy kWh"
	err=$(echo "$rl" | sed -n 2p)
	# (the fitted i3-tum: 0.2 to 8 %, except B13, a 2.8 km cold start at -3 degC: +32 %)
	near "$err" 0 35 "$t: run log on i3-tum within 35 % with aux=log ($err %)"
	echo "# $t i3-tum aux=log energy_err_pct $err"
	rp=$(evb -e "vehicle use i3-tum; dte replay $shared/$file; result log_energy_kWh; result mae_regr_km" 2>&1)
	near "$(echo "$rp" | tail -2 | head -1)" "$energy" "$(awk -v w="$energy" 'BEGIN { print 0.005 * w }')" \
	    "$t: dte replay on the logged $energy kWh"
	echo "# $t dte replay mae_regr_km $(echo "$rp" | tail -1)"
	case $t in
	TripA04) out=$("$EVBENCH" -n -e "log load $shared/$file; run log" 2>&1)
	    contains "$out" "grade: the grade parameter (0 %): the elevation is frozen" \
	    "A04: run log does not take grades from the frozen elevation"
	    out=$(evb -e "log show $shared/$file")
	    contains "$out" "artefact elevation: frozen at 582 m over the whole trip (lines 2-4125" \
	    "A04: frozen elevation flagged with its lines" ;;
	TripB13) contains "$out" "artefact soc: 13 empty cells (lines 3534-3546)" \
	    "B13: the 13 empty SoC cells flagged with their lines" ;;
	TripA17) contains "$out" "artefact aux: 24 pulses up to" "A17: heater pulses flagged" ;;
	TripB37) contains "$out" "ambient_mean_degC    -3.27" "B37: mean ambient -3.27 degC" ;;
	esac
done < tum.txt
same "$ntrips" 8 "eight TUM trips checked"

# The regression trained on six logged trips (history from them too, the long-term
# window set to 50 km, what they cover), then replayed on the two held out: the
# log-trained regression's key-on error of B13 (+0.035 km) and B37 (-1.37 km), MAE
# 0.22 and 1.22 km (the simulated training on i3-tum: 0.29 and 1.44 km).
ld=""; for t in A01 A04 A17 A32 B13 B29 B32 B37; do ld="$ld log load $shared/bmw_i3_tum/Trip$t.csv;"; done
out=$("$EVBENCH" -n -e "vehicle use i3-tum; $ld set dte.long_window 50 km" \
    -e 'dte train logs=TripA01,TripA04,TripA17,TripA32,TripB29,TripB32; result observations' \
    -e 'dte replay TripB13; result mae_regr_km; dte replay TripB37; result mae_regr_km' 2>&1)
contains "$out" "trained on 6 logged trips at 2.2..30.8 degC, history 50.0 km from 6 logged trips" \
    "dte train logs=: six TUM trips, 2.2 to 30.8 degC"
contains "$out" "observations 600," "dte train logs=: 100 samples per trip"
r=$(echo "$out" | grep -v '^warning' | grep '^[0-9.-]*$')
same "$(echo "$r" | sed -n 1p)" 600 "dte train logs=: result observations 600"
near "$(echo "$r" | sed -n 2p)" 0.2185 0.001 "held-out B13: regression MAE 0.219 km"
near "$(echo "$r" | sed -n 3p)" 1.2170 0.001 "held-out B37: regression MAE 1.217 km"
contains "$out" "history (50 km of 6 logged trips)" "dte replay says its history is logged"

# A log-trained model says so: saved with its trips, loaded back in a new session.
out=$("$EVBENCH" -n -e "vehicle use i3-tum; $ld set dte.long_window 50 km" \
    -e 'dte train logs=TripA01,TripA04,TripA17 history=TripA32,TripB29; dte save logmodel.dte' 2>&1)
contains "$(cat logmodel.dte)" "origin logs
train_log TripA01
train_log TripA04
train_log TripA17
history_log TripA32
history_log TripB29" "dte save records the training and history trips"
out=$("$EVBENCH" -n -e 'vehicle use i3-tum; dte load logmodel.dte; dte show; result trained_on_logs; result train_logs; result history_logs' 2>&1)
contains "$out" "trained on: 3 logged trips (TripA01, TripA04, TripA17), history from 2 (TripA32, TripB29)" \
    "dte load and dte show say which logs trained the model"
same "$(echo "$out" | grep -c '^trained on: 3 logged trips')" 2 "both of them"
same "$(echo "$out" | tail -3 | tr '\n' ' ')" "1 3 2 " "dte show results: trained_on_logs 1, 3 trips, 2 of history"
# The same training from patterns: logs= and history= expand them to the files.
tum=$shared/bmw_i3_tum
out=$("$EVBENCH" -n -e "vehicle use i3-tum; set dte.long_window 50 km" \
    -e "dte train logs=$tum/TripA0*.csv,$tum/TripA17.csv history=$tum/TripA32.csv,$tum/TripB2?.csv; result beta_temp; dte show" 2>&1)
contains "$out" "trained on: 3 logged trips ($tum/TripA01.csv, $tum/TripA04.csv, $tum/TripA17.csv), history from 2 ($tum/TripA32.csv, $tum/TripB29.csv)" \
    "logs=TripA0*.csv: the pattern's files, in name order, are what the model records"
done_testing
