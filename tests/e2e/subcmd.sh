# Sub-commands are rows of the command table: help, completion, usage errors, the
# refusal of unknown options and sub-commands, and the man page all come from them.
. "$srcdir/tests/bin/testlib.sh"
cd "$TESTTMP" || exit 1
comp() { "$EVBENCH" -n --complete "$1" | tr '\n' ' '; }

# dte
same "$(comp 'dte ')" "train run live replay study merge errcurve save load score adapt show " "dte <Tab> lists the sub-commands"
same "$(comp 'dte run ')" "temp= seed= as " "dte run <Tab> offers its options"
same "$(comp 'dte run temp=5 ')" "seed= as " "an option given is not offered again"
same "$(comp 'dte live speed=1')" "speed=1 speed=10 speed=100 " "an option's values complete after key="
same "$(comp 'dte run as ')" "" "nothing is offered for a new run name"
same "$(comp 'help dte t')" "train " "help dte <Tab> lists the sub-commands"
out=$(evb -e 'help dte study' 2>&1)
contains "$out" "usage: dte study N [temps=LO:HI] [seed=N] [shard=I/K] [out=FILE] [as NAME]" "help dte study: the usage from the row"
contains "$out" "seed=N         seed of the random draws" "help dte study: the options from the template"
out=$(evb -e 'help dte' 2>&1)
contains "$out" "usage: dte train|run|live|replay|study|merge|errcurve|save|load|score|adapt|show ..." "help dte: the sub-commands in the usage"
contains "$out" "  sub-commands (help dte NAME for details):" "help dte lists the sub-commands"
same "$(evb -e 'help dte nope' 2>&1)" "-e:1: help: dte has no sub-command \"nope\"; expected train, run, live, replay, study, merge, errcurve, save, load, score, adapt or show" "help of an unknown sub-command"
same "$(evb -e 'dte frob' 2>&1)" "-e:1: dte: unknown sub-command \"frob\"; expected train, run, live, replay, study, merge, errcurve, save, load, score, adapt or show (help dte)" "unknown sub-command lists the valid ones"
same "$(evb -e 'dte' 2>&1)" "-e:1: dte: expected a sub-command: train, run, live, replay, study, merge, errcurve, save, load, score, adapt or show (help dte)" "a missing sub-command lists the valid ones"
same "$(evb -e 'dte run foo=1' 2>&1)" "-e:1: dte: unknown option \"foo\"; expected one of: temp=, seed=" "unknown option lists the valid ones"
same "$(evb -e 'dte errcurve foo=1' 2>&1)" "-e:1: dte: unknown option \"foo\" (dte errcurve takes no KEY=value options)" "unknown option of a row without options"
same "$(evb -e 'dte train 5 6' 2>&1)" "-e:1: dte: train: too many arguments; usage: dte train [N] [temps=LO:HI] [seed=N] [seeds=K] [logs=A,B,...] [history=A,B,...] [as NAME]" "too many arguments: the generated usage"
same "$(evb -e 'dte save' 2>&1)" "-e:1: dte: save: too few arguments; usage: dte save FILE" "too few arguments: the generated usage"
same "$(evb -e 'dte run temp=100' 2>&1)" "-e:1: dte run: temp=100: expected an ambient temperature in [-40, 60] degC" "a template option's own parser"
same "$(evb -e 'dte live speed=0' 2>&1)" "-e:1: dte live: speed=0: expected a number from 1 to 1000 (a time scale)" "a number option out of range: the range first, the sub-command named"
same "$(evb -e 'dte train 5 seed=-1' 2>&1)" "-e:1: dte train: seed: expected a whole number >= 0, got \"-1\"" "a whole-number option"
same "$(evb -e 'dte save m.dte as x' 2>&1)" "-e:1: dte: save: too many arguments; usage: dte save FILE" "as NAME only where a run is kept"
# A typed option is parsed once, centrally: the same seed gives the same numbers.
a=$(evb -e 'discharge seed=7 temp=10' 2>&1)
contains "$a" "discharge at 10.0 degC (seed 7" "discharge: options of a command without sub-commands"
same "$(evb -e 'discharge extra' 2>&1)" "-e:1: discharge: too many arguments; usage: discharge [temp=T] [seed=N] [as NAME]" "discharge: the generated usage"

# markov: `markov` alone is `markov show`; as NAME only where a run is kept
same "$(comp 'markov ')" "build show save load thesis compare write " "markov <Tab> lists the sub-commands"
same "$(evb -e 'markov thesis x' 2>&1)" "-e:1: markov: thesis: too many arguments; usage: markov thesis [as NAME]" "markov thesis takes no file"
evb -e 'markov thesis as th' -e 'runs' | grep -q '^th '; ok "markov thesis as NAME keeps the run"
same "$(evb -e 'markov save a b' 2>&1)" "-e:1: markov: save: too many arguments; usage: markov save FILE" "markov save: one file"

# vehicle: `vehicle` alone is `vehicle show`; extra words are refused, not ignored
same "$(comp 'vehicle ')" "list use load save show " "vehicle <Tab> lists the sub-commands"
same "$(comp 'vehicle use sed')" "sedan-ev sedan-ev-thesis " "vehicle use <Tab> completes presets"
same "$(evb -e 'vehicle' | head -1)" "vehicle ttzero2011" "vehicle alone shows the vehicle"
# Edits after a preset: show and save say it was modified, and what it was.
same "$(evb -e 'vehicle use ttzero2011; set mass 1500 lb; vehicle show' | head -1)" \
    "vehicle ttzero2011, modified: mass (was 311 kg)" "vehicle show after set: modified, with the preset's value"
same "$(evb -e 'vehicle use sedan-ev; set sprocket 4; set mass 1500 lb; set mass 1613 kg; vehicle show' | head -1)" \
    "vehicle sedan-ev, modified: sprocket (was 7.9377)" "a parameter set back to the preset's value is not listed"
same "$(evb -e 'vehicle use ttzero2011; set mass 1500 lb; vehicle use ttzero2011; vehicle show' | head -1)" \
    "vehicle ttzero2011" "loading the preset again: not modified"
same "$(evb -e 'set ocv_curve "0:3 100:4"; vehicle show' | head -1)" \
    "vehicle ttzero2011, modified: ocv_curve" "a long value is named, not shown"
evb -e 'vehicle use ttzero2011; set mass 1500 lb; vehicle save mod.evb'
same "$(head -1 mod.evb)" '# evbench vehicle "ttzero2011", modified: mass (was 311 kg); written by vehicle save.' \
    "vehicle save: the header says it was modified"
same "$(evb -e 'vehicle load mod.evb; vehicle show' | head -1)" "vehicle mod" "a saved vehicle loads as itself, unmodified"
same "$(evb -e 'vehicle show extra' 2>&1)" "-e:1: vehicle: show: too many arguments; usage: vehicle show" "vehicle show takes no argument"
same "$(evb -e 'vehicle use' 2>&1)" "-e:1: vehicle: use: too few arguments; usage: vehicle use NAME" "vehicle use needs a name"

# course: flat takes a length with an optional unit
same "$(comp 'course ')" "use load caps flat show " "course <Tab> lists the sub-commands"
same "$(comp 'course use tt')" "tt-mountain " "course use <Tab> completes courses (not their companion files)"
same "$(evb -e 'course flat 5 mi' -e 'course' | sed -n 2p)" "  length      8.0467 km" "course flat 5 mi, then course alone shows it"
same "$(evb -e 'course flat 5 mi x' 2>&1)" "-e:1: course: flat: too many arguments; usage: course flat KM [UNIT]" "course flat: one length"
same "$(evb -e 'course frob x' 2>&1)" "-e:1: course: unknown sub-command \"frob\"; expected use, load, caps, flat or show (help course)" "course: unknown sub-command"

# run: live is a flag word of the template; "as live" still names a run
same "$(comp 'run ')" "fullthrottle constspeed constpower cycle log " "run <Tab> lists the kinds"
same "$(comp 'run constspeed 100 km/h ')" "live as " "run constspeed SPEED UNIT <Tab>: the flag and as"
same "$(comp 'run cycle ud')" "udds (files) " "run cycle <Tab> completes shipped cycles and files"
same "$(evb -e 'run fullthrottle' -e 'result vmax_kmh')" "139.8347898" "run fullthrottle: the same numbers"
evb -e 'run constspeed 100 km/h as live' -e 'runs' | grep -q '^live '; ok "as live names a run, it does not ask for the live view"
same "$(evb -e 'run fullthrottle live' 2>&1 | cut -c1-40)" "-e:1: run: the live view needs a termina" "live without a terminal is refused"
same "$(evb -e 'run constspeed' 2>&1)" "-e:1: run: expected a speed (150 km/h)" "run constspeed without a speed"
same "$(evb -e 'run cycle udds extra' 2>&1)" "-e:1: run: cycle: too many arguments; usage: run cycle FILE|NAME [live] [time=UNIT] [speed=UNIT] [grade=UNIT] [as NAME]" "run cycle: the generated usage"
same "$(evb -e 'run fullthrottle bogus=1' 2>&1)" "-e:1: run: unknown option \"bogus\" (run fullthrottle takes no KEY=value options)" "run: no KEY=value options"

# curve: quantities parsed by the template; a bad aux load is named in the error
same "$(comp 'curve consumption ')" "aux= from= to= step= as " "curve consumption <Tab>: its options"
same "$(evb -e 'curve consumption aux=0,abc' 2>&1)" "-e:1: curve: aux: \"abc\": expected a power >= 0 (W)" "a bad aux load is named (it printed freed memory before)"
same "$(evb -e 'curve consumption from=abc' 2>&1 | cut -c1-42)" "-e:1: curve consumption: from=abc: \"abc\" i" "a bad quantity option"
evb -e 'curve consumption from=50 to=60 step=5' -e 'results' | grep -q '^v_opt_kmh_aux_0W 50.00000002 km/h$'; ok "curve consumption from= to= step= in km/h"

# generate: a command without sub-commands, its options in a template too
same "$(comp 'generate 5 km ')" "city= aggressive= seed= as " "generate LENGTH UNIT <Tab>: its options"
same "$(evb -e 'generate 5 km city=2' 2>&1)" "-e:1: generate: city=2: expected a fraction in [0, 1] (or a percentage like 30%)" "generate: a custom option parser names its key"

# strategy: a command that runs by itself and has sub-commands
same "$(comp 'strategy ')" "sprocket curve energy= as " "strategy <Tab>: its sub-commands and its own options"
same "$(comp 'strategy curve 8 10 1 e')" "" "strategy curve takes no energy="
same "$(evb -e 'strategy frob' 2>&1)" "-e:1: strategy: unknown sub-command \"frob\"; expected sprocket or curve (help strategy)" "strategy: unknown sub-command"
same "$(evb -e 'strategy curve 8 10' 2>&1)" "-e:1: strategy: expected STEP" "strategy curve: a missing bound"
same "$(evb -e 'strategy sprocket 3 3.4 0.2 extra' 2>&1)" "-e:1: strategy: sprocket: too many arguments; usage: strategy sprocket FROM TO STEP [energy=E] [as NAME]" "strategy sprocket: extra words refused"
contains "$(evb -e 'help strategy')" "usage: strategy [energy=E] [as NAME] | sprocket|curve ..." "help strategy: its own words and its sub-commands"

# help WORD searches the sub-commands' summaries too
contains "$(evb -e 'help shard')" "  dte merge      merge the shard files" "help WORD finds a sub-command"

# --list-commands has a line per sub-command, and every one has help
"$EVBENCH" --list-commands | cut -f1 | grep -q '^dte study$'; ok "--list-commands lists dte study"
all=1
"$EVBENCH" --list-commands | cut -f1 | grep ' ' > subs.txt
while read -r c; do evb -e "help $c" > /dev/null 2>&1 || { echo "# no help for $c"; all=0; }; done < subs.txt
[ $all = 1 ] && [ -s subs.txt ]; ok "every sub-command has help"

# The man page: indented help lines are literal blocks, so plot's recipe table stays a table.
"$EVBENCH" --dump-man commands > man.txt
grep -q '^\.It Ic dte study Ar "N \[temps=LO:HI\]' man.txt; ok "the man page has a row per sub-command"
grep -q '^\.It Cm seed Ns = Ns Ar N$' man.txt; ok "the man page lists a row's options"
awk '/^\.Bd -literal/{f=1;next}/^\.Ed/{f=0}f' man.txt | grep -q '^keyon         key-on error histograms (dte study)$'; ok "an indented help block stays literal in the man page"
# lap, size and import are templated rows too (no command parses its own options).
same "$("$EVBENCH" --complete 'lap ')" "$(printf 'power=\nas')" "lap completes power= and as"
same "$(evb -e 'lap power=30 kW; result lap_time_s' | tail -n 1)" \
    "$(evb -e 'lap power=30000W; result lap_time_s' | tail -n 1)" "lap power=30 kW is power=30000W"
contains "$(evb -e 'lap power=30 kg' 2>&1)" 'lap: power=30kg: unit "kg" is not a unit of power' "lap power= checks its unit"
contains "$(evb -e 'size 137 km/h seed=1' 2>&1)" 'unknown option "seed" (size takes no KEY=value options)' "size takes no options"
same "$(evb -e 'size 137 km/h as s1; result motor_power_kW from s1' | tail -n 1)" \
    "$(evb -e 'size 137 km/h; result motor_power_kW' | tail -n 1)" "size ... as NAME keeps the run"
printf 't,v\n0,0\n1,36\n' > nounit.csv
contains "$(evb -e 'import nounit.csv bogus=1' 2>&1)" 'expected one of: time=, speed=, grade=' "import lists its KEY=UNIT options"
contains "$(evb -e 'import nounit.csv speed=kW' 2>&1)" 'speed=kW: not a unit of speed' "import speed= checks the unit"
contains "$("$EVBENCH" -n -e 'import nounit.csv' 2>&1)" "t (no unit), v (no unit)" "import without KEY=UNIT: no units"
evb -e 'import nounit.csv time=s speed=km/h as q; export q.csv from q' > /dev/null 2>&1
same "$(head -n 1 q.csv)" "t (s),v (km/h)" "import time=s speed=km/h as q: the units given, the run named"
done_testing
