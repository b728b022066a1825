# End-to-end tests of issue 19: course geometry, lap, strategy and their errors.
. "$srcdir/tests/bin/testlib.sh"
cd "$TESTTMP" || exit 1

out=$(evb -e 'course use tt-mountain; course show')
contains "$out" "turning     -360.0 deg over the lap" "the TT track turns once, clockwise"
contains "$out" "unresolved  4 vertices" "under-resolved corners are counted, not hidden"
contains "$out" "at 12.409 km: -54 deg, half-chord 72 m" "Ballacraine is listed as under-resolved"
contains "$out" "sector 4    39.503 km Ramsey Hairpin - Bungalow" "the shipped sectors"

# A 200 m straight, a left-hander of R = 50 m over a quarter circle, a straight.
printf 'type,length_m,radius_m\nstraight,200,0\nleft,78.53981633974483,50\nstraight,300,0\n' > seg.csv
out=$(evb -e 'course load seg.csv; course show')
contains "$out" "tightest    radius 50.0 m" "segment table: the radius is exact"
# A whole circle of R = 50 m: the lean limit sqrt(g R tan 48 deg) is the top speed.
printf 'type,length_m,radius_m\nleft,314.1592653589793,50\n' > circle.csv
near "$(evb -e 'course load circle.csv; lap; result vmax_kmh')" \
    "$(awk 'BEGIN { printf "%.12g", 3.6 * sqrt(9.81 * 50 * sin(48 * atan2(1, 1) / 45) / cos(48 * atan2(1, 1) / 45)) }')" \
    1e-6 "circle: the top speed is sqrt(g R tan lean_max_deg)"

printf 'distance_m,max_speed\n100,50\n' > bare.csv
same "$(evb -e 'course load seg.csv; course caps bare.csv' 2>&1)" \
    "-e:1: course: bare.csv: expected columns distance_m,max_speed_kmh (or max_speed_mps); max_speed alone does not say its unit" \
    "a speed cap without a unit is refused"
printf 'distance_m,max_speed_kmh\n9000,50\n' > far.csv
contains "$(evb -e 'course load seg.csv; course caps far.csv' 2>&1)" \
    "far.csv:2: distance_m 9000 is not on the course" "a cap off the course names its row"
printf 'type,length_m,radius_m\nleft,10,\n' > bad.csv
contains "$(evb -e 'course load bad.csv' 2>&1)" "bad.csv:2: column radius_m" \
    "a corner without a radius names row and column"
same "$(evb -e 'lap 3' 2>&1)" "-e:1: lap: too many arguments; usage: lap [power=P] [as NAME]" "lap takes no words"
contains "$(evb -e 'course flat 5; lap power=0kW' 2>&1)" "expected a motor power > 0" \
    "a zero power cap is refused"
contains "$(evb -e 'course flat 5; strategy energy=0.01kWh' 2>&1)" "infeasible: the budget is 0.010 kWh" \
    "an infeasible budget says so"
contains "$(evb -e 'course flat 5; strategy energy=0.01kWh' 2>&1)" "kWh missing" \
    "... and how much energy is missing"
contains "$(evb -e 'course flat 5; strategy' 2>&1)" "full power fits" "the pack covers a 5 km lap"
# strategy sprocket: a run of its own kind, sprocket (sweep's kind is sweep's), drawn by
# plot sprocket; its best lap is the strategy at that ratio.
sp=$(evb -e 'course flat 5; strategy sprocket 3 4 0.5; runs; result best_sprocket; result best_lap_time_s; plot sprocket to sp.gp' 2>&1)
contains "$sp" "sprocket [last] (sprocket): 2 results, series: sprocket[3] lap_time_s[3] cap_kW[3] energy_kWh[3]" \
    "strategy sprocket makes a sprocket run"
same "$(echo "$sp" | sed -n 's/^best sprocket \([0-9.]*\):.*/\1/p')" "3" "on the flat the lowest ratio is fastest"
near "$(echo "$sp" | tail -n 2 | tail -n 1)" \
    "$(evb -e 'course flat 5; set sprocket 3; strategy; result time_single_s' | tail -n 1)" 1e-9 \
    "best_lap_time_s is the strategy's lap at that ratio"
contains "$(cat sp.gp)" "Sweep of sprocket: ttzero2011 (run sprocket)" "plot sprocket draws it"
# A ratio or budget whose full-power lap fits needs no cap: the tables say none, not
# a cap of 0.00 kW (which would be no power at all); the series keeps 0.
out=$(evb -e 'course flat 5; strategy sprocket 3 4 0.5 energy=50' 2>&1)
same "$(echo "$out" | awk -F'\t' 'NR > 1 && NF == 4 { printf "%s ", $3 }')" "none none none " \
    "strategy sprocket: an uncapped ratio's cap is none"
out=$(evb -e 'course flat 5; strategy curve 0.3 0.9 0.3; export budget.csv' 2>&1)
same "$(echo "$out" | awk -F'\t' '$1 == 0.9 { print $4 }')" "none" "strategy curve: a budget the full-power lap fits: none"
awk -F'\t' '$1 == 0.3 { exit !($4 > 0) }' <<EOT
$out
EOT
ok "strategy curve: a tight budget's cap is a number"
same "$(tail -1 budget.csv | awk -F, '{ print $NF }')" "0" "the series keeps 0 for no cap"
contains "$(evb -e 'course flat 5; strategy sprocket 3 4 0.5; plot sweep' 2>&1)" "plot: sweep: no sweep run" \
    "plot sweep is for sweep's runs"
done_testing
