# The result schemas beside their producers: help results KIND prints one, every
# result of a real run is in it (tests run with EVBENCH_CHECK_RESULTS=1, which
# refuses a run with an undeclared result), and an unknown kind is refused.
. "$srcdir/tests/bin/testlib.sh"
cd "$TESTTMP" || exit 1
same "$EVBENCH_CHECK_RESULTS" "1" "the suite checks results against their schemas"
h=$(evb -e 'help results size')
contains "$h" "results of size runs: motor power and energy sizing" "help results size has a title"
contains "$h" "motor_power_kW             kW     the constant motor power whose average is the target" \
    "and a row per result: name, unit, help"
# Every result a size run sets is listed (exactly, by name).
missing=
for r in $(evb -e 'size 137 km/h; results' | awk '{print $1}'); do
	echo "$h" | grep -q "^  $r " || missing="$missing $r"
done
same "$missing" "" "every result of size 137 km/h is in its schema"
hl=$(evb -e 'help results lap')
contains "$hl" "sector*_s" "a lap's per-sector results are one row with *"
same "$(evb -e 'lap; results' | grep -c '^sector[0-9]*_s ')" "6" "the course's six sectors set sectorN_s"
contains "$(evb -e 'help results dte')" "keyon_err_*_km" "dte run's per-estimator results are one row with *"
same "$(evb -e 'vehicle use sedan-ev; set dte.train_n 4; dte run seed=3; result model_vehicle_match' | tail -n 1)" "1" \
    "a dte run passes its schema check (every result declared)"
contains "$(evb -e 'help results nosuch' 2>&1)" 'no result schema for "nosuch" runs; declared for: fullthrottle, constspeed, constpower, cycle, log, consumption, terminal, vstar, size, lap, dte, discharge, reach, profile, tpm, compare, import, dtetrain, dtestudy, dteshard, errcurve, dtescore, dteadapt, fit, auxfit, sweep, strategy, sprocket, budget, course' \
    "an unknown kind is refused, naming the kinds with a schema"
# The Part I runs, curves, vstar, generate and discharge pass the check (it refuses an undeclared
# result), and help results names each of their results.
for c in 'fullthrottle:run fullthrottle' 'constspeed:run constspeed 100 km/h' \
    'constpower:run constpower 20 kW' 'cycle:run cycle udds' \
    'consumption:curve consumption' 'terminal:curve terminal' 'vstar:vehicle use sedan-ev; vstar temp=-5' \
    'profile:generate 600 s' 'discharge:vehicle use sedan-ev; discharge seed=2'; do
	k=${c%%:*} cmd=${c#*:}
	out=$(evb -e "$cmd; results" 2>&1); rc=$?
	same "$rc" "0" "$cmd passes the schema check"
	contains "$(evb -e "help results $k")" "results of $k runs:" "help results $k has a title"
done
for k in tpm compare import; do
	contains "$(evb -e "help results $k")" "results of $k runs:" "help results $k has a title"
done
contains "$(evb -e 'help results fullthrottle')" "t_0_*_s" "the 0-to-speed times are one row with *"
# Without the check a user's run is never refused for a schema omission.
EVBENCH_CHECK_RESULTS= evb -e 'size 137 km/h' > /dev/null; ok "size runs with the check off too"
done_testing
