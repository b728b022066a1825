# End-to-end tests of dte study shards and dte merge (merge(shards) == one study), and
# of Ctrl-C during a long study (stops it, keeps the session, leaves no shard file).
. "$srcdir/tests/bin/testlib.sh"
mkdir -p "$TESTTMP/dte-shard" && cd "$TESTTMP/dte-shard" || exit 1
pre="vehicle use sedan-ev"
evb -e "$pre; dte train 6 seed=2; dte save m.dte" > /dev/null; ok "a small model trained and saved"

# N=40 in K=3 shards (14, 13, 13 discharges), each shard on one thread, the single
# run on two: every result and per-discharge series value must be the same bits.
for i in 0 1 2; do
	evb -e "$pre; set threads 1; dte load m.dte; dte study 40 seed=7 shard=$i/3 out=s$i.dte" > out$i.txt
done
ok "three shards written"
contains "$(cat out1.txt)" "discharges 13..25 (13 of 40" "shard 1/3 of 40 is discharges 13..25"
same "$(grep -c '^r ' s0.dte) $(grep -c '^r ' s1.dte) $(grep -c '^r ' s2.dte)" "13 13 14" \
    "one record line per discharge in each shard"
evb -e "set threads 2; dte load m.dte; $pre; dte study 40 seed=7 as one; export results one.csv from one; export one-s.csv from one" > /dev/null
evb -e "dte merge s2.dte s0.dte s1.dte as m; export results merged.csv from m; export merged-s.csv from m" > /dev/null
# model_vehicle_match compares a model with the session's vehicle, and this merge runs
# in a session without $pre (dte-model-vehicle.sh tests it): every other result.
grep -v '^model_vehicle_match,' one.csv > one.tmp && mv one.tmp one.csv
grep -v '^model_vehicle_match,' merged.csv > merged.tmp && mv merged.tmp merged.csv
ok "dte merge of the three shards (in any order)"
same "$(wc -l < merged.csv)" "$(wc -l < one.csv)" "merge gives as many results as the single run"
awk -F, 'NR == FNR { w[$1] = $2; next } FNR > 1 && !($1 in w && w[$1] == $2) { bad = bad " " $1 }
    END { if (bad != "") { print "# differ:" bad; exit 1 } }' one.csv merged.csv
ok "merge(shards) == dte study 40, result by result (%.17g)"
cmp -s one-s.csv merged-s.csv; ok "merge(shards) == dte study 40: per-discharge series"
grep -q '^regr_better_frac,' merged.csv && grep -q '^paired_t_p,' merged.csv; ok "merged results include regr_better_frac and paired_t_p"
contains "$(evb -e "dte merge s*.dte as m; result discharges from m")" "40" "merge expands s*.dte"

# Without dte load every shard trains first; training is deterministic from the session
# seed, so fresh sessions train the same model and their shards merge.
for i in 0 1; do
	evb -e "$pre; set dte.train_n 4; dte study 6 seed=3 shard=$i/2 out=t$i.dte" > /dev/null 2>&1
done
evb -e "$pre; set dte.train_n 4; dte study 6 seed=3 as one; export results t-one.csv from one" > /dev/null 2>&1
evb -e "$pre; set dte.train_n 4; dte merge t0.dte t1.dte as m; export results t-merged.csv from m" > /dev/null
grep -q '^model_vehicle_match,1,$' t-merged.csv; ok "merged with the shards' vehicle: model_vehicle_match 1"
cmp -s t-one.csv t-merged.csv; ok "shards that each trained their own model merge into the single run (model_vehicle_match too)"

# Refusals, each naming what is wrong.
out=$(evb -e "dte merge s0.dte s1.dte" 2>&1)
contains "$out" "missing 1 of 3 shards: 2" "a missing shard is named"
out=$(evb -e "dte merge s0.dte s1.dte s1.dte" 2>&1)
contains "$out" "shard 1/3 given twice" "a duplicate shard is refused"
evb -e "$pre; dte load m.dte; dte study 40 seed=8 shard=2/3 out=seed8.dte" > /dev/null
out=$(evb -e "dte merge s0.dte s1.dte seed8.dte" 2>&1)
contains "$out" "seed8.dte does not belong with s0.dte: it was made with a different seed" \
    "a shard of another seed is refused"
evb -e "$pre; dte train 5 seed=3; dte study 40 seed=7 shard=2/3 out=model3.dte" > /dev/null
out=$(evb -e "dte merge s0.dte s1.dte model3.dte" 2>&1)
contains "$out" "a different trained model" "a shard of another model is refused"
evb -e "$pre; set mass 1700 kg; dte load m.dte; dte study 40 seed=7 shard=2/3 out=mass.dte" > /dev/null
out=$(evb -e "dte merge s0.dte s1.dte mass.dte" 2>&1)
contains "$out" "different settings: mass (1700 kg vs 1613 kg)" "a shard of another vehicle is refused, naming what differs"
evb -e "$pre; dte load m.dte; dte study 41 seed=7 shard=2/3 out=n41.dte" > /dev/null
out=$(evb -e "dte merge s0.dte s1.dte n41.dte" 2>&1)
contains "$out" "a different number of discharges N" "a shard of another N is refused"
sed '$d' s2.dte > cut.dte
out=$(evb -e "dte merge s0.dte s1.dte cut.dte" 2>&1)
contains "$out" "cut.dte:" "a shard without its end line is refused with its name"
sed 's/^r 30 /r 31 /' s2.dte > bad.dte
out=$(evb -e "dte merge s0.dte s1.dte bad.dte" 2>&1)
contains "$out" "bad.dte:" "a shard with a record out of place is refused"
contains "$(evb -e "dte merge m.dte" 2>&1)" "not a dte shard file" "a model file is not a shard"
contains "$(evb -e "dte study 40 shard=3/3 out=x.dte" 2>&1)" "0 <= I < K" "shard=3/3 refused"
contains "$(evb -e "dte study 40 shard=0/3" 2>&1)" "go together" "shard= without out= refused"
contains "$(evb -e "dte study 4 shard=0/5 out=x.dte" 2>&1)" "more shards (5) than discharges (4)" \
    "more shards than discharges refused"

# SIGINT (Ctrl-C outside a terminal) during a long shard: stops, writes nothing.
"$EVBENCH" -n -q -e "$pre; dte load m.dte; dte study 1000000 seed=1 shard=0/1 out=big.dte" > /dev/null 2> int.txt &
pid=$!
sleep 1
kill -INT $pid
wait $pid
rc=$?
[ $rc -ne 0 ]; ok "an interrupted study fails (status $rc)"
contains "$(cat int.txt)" "interrupted" "and says it was interrupted"
[ ! -e big.dte ] && [ -z "$(ls big.dte.tmp.* 2>/dev/null)" ]; ok "an interrupted shard leaves no file, not even its temporary"

# Ctrl-C at the prompt during a long study: the study stops, the session and model stay.
if command -v tmux > /dev/null && [ -z "${VALGRIND:-}" ]; then
	TMUX_SESSION=evb
	. "$srcdir/tests/bin/tmuxlib.sh"
	unset EVBENCH_HISTFILE
	T new-session -d -s evb -x 120 -y 30 "env TERM=xterm HOME=$HOME XDG_STATE_HOME=$XDG_STATE_HOME EVBENCH_DATADIR=$EVBENCH_DATADIR $EVBENCH -n"
	wait_for "evbench>"
	T send-keys -t evb "$pre; dte load m.dte" Enter
	wait_for "loaded m.dte"
	T send-keys -t evb "dte study 1000000 seed=1" Enter
	wait_for "dte study 1000000" && wait_busy
	T send-keys -t evb C-c
	wait_for "interrupted"; ok "Ctrl-C stops a long dte study"
	T send-keys -t evb "dte study 4 seed=1 as after; result discharges from after" Enter
	wait_for "dte study: 4 discharges"; ok "the session goes on: a new study runs with the loaded model"
	T capture-pane -p -t evb | grep -q "no trained model"
	[ $? -ne 0 ]; ok "the model was kept (no retraining after Ctrl-C)"
	T kill-server 2> /dev/null
else
	skip "Ctrl-C at the prompt during a long study" "needs tmux and a native binary"
fi
done_testing
