# dte train's thesis options: dte.train_soc_min (both fits) and seeds=K (mean, sd).
. "$srcdir/tests/bin/testlib.sh"
cd "$TESTTMP" || exit 1
v='vehicle use sedan-ev'
# dte train prints its table even with -q: keep the bare numbers of `result`.
num() { evb "$@" | grep -E '^[-+0-9.eE]+$'; }

# 4 discharges x 100 samples (SOC 100 .. 1 %); soc_min 5 drops the levels 5 .. 1.
out=$(num -e "$v; set dte.train_soc_min 5; dte train 4 seed=3; result observations; result observations_all; result r2_all")
same "$(echo "$out" | sed -n 1p)" 380 "train_soc_min 5 fits 4 x 95 samples"
same "$(echo "$out" | sed -n 2p)" 400 "and reports the fit on all 4 x 100"
all=$(num -e "$v; dte train 4 seed=3; result r2")
same "$(echo "$out" | sed -n 3p)" "$all" "the all-samples fit is the default training's"
out=$(evb -e "$v; dte train 4 seed=3" -e results)
case "$out" in *r2_all*) false ;; *) true ;; esac
ok "without train_soc_min there is one fit (no *_all results)"
out=$(evb -e "$v; set dte.train_soc_min 5; dte train 4 seed=3" | grep -c 'leaves out the samples at SOC <= 5 %')
same "$out" 1 "dte train says which samples it left out"

# seeds=K: seeds S .. S+K-1; the mean and sd are those of the K separate trainings
# (to the 10 digits results print with).
b3=$(num -e "$v; dte train 4 seed=3; result beta_temp")
b4=$(num -e "$v; dte train 4 seed=4; result beta_temp")
out=$(num -e "$v; dte train 4 seed=3 seeds=2; result beta_temp_mean; result beta_temp_sd; result beta_temp; result seeds")
near "$(echo "$out" | sed -n 1p)" "$(awk -v a="$b3" -v b="$b4" 'BEGIN { printf "%.12g", (a + b) / 2 }')" 2e-11 \
    "beta_temp_mean over seeds=2 is the mean of seeds 3 and 4"
near "$(echo "$out" | sed -n 2p)" "$(awk -v a="$b3" -v b="$b4" 'BEGIN { d = a - b; if (d < 0) d = -d; printf "%.12g", d / sqrt(2) }')" 2e-11 \
    "beta_temp_sd is their sample standard deviation |a - b| / sqrt 2"
same "$(echo "$out" | sed -n 3p)" "$b3" "the kept model is the first seed's"
same "$(echo "$out" | sed -n 4p)" 2 "seeds is reported"
evb -e "$v; dte train 4 seed=3 seeds=2.5" 2> err.txt
contains "$(cat err.txt)" "seeds=2.5: expected a whole number of seeds" "seeds=2.5 is refused"
evb -e "$v; set dte.train_soc_min 100" 2> err.txt
contains "$(cat err.txt)" "out of range [0, 99]" "train_soc_min 100 % would leave nothing: refused"
# Few discharges: their samples are not independent. With no more discharges than
# the 4 coefficients no std error, t or p is shown; below 20 they are flagged.
out=$(evb -e "$v; dte train 1 seed=3")
contains "$out" "(intercept)        0.728205            -          -          -" "1 discharge: the estimate without std error, t, p"
contains "$out" "warning: the 100 observations come from 1 discharge, no more than the 4 coefficients" \
    "1 discharge: the warning says why"
case "$out" in *"F statistic"*) false ;; *) true ;; esac; ok "1 discharge: no F test"
out=$(evb -e "$v; dte train 8 seed=3")
contains "$out" "warning: only 8 discharges: samples along a discharge are not independent" \
    "8 discharges: the statistics are flagged as optimistic"
case "$(evb -e "$v; dte train 20 seed=3")" in *warning*) false ;; *) true ;; esac
ok "20 discharges: no warning"
done_testing
