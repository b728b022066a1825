# End-to-end tests of the foundation: options, errors with locations, record/replay,
# presets, help and the man page kept in step with the registries.
. "$srcdir/tests/bin/testlib.sh"
cd "$TESTTMP" || exit 1

same "$(evb -e 'show mass')" "mass 311 kg" "show mass prints mass 311 kg"
out=$(evb -e 'set mass -3' 2>&1); rc=$?
same "$rc" 1 "set mass -3 exits 1"
same "$out" "-e:1: set: mass: -3 kg is out of range [1, 100000] kg" "set mass -3 names the range"
printf 'echo one\nshow mass\nset mass 3 km/h\necho never\n' > bad.evb
out=$(evb bad.evb 2>&1); rc=$?
same "$rc" 1 "script with an error exits 1"
contains "$out" "bad.evb:3: set: mass: unit \"km/h\" is not a unit of mass" "error names FILE:3"
case "$out" in *never*) false ;; *) true ;; esac; ok "script stops at its first error"
out=$(evb -e 'echo a' -e 'echo b; nosuch' 2>&1); rc=$?
contains "$out" "-e:2: unknown command \"nosuch\"" "-e errors are numbered across -e options"
same "$(printf 'set cda 0.5\nshow cda\n' | evb)" "cda 0.5 m^2" "commands from a pipe"
same "$(evb -e 'set mass 1800 lb; show mass')" "mass 816.466266 kg" "units convert on set"
same "$(evb -e 'set speed_nonexistent 1' 2>&1)" "-e:1: set: unknown parameter \"speed_nonexistent\" (show all lists them)" "unknown parameter message"
out=$(evb -e 'set mass' 2>&1)
same "$out" "-e:1: set: too few arguments; usage: set NAME VALUE [UNIT]" "arity error shows usage"
out=$(printf 'set mass \\\n 400\nshow mass\n' | evb)
same "$out" "mass 400 kg" "backslash continues a line"

# record, then replay to identical show all
cat > session.in <<'IN'
record rec.evb
set mass 350 kg
set sprocket 5.3
vehicle use sedan-ev
set cda 0.7
set wind 3 m/s
record stop
IN
evb < session.in > /dev/null 2>&1
evb -e 'set mass 350 kg; set sprocket 5.3; vehicle use sedan-ev; set cda 0.7; set wind 3 m/s; show all' > direct.txt
evb rec.evb -e 'show all' > replay.txt
cmp -s direct.txt replay.txt; ok "recorded session replays to identical show all"
contains "$(cat rec.evb)" "set wind 3 m/s" "record file holds the commands"

# vehicle save restores every parameter exactly
evb -e 'vehicle use sedan-ev; set mass 1234.5678901234 kg; set crr 0.0123456789012345; vehicle save saved.evb; show all' > a.txt
evb -e 'vehicle load saved.evb; show all' > b.txt
cmp -s a.txt b.txt; ok "vehicle save + load round-trips show all"
evb -e 'vehicle use ttzero2011; show all' > preset.txt
evb -e 'show all' > defaults.txt
cmp -s preset.txt defaults.txt; ok "ttzero2011 preset equals the built-in defaults"
out=$(evb -e 'vehicle use nosuch' 2>&1)
contains "$out" "no preset \"nosuch\"" "unknown preset is refused"
printf 'set mass 999\nset crr 7\n' > broken.evb
out=$(evb -e 'vehicle load broken.evb' -e 'show mass' 2>&1)
contains "$out" "broken.evb:2: set: crr: 7 is out of range [0, 0.5]" "broken vehicle file names its line"

# help for every command and parameter; man page in step with the registries
"$EVBENCH" --list-commands | cut -f1 > cmds.txt
all=1
while read -r c; do evb -e "help $c" > /dev/null 2>&1 || { echo "# no help for $c"; all=0; }; done < cmds.txt
[ $all = 1 ]; ok "every command has help"
"$EVBENCH" --list-params | cut -f1 > params.txt
all=1
while read -r p; do evb -e "help $p" > /dev/null 2>&1 || { echo "# no help for $p"; all=0; }; done < params.txt
[ $all = 1 ]; ok "every parameter has help"
page="$srcdir/man/evbench.1"
awk '/BEGIN GENERATED COMMANDS/{f=1;next}/END GENERATED COMMANDS/{f=0}f' "$page" > man-cmds.txt
"$EVBENCH" --dump-man commands > gen-cmds.txt
cmp -s man-cmds.txt gen-cmds.txt; ok "man page COMMANDS match the registry (run scripts/update-man)"
awk '/BEGIN GENERATED PARAMETERS/{f=1;next}/END GENERATED PARAMETERS/{f=0}f' "$page" > man-pars.txt
"$EVBENCH" --dump-man params > gen-pars.txt
cmp -s man-pars.txt gen-pars.txt; ok "man page PARAMETERS match the registry (run scripts/update-man)"
awk '/BEGIN GENERATED COLUMNS/{f=1;next}/END GENERATED COLUMNS/{f=0}f' "$page" > man-cols.txt
"$EVBENCH" --dump-man columns > gen-cols.txt
[ -s gen-cols.txt ] && cmp -s man-cols.txt gen-cols.txt; ok "man page INPUT FILES columns match the vocabulary (run scripts/update-man)"
awk '/BEGIN GENERATED RESULTS/{f=1;next}/END GENERATED RESULTS/{f=0}f' "$page" > man-res.txt
"$EVBENCH" --dump-man results > gen-res.txt
grep -q '^\.It Cm constspeed$' gen-res.txt && cmp -s man-res.txt gen-res.txt; ok "man page RESULTS match the producers' schemas (run scripts/update-man)"
if command -v mandoc > /dev/null; then
	mandoc -Tlint -Wwarning "$page" > lint.txt 2>&1
	same "$(grep -v 'STYLE' lint.txt | grep -v 'mdoc date' | head -5)" "" "man page lints clean"
else
	skip "man page lints clean" "mandoc not installed"
fi

# startup file and -n
mkdir -p "$XDG_CONFIG_HOME/evbench"
echo 'set mass 500' > "$XDG_CONFIG_HOME/evbench/init.evb"
same "$("$EVBENCH" -q -e 'show mass')" "mass 500 kg" "startup file runs first"
same "$("$EVBENCH" -q -n -e 'show mass')" "mass 311 kg" "-n skips the startup file"
rm "$XDG_CONFIG_HOME/evbench/init.evb"
"$EVBENCH" --version | grep -q '^evbench '; ok "--version"
"$EVBENCH" --bogus > /dev/null 2>&1; same $? 2 "unknown option exits 2"
same "$(evb -e 'seed 42; seed')" "42" "seed sets and prints"
# A parameter read only under another's choice is noted when set under the other
# (a sweep of loss_c under constant losses prints one number), and not otherwise.
out=$("$EVBENCH" -n -e 'set loss_c 200; set aux.per_degc_cool 30 W/degC' 2>&1)
contains "$out" "note: loss_c is read only with motor_losses coefficients (now constant): set motor_losses coefficients" \
    "set loss_c under constant losses names the switch"
contains "$out" "note: aux.per_degc_cool is read only with aux.shape two-slope (now v)" \
    "set aux.per_degc_cool under the v shape names the switch"
out=$("$EVBENCH" -n -e 'set motor_losses coefficients; set loss_c 200; set aux.shape two-slope; set aux.per_degc_cool 30' 2>&1)
same "$out" "" "no note once the switch reads them"
printf 'set loss_c 200\nset motor_losses coefficients\n' > losses.evb
same "$("$EVBENCH" -n -e 'vehicle load losses.evb' 2>&1 | grep -c 'read only with')" 0 \
    "no note from a vehicle file that sets the switch a line later"
done_testing
