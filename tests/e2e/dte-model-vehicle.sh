# A saved DTE model records the vehicle it was trained for: name, settings and a
# fingerprint. Loading it for another vehicle warns naming what differs; the commands
# that use it say so and set model_vehicle_match; an old file loads as "unknown".
. "$srcdir/tests/bin/testlib.sh"
cd "$TESTTMP" || exit 1
pre="vehicle use sedan-ev"
evb -e "$pre; dte train 4 seed=2; dte save m.dte" > /dev/null; ok "a small model trained and saved"
contains "$(cat m.dte)" "vehicle sedan-ev" "the file names the vehicle it was trained for"
contains "$(cat m.dte)" "param gravity " "and records every setting that changes the numbers (gravity too)"
mass=$(sed -n 's/^param mass //p' m.dte)
contains "$(grep -c '^vehicle_hash [0-9a-f]\{16\}$' m.dte)" "1" "and its fingerprint"

# Same vehicle: no warning, the flag says 1.
out=$(evb -e "$pre; dte load m.dte; dte run seed=3; result model_vehicle_match" 2>&1)
same "$(echo "$out" | tail -n 1)" "1" "dte run with the model of this vehicle: model_vehicle_match 1"
case "$out" in *warning*) false ;; *) true ;; esac; ok "and no warning"

# Another vehicle: the load warns with what differs (trained vs now), so do the users.
out=$(evb -e "$pre; set mass 2100 kg; set gravity 9.7; dte load m.dte" 2>&1)
contains "$out" "warning: m.dte was trained for vehicle sedan-ev with other settings (trained vs now): " \
    "loading for another vehicle warns"
contains "$out" "mass ($mass vs 2100 kg)" "naming the mass and both values"
contains "$out" "gravity (9.81 m/s^2 vs 9.7 m/s^2)" "and gravity"
for c in "dte run seed=3" "dte study 3 seed=1" "dte score 2 seed=1" "dte adapt 2 reps=1 seed=1"; do
	out=$(evb -e "$pre; dte load m.dte; set mass 2100 kg; $c; result model_vehicle_match" 2>&1)
	contains "$out" "warning: the DTE model was trained for vehicle sedan-ev with other settings" \
	    "$c says the model is another vehicle's"
	same "$(echo "$out" | tail -n 1)" "0" "$c: model_vehicle_match 0"
done
evb -e "$pre; dte load m.dte; set mass 2100 kg; dte study 3 seed=1; expect model_vehicle_match 1" \
    > /dev/null 2>&1
[ $? -ne 0 ]; ok "a script's expect model_vehicle_match 1 fails on another vehicle"
# A shard made with it says so too.
out=$(evb -e "$pre; dte load m.dte; set mass 2100 kg; dte study 4 seed=1 shard=0/2 out=s0.txt; result model_vehicle_match" 2>&1)
same "$(echo "$out" | tail -n 1)" "0" "a shard run with another vehicle's model: model_vehicle_match 0"
# Training again records the new vehicle.
same "$(evb -e "$pre; dte load m.dte; set mass 2100 kg; dte train 4 seed=2; dte run seed=3; result model_vehicle_match" | tail -n 1)" \
    "1" "training again records the vehicle now loaded"

# An old model file, without the record: loads, warns "trained vehicle unknown", flag -1.
grep -v '^vehicle \|^param \|^vehicle_hash ' m.dte > old.dte
out=$(evb -e "$pre; dte load old.dte; dte study 3 seed=1; result model_vehicle_match" 2>&1)
contains "$out" "warning: old.dte: trained vehicle unknown" "an old model file loads with a warning"
same "$(echo "$out" | tail -n 1)" "-1" "and model_vehicle_match -1"
same "$(evb -e "$pre; dte load old.dte; dte study 3 seed=1; result keyon_abs_err_regr_km" 2>/dev/null | tail -n 1)" \
    "$(evb -e "$pre; dte load m.dte; dte study 3 seed=1; result keyon_abs_err_regr_km" | tail -n 1)" \
    "the same numbers with or without the record"
evb -e "$pre; dte load old.dte; dte save old2.dte" > /dev/null 2>&1
grep -q '^vehicle' old2.dte; [ $? -ne 0 ]; ok "saving it again does not invent a vehicle"

# Edited by hand: a changed setting, a changed name, a dropped line are refused.
sed 's/^param mass .*/param mass 2100 kg/' m.dte > edited.dte
out=$(evb -e "$pre; dte load edited.dte" 2>&1); rc=$?
[ $rc -ne 0 ]; ok "a hand-edited setting is refused"
contains "$out" "edited.dte: the vehicle record does not match its vehicle_hash (edited by hand?)" \
    "naming the file and why"
sed 's/^vehicle sedan-ev$/vehicle other/' m.dte > renamed.dte
contains "$(evb -e "dte load renamed.dte" 2>&1)" "does not match its vehicle_hash" "a changed name is refused"
grep -v '^vehicle_hash ' m.dte > nohash.dte
contains "$(evb -e "dte load nohash.dte" 2>&1)" "nohash.dte: incomplete vehicle record" \
    "a record without its fingerprint is refused"
sed 's/^param mass .*/param/' m.dte > badparam.dte
contains "$(evb -e "dte load badparam.dte" 2>&1)" "badparam.dte:" "a malformed param line names the file"
# (A refused load keeps the session's model: tests/unit/t-dte.c.)

# dte merge: the shards carry their model's vehicle record, so the merged study says
# whether that model was trained for the current vehicle, as dte study does.
for i in 0 1; do
	evb -e "$pre; dte load m.dte; dte study 6 seed=1 shard=$i/2 out=v$i.shard" > /dev/null 2>&1
done
contains "$(cat v0.shard)" "model_vehicle sedan-ev" "a shard names its model's vehicle"
same "$(grep -c '^model_param ' v0.shard)" "$(grep -c '^param ' m.dte)" "and every setting of its record"
out=$(evb -e "$pre; dte merge v0.shard v1.shard; result model_vehicle_match" 2>&1)
same "$(echo "$out" | grep -c warning)" "0" "dte merge with the shards' model's vehicle: no warning"
same "$(echo "$out" | tail -n 1)" "1" "and model_vehicle_match 1"
out=$(evb -e "$pre; set mass 2100 kg; dte merge v0.shard v1.shard; result model_vehicle_match" 2>&1)
contains "$out" "warning: the shards' DTE model was trained for vehicle sedan-ev with other settings (trained vs now): mass ($mass vs 2100 kg)" \
    "another vehicle: dte merge warns naming what differs"
same "$(echo "$out" | tail -n 1)" "0" "and model_vehicle_match 0"
same "$(evb -e "$pre; dte merge v0.shard v1.shard; result keyon_abs_err_regr_km" | tail -n 1)" \
    "$(evb -e "$pre; dte load m.dte; dte study 6 seed=1; result keyon_abs_err_regr_km" | tail -n 1)" \
    "the merged study's numbers are the single study's"
# A model without a record (an old model file) writes none: unknown, -1.
for i in 0 1; do
	evb -e "$pre; dte load old.dte; dte study 6 seed=1 shard=$i/2 out=o$i.shard" > /dev/null 2>&1
done
grep -q '^model_' o0.shard; [ $? -ne 0 ]; ok "a model without a record: the shard has no model_ lines"
out=$(evb -e "$pre; dte merge o0.shard o1.shard; result model_vehicle_match" 2>&1)
contains "$out" "warning: the shards' DTE model: trained vehicle unknown (the shard files carry no vehicle record of their model" \
    "merged: trained vehicle unknown, with why"
same "$(echo "$out" | tail -n 1)" "-1" "and model_vehicle_match -1"
# Shards whose records differ: the flag cannot say, -1.
out=$(evb -e "$pre; dte merge v0.shard o1.shard; result model_vehicle_match" 2>&1)
contains "$out" "carry different vehicle records of their model" "shards with different records: unknown, with why"
same "$(echo "$out" | tail -n 1)" "-1" "and model_vehicle_match -1"
# The record is under the digest: an edited one is refused.
sed 's/^model_param mass .*/model_param mass 2100 kg/' v0.shard > ve.shard
contains "$(evb -e "dte merge ve.shard v1.shard" 2>&1)" "the digest does not match the records and header" \
    "an edited model_param line is refused by the digest"
# Shards of the format before the record (2): read, the model's vehicle unknown.
if command -v python3 > /dev/null 2>&1; then
	for i in 0 1; do
		python3 - v$i.shard f2-$i.shard << 'PY'
import sys
lines = open(sys.argv[1]).read().split("\n")[:-1]
out, h = [], 0xcbf29ce484222325
for l in lines:
    if l.startswith("model_"):
        continue
    if l.startswith("# evbench dte shard 3"):
        l = "# evbench dte shard 2" + l[len("# evbench dte shard 3"):]
    if l.startswith("digest "):
        l = "digest %016x" % h
    elif not l.startswith("#"):
        for c in (l + "\n").encode():
            h = ((h ^ c) * 0x100000001b3) & 0xffffffffffffffff
    out.append(l)
open(sys.argv[2], "w").write("\n".join(out) + "\n")
PY
	done
	out=$(evb -e "$pre; dte merge f2-0.shard f2-1.shard; result model_vehicle_match; result keyon_abs_err_regr_km" 2>&1); rc=$?
	same "$rc" "0" "shards of format 2 (no model record) still merge"
	contains "$out" "files of an older evbench" "saying the model's vehicle is unknown"
	same "$(echo "$out" | tail -n 2 | tr '\n' ' ')" \
	    "-1 $(evb -e "$pre; dte merge v0.shard v1.shard; result keyon_abs_err_regr_km" | tail -n 1) " \
	    "model_vehicle_match -1, the same numbers"
else
	skip "shards of format 2 still merge" "no python3 to write them"
fi
# A name with control bytes stays one escaped line in the file.
printf 'vehicle use sedan-ev\n' > "$(printf 'v\033x.evb')"
evb -e "vehicle load $(printf 'v\033x.evb'); dte train 4 seed=2; dte save esc.dte" > /dev/null 2>&1
grep -c '^vehicle v\\x1bx' esc.dte > /dev/null; ok "a vehicle name with ESC is saved escaped"
evb -e "dte load esc.dte" > /dev/null 2>&1; ok "and loads back"
done_testing
