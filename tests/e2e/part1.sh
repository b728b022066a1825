# End-to-end tests of Part I: courses, runs, sizing, sweeps, curves and their errors.
. "$srcdir/tests/bin/testlib.sh"
cd "$TESTTMP" || exit 1

out=$(evb -e 'course use tt-mountain; course show')
contains "$out" "length      60.7250 km" "tt-mountain is the 60.725 km lap"
contains "$out" "closed_lap  yes" "tt-mountain is a closed lap"
contains "$out" "elev_max    427.5 m" "highest point of the smoothed profile"
same "$(evb -e 'run constspeed 150 km/h; result distance_km')" "60.725" \
    "without course use, runs use the default course tt-mountain"

# The shipped UDDS trace: EPA's 7.45 mi, 1369 s.
out=$(evb -e 'run cycle udds; result distance_km; result time_s')
near "$(echo "$out" | sed -n 1p)" 11.990 0.001 "run cycle udds covers 11.990 km"
same "$(echo "$out" | sed -n 2p)" "1369" "run cycle udds lasts 1369 s"
printf 'time_s,speed_mps,grade_pct\n0,10,5\n10,10,5\n' > hill.csv
same "$(evb -e 'run cycle hill.csv; result distance_km')" "0.1" "a CSV trace with a grade column"
near "$(evb -e 'run cycle hill.csv; result e_grade_kWh')" \
    "$(awk 'BEGIN { printf "%.12g", 311 * 9.81 * sin(atan2(5, 100)) * 100 / 3.6e6 }')" 1e-9 \
    "grade_pct column: m g sin(beta) x of grade energy"

# GPX: two points 0.01 degrees of latitude apart (1111.95 m), 10 m climb.
cat > t.gpx <<'GPX'
<?xml version="1.0"?>
<gpx version="1.1"><trk><trkseg>
<trkpt lat="54.00" lon="-4.5"><ele>0</ele></trkpt>
<trkpt lat="54.01" lon="-4.5"><ele>10</ele></trkpt>
</trkseg></trk></gpx>
GPX
out=$(evb -e 'set course.smooth 0; course load t.gpx; course show')
contains "$out" "length      1.1119 km" "GPX distance by haversine"
contains "$out" "climb       10.0 m" "GPX elevations"

# Size: the four results for a target time; 10 km in 5:00 is 120 km/h.
out=$(evb -e 'course flat 10; size 5:00; result avg_speed_kmh; result speed_low_kmh')
same "$(echo "$out" | sed -n 1p)" "120" "size 5:00 on 10 km is 120 km/h"
near "$(echo "$out" | sed -n 2p)" 146.3414634 1e-6 "constant-speed bound at 120/0.82 (eq. 2.60)"
v=$(evb -e 'course flat 10; size 120 km/h; result motor_power_kW')
near "$(evb -e "course flat 10; run constpower $v kW; result avg_speed_kmh")" 150 1e-4 \
    "the sized motor power averages 120/0.80 = 150 km/h"
out=$(evb -e 'course flat 10; size 120 km/h' -e 'runs')
contains "$out" "x[501] e_low[501] e_high[501] e_mean[501]" "size keeps the Fig. 2.12 series"

# Sweep: sprocket ratio against top speed (Fig. 2.9b-c).
out=$(evb -e 'sweep sprocket 3 4 0.5 run fullthrottle; runs')
contains "$out" "sweep [last] (sweep)" "sweep stores a run of kind sweep"
contains "$out" "sprocket[3] vmax_kmh[3]" "one series per swept value and per result"
same "$(evb -e 'sweep sprocket 3 4 0.5 run fullthrottle; show sprocket' | tail -1)" \
    "sprocket 3.3125" "sweep restores the parameter"
# ... and the stored runs: a point's run (size, under the command's name) does not
# replace the user's own run of that name with the last point's numbers.
out=$(evb -e 'size 137 km/h; sweep mass 250 400 50 size 137 km/h show energy_mean_kWh' \
    -e 'result energy_mean_kWh from size; runs')
near "$(echo "$out" | grep -E '^[0-9.]+$' | tail -1)" 13.83821217 1e-8 \
    "after a sweep of size, the run size is still the user's (mass 311 kg, not 400)"
same "$(echo "$out" | grep -c '^size (size)')" 1 "one run size: the user's"
same "$(evb -e 'sweep sprocket 3 4 0.5 run fullthrottle; runs' | grep -c '^fullthrottle')" 0 \
    "a sweep leaves no run of its points behind"
v1=$(evb -e 'set sprocket 3.5; run fullthrottle; result vmax_kmh')
evb -e 'sweep sprocket 3 4 0.5 run fullthrottle to sw.csv' > /dev/null
near "$(awk -F, 'NR == 3 && $1 == 3.5 { print $2 }' sw.csv)" "$v1" 1e-6 \
    "the sweep row equals the single run"

# Curves.
out=$(evb -e 'curve consumption aux=0,1500; runs')
contains "$out" "wh_per_km_aux_0W[191] wh_per_km_aux_1500W[191]" "one curve per aux load"
contains "$out" "v[191]" "speeds 10-200 km/h"
contains "$(evb -e 'curve terminal; runs')" "grade_deg[41] v_terminal[41]" "terminal curve series"

# Full throttle series and the Fig. 2.9a curves.
out=$(evb -e 'run fullthrottle 20 s; runs')
contains "$out" "t[401] x[401] v[401] a[401] i_m[401] i_b[401] v_b[401] p_b[401] p_m[401] p_drag[401] mode[401]" \
    "fullthrottle 20 s: 401 rows of every series"
contains "$out" "curve_v[201] curve_p_motor[201] curve_p_wheel[201] curve_p_drag[201]" "Fig. 2.9a curves"

# Motor efficiency map.
printf 'torque_Nm,0,3000,6000\n0,0.9,0.9,0.9\n200,0.9,0.9,0.9\n' > map.csv
a=$(evb -e 'course flat 5; set motor_map map.csv; run constspeed 80 km/h; result e_motor_loss_kWh')
b=$(evb -e 'course flat 5; set eta_m 0.9; run constspeed 80 km/h; result e_motor_loss_kWh')
same "$a" "$b" "a map of 0.9 everywhere equals eta_m 0.9"
same "$(evb -e 'course flat 5; set motor_map map.csv; run constspeed 10 km/h; result outside_map_steps')" "0" \
    "inside the map: no outside steps"
printf 'torque_Nm,0,1000\n0,0.8,0.9\n10,0.8,0.9\n' > small.csv
nout=$(evb -e 'course flat 5; set motor_map small.csv; run constspeed 80 km/h; result outside_map_steps')
[ "$nout" -gt 0 ]; ok "a map too small is reported in outside_map_steps ($nout)"

# A pack that cannot deliver (r_cell 200 mohm: R_b = 1 ohm, at most V^2/4R = 2.6 kW at
# 102 V): refused, saying where and by how much, with no energy stored; the energy
# summed with the current held at V/2R would fall as the speed rises.
out=$(evb -e 'course flat 5; set r_cell 200 mohm; run constspeed 150 km/h; results' 2>&1)
contains "$out" "run: this vehicle cannot give it: 2400 of 2400 steps ask more than the motor or pack can; the first at 0.000 km (150.0 km/h, 0.0 % grade) needs" \
    "an undeliverable demand is refused, every step counted"
contains "$out" "kW of the pack, above the 2.6" "the refusal names the pack's limit"
case "$out" in *energy_kWh*|*nan*|*inf\ *) false ;; *) true ;; esac; ok "no energy and no NaN from an infeasible pack"
# The brief's case: 1000 km/h over tt-mountain summed to less energy than 300 km/h.
out=$(evb -q -e 'run constspeed 1000 km/h' -e 'result energy_kWh' 2>&1)
contains "$out" "4858 of 4858 steps ask more than the motor or pack can" "1000 km/h is refused, even under -q"
case "$out" in *[0-9].[0-9]*kWh*|25.5*) false ;; *) true ;; esac; ok "1000 km/h gives no energy_kWh"
out=$(evb -q -e 'course flat 5; set p_motor_max 20 kW; run constspeed 150 km/h' 2>&1)
contains "$out" "kW of the motor, above p_motor_max 20 kW" "a demand beyond p_motor_max is refused"
same "$(evb -q -e 'run constspeed 100 km/h; result energy_kWh')" "5.66124282" \
    "a run within the vehicle's limits keeps its energy"

# Errors name what was expected.
out=$(evb -e 'run constspeed' 2>&1)
contains "$out" "expected a speed (150 km/h)" "run constspeed without a speed"
out=$(evb -e 'run constspeed 5 kg' 2>&1)
contains "$out" "not a unit of speed" "run constspeed with a mass"
out=$(evb -e 'run cycle nosuch' 2>&1)
contains "$out" "no file or shipped cycle \"nosuch\"" "unknown cycle"
out=$(evb -e 'course use nowhere' 2>&1)
contains "$out" "no course \"nowhere\"" "unknown course"
printf 'distance_m,elevation_m\n0,1\n10,2\n10,3\n' > bad.csv
out=$(evb -e 'course load bad.csv' 2>&1)
contains "$out" "bad.csv:4: distance 10 m does not increase" "bad course names its line"
out=$(evb -e 'set motor_map nofile.csv; run fullthrottle' 2>&1); rc=$?
same "$rc" 1 "a missing motor map fails the run"
contains "$out" "motor_map" "the error names motor_map"
out=$(evb -e 'course flat 10; size 900 km/h' 2>&1)
contains "$out" "needs more than" "an unreachable target says so"
# A unit written apart after STEP is where the command goes: say so, and how.
same "$(evb -e 'sweep mass 500 800 100 lb run fullthrottle' 2>&1)" \
    '-e:1: sweep: "lb" after STEP is a unit, not a command: write it with each number (sweep mass 500lb 800lb 100lb COMMAND...)' \
    "sweep with the unit apart: the fix, not 'unknown command'"
out=$(evb -e 'sweep sprocket 3 4 0 run fullthrottle' 2>&1)
contains "$out" "STEP must be non-zero" "sweep with step 0"
# A temperature's STEP is a difference: 18 degF is 10 K, and 10K is 10 K, not the
# absolute -7.8 or -263.15 degC (which would be refused as not leading to TO).
out=$(evb -e 'vehicle use sedan-ev; sweep aux.t_comfort 32degF 68degF 18degF run cycle udds show e_aux_kWh' 2>&1)
same "$(echo "$out" | awk 'NR > 1 { printf "%s ", $1 }')" "0 10 20 " "sweep 32degF 68degF 18degF: 0, 10, 20 degC"
out=$(evb -e 'vehicle use sedan-ev; sweep aux.t_comfort 273.15K 293.15K 10K run cycle udds show e_aux_kWh' 2>&1)
same "$(echo "$out" | awk 'NR > 1 { printf "%s ", $1 }')" "0 10 20 " "sweep 273.15K 293.15K 10K: 0, 10, 20 degC"
# (constspeed: full throttle at the default dt refuses sprockets from about 19 on,
# where one step overshoots the top speed; see tests/bad-input/fullthrottle-*.evb)
out=$(evb -e 'course flat 1; sweep sprocket 3 60 1 run constspeed 50 km/h' 2>&1)
contains "$out" "sprocket: 51 is out of range [0.1, 50]" "sweep past a bound names it"
out=$(evb -e 'course flat 0' 2>&1)
contains "$out" "expected a length > 0" "flat course of zero length"
out=$(evb -e 'course flat 10; run constpower 0.5 kW' 2>&1)
case "$out" in *nan*|*NaN*) false ;; *) true ;; esac; ok "a tiny power gives no NaN"
done_testing
