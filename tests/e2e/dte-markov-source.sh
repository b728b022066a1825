# The Markov source inside dte reads the generator's parameters (markov.tol,
# markov.segment) through markov_conf_init, as generate does; shards record them and
# dte merge refuses shards made with different ones, naming the setting.
. "$srcdir/tests/bin/testlib.sh"
mkdir -p "$TESTTMP/dte-markov" && cd "$TESTTMP/dte-markov" || exit 1
pre="vehicle use sedan-ev; set dte.train_n 4"
d1=$(evb -e "$pre; dte run seed=5; result distance_km" | tail -n 1)
d2=$(evb -e "$pre; set markov.tol 0.1; dte run seed=5; result distance_km" | tail -n 1)
same "$d2" "$d1" "markov.tol at its default (0.1) changes nothing"
d3=$(evb -e "$pre; set markov.tol 0.3; dte run seed=5; result distance_km" | tail -n 1)
[ -n "$d3" ] && [ "$d3" != "$d1" ]; ok "markov.tol 0.3 gives another profile in dte run ($d1 -> $d3 km)"
d4=$(evb -e "$pre; set markov.segment 2 min; dte run seed=5; result distance_km" | tail -n 1)
[ -n "$d4" ] && [ "$d4" != "$d1" ]; ok "markov.segment 2 min gives another profile ($d1 -> $d4 km)"
# discharge and dte run evaluate the same profile for the same seed and tol.
same "$(evb -e "$pre; set markov.tol 0.3; discharge seed=5; result distance_km" | tail -n 1)" "$d3" \
    "discharge seed=5 uses the same markov.tol"
# The profile: the speed series of a dte run differs sample by sample.
evb -e "$pre; dte run seed=5 as a; export a.csv from a" > /dev/null
evb -e "$pre; set markov.tol 0.3; dte run seed=5 as b; export b.csv from b" > /dev/null
cmp -s a.csv b.csv; [ $? -ne 0 ]; ok "the generated profile (exported series) differs"

# Shards record the generator's settings and refuse to mix them.
evb -e "$pre; dte train 4 seed=2; dte save m.dte" > /dev/null
evb -e "$pre; dte load m.dte; dte study 6 seed=3 shard=0/2 out=s0.dte" > /dev/null
evb -e "$pre; dte load m.dte; set markov.tol 0.3; dte study 6 seed=3 shard=1/2 out=s1.dte" > /dev/null 2>&1
same "$(sed -n 's/^param markov.tol //p' s0.dte) $(sed -n 's/^param markov.tol //p' s1.dte)" "0.1 0.3" \
    "each shard records markov.tol"
grep -q '^param markov.segment 10 min$' s0.dte; ok "and markov.segment"
out=$(evb -e "dte merge s0.dte s1.dte" 2>&1)
contains "$out" "different settings: markov.tol (0.3 vs 0.1)" "dte merge refuses a shard of another markov.tol, naming it"
evb -e "$pre; dte load m.dte; dte study 6 seed=3 shard=1/2 out=s1b.dte" > /dev/null
evb -e "dte merge s0.dte s1b.dte" > /dev/null; ok "with the same markov.tol they merge"
# With the cycle mix the generator's settings change nothing and are not recorded.
evb -e "$pre; set dte.source cycles; dte study 4 seed=3 shard=0/2 out=c0.dte" > /dev/null 2>&1
grep -q '^param markov.tol' c0.dte; [ $? -ne 0 ]; ok "a cycle-mix shard does not record markov.tol"
# The model remembers the tol it was trained with.
out=$(evb -e "$pre; dte load m.dte; set markov.tol 0.3; dte study 3 seed=1; result model_vehicle_match" 2>&1)
contains "$out" "markov.tol (0.1 vs 0.3)" "a model trained at another markov.tol says so"
done_testing
