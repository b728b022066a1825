# End-to-end tests of discharge and dte: errcurve, seeds, save/load, threads, errors.
. "$srcdir/tests/bin/testlib.sh"
cd "$TESTTMP" || exit 1
# A cycle mix of three of the shipped cycles (the mix takes every one it finds).
mkdir cycles3 && for c in udds hwfet us06; do ln -s "$srcdir/data/cycles/$c.csv" cycles3/; done
pre="vehicle use sedan-ev; set dte.source cycles; set dte.cycle_dir $TESTTMP/cycles3"

near "$(evb -e "dte errcurve; result e_dte_at_minus30_pct" | tail -n 1)" 42.857142857 1e-6 "eq. 7.15 at -30 %"
near "$(evb -e "dte errcurve; result e_dte_at_plus30_pct" | tail -n 1)" -23.076923077 1e-6 "eq. 7.15 at +30 %"

out=$(evb -e "$pre; discharge temp=0 seed=5; result soc_end_pct; result energy_kWh; result usable_energy_kWh" | tail -n 3)
set -- $out
near "$1" 5 0.02 "charge-counted SOC ends at soc_min 5 %"
near "$2" "$3" 1e-6 "integrated battery energy = usable energy"
d0=$(evb -e "$pre; discharge temp=0 seed=5; result distance_km" | tail -n 1)
d20=$(evb -e "$pre; discharge temp=20 seed=5; result distance_km" | tail -n 1)
awk -v a="$d0" -v b="$d20" 'BEGIN { exit !(a < 0.9 * b) }'; ok "heating at 0 degC costs range ($d0 vs $d20 km)"
same "$(evb -e "$pre; discharge seed=5; result distance_km" | tail -n 1)" \
    "$(evb -e "$pre; dte train 10 seed=1; dte run seed=5; result distance_km" | tail -n 1)" \
    "discharge seed=N is the discharge dte run seed=N evaluates"
same "$(evb -e "$pre; set threads 1; dte train 10 seed=4; results")" \
    "$(evb -e "$pre; set threads 2; dte train 10 seed=4; results")" "train: same results on 1 and 2 threads"
evb -e "$pre; dte train 16 temps=0:22 seed=2; dte save m.dte" > /dev/null
evb -e "$pre; dte train 16 temps=0:22 seed=2; dte run seed=3 temp=10; results" | sed '1,/^Cook/d' > a.txt
evb -e "$pre; dte load m.dte; dte run seed=3 temp=10; results" > b.txt
cmp -s a.txt b.txt; ok "a saved and loaded model gives the identical dte run"
contains "$(cat a.txt)" "keyon_err_regr_km" "dte run reports key-on errors"
evb -e "$pre; dte train 5 seed=1; dte save small.dte; dte load small.dte"; ok "a tiny fit (p-values underflow) still round-trips"
s1=$(evb -e "$pre; set threads 1; dte load m.dte; dte study 30 seed=7; results")
s2=$(evb -e "$pre; set threads 2; dte load m.dte; dte study 30 seed=7; results")
same "$s1" "$s2" "dte study: identical results on 1 and 2 threads"
contains "$s1" "paired_t_p" "study reports the paired t-test"
r0=$(evb -e "$pre; dte load m.dte; dte study 30 seed=7; result keyon_abs_err_regr_km" | tail -n 1)
rn=$(evb -e "$pre; dte load m.dte; set dte.noise_speed 15 km/h; dte study 30 seed=7; result keyon_abs_err_regr_km" | tail -n 1)
awk -v a="$r0" -v b="$rn" 'BEGIN { exit !(b > a) }'; ok "forecast noise on the future speed raises the regression error ($r0 -> $rn km)"
contains "$("$EVBENCH" -n -e "$pre; dte study 3 seed=1" 2>&1)" "training with the defaults first" \
    "study trains first when there is no model"
out=$(evb -e "$pre; dte study 1" 2>&1)
contains "$out" "expected 2 to 100000000 discharges" "study N=1 refused"
out=$(evb -e "$pre; dte train 5 temps=5" 2>&1)
contains "$out" "expected LO:HI" "temps without a colon refused"
out=$(evb -e "discharge temp=100" 2>&1)
contains "$out" "[-40, 60] degC" "absurd temperature refused"
out=$(evb -e "dte load nosuch.dte" 2>&1)
contains "$out" "nosuch.dte" "missing model file named"
sed 's/^beta .*/beta 1 2 x 4/' m.dte > bad.dte
out=$(evb -e "dte load bad.dte" 2>&1)
contains "$out" "bad.dte:" "malformed model names the line"
out=$(evb -e "dte save x.dte" 2>&1)
contains "$out" "no trained model" "save without a model refused"
out=$(evb -e "set dte.source cycles; set dte.cycle_dir /nonexistent; discharge" 2>&1)
contains "$out" "need at least one city and one highway" "missing cycles explained"
# The default source is the Markov generator.
contains "$(evb -e "vehicle use sedan-ev; discharge seed=3")" "(seed 3, markov)" "discharges use the Markov generator by default"
m1=$(evb -e "vehicle use sedan-ev; set threads 1; dte train 6 seed=2; dte study 12 seed=5; results")
m2=$(evb -e "vehicle use sedan-ev; set threads 2; dte train 6 seed=2; dte study 12 seed=5; results")
same "$m1" "$m2" "Markov source: identical train and study on 1 and 2 threads"
done_testing
