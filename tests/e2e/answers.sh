# End-to-end tests of the answers a new user reads: warnings in words, runs side by
# side, JSON, sweeps over one and two parameters, help that runs, plain messages.
. "$srcdir/tests/bin/testlib.sh"
cd "$TESTTMP" || exit 1
loud() { "$EVBENCH" -n "$@"; }

# size 137 km/h on tt-mountain: the checks said in words, and kept as results.
out=$(loud -e 'size 137 km/h' 2>&1)
contains "$out" "warning: needs 167.1 km/h cruising (speed_low_kmh), above the full-throttle top speed of 140.2 km/h (top_speed_kmh): this vehicle cannot hold it (cruise_ok 0)" \
    "size: a cruise above the top speed is said in words"
contains "$out" "warning: the pack (11.8 kWh) is short by 2.03 kWh at this speed (pack_short_kWh)" \
    "size: a short pack is said with its shortfall"
contains "$out" "above the full-throttle top speed of 139.8 km/h (ft_vmax_kmh) (speed_ok 0)" \
    "size: speed_ok 0 is said in words"
same "$(evb -e 'size 137 km/h; result cruise_ok; result speed_ok')" "0
0" "the checks stay results a script can test"
near "$(evb -e 'size 137 km/h; result pack_short_kWh')" 2.0338 0.0001 "pack_short_kWh"
out=$(loud -e 'run constspeed 167 km/h' 2>&1)
contains "$out" "warning: needs 167.0 km/h cruising (speed_kmh)" "constspeed says it too"
contains "$out" "is short by 1.53 kWh" "constspeed: the pack's shortfall"
same "$(evb -e 'size 137 km/h' 2>&1)" "" "-q silences the warnings (the results hold them)"
same "$(loud -e 'course flat 10; size 70 km/h' 2>&1 | grep -c warning)" "0" \
    "no warning where the checks pass"

# results A B: one row a result, one column a run, the difference and its per cent.
out=$(evb -e 'course flat 1; run fullthrottle as base; set sprocket 4; run fullthrottle as s4; results base s4')
same "$(echo "$out" | sed -n 1p)" "result                 unit          base           s4      s4-base        %" \
    "results A B: header names the runs and the difference"
same "$(echo "$out" | grep '^vmax_kmh ')" "vmax_kmh               km/h       139.835      117.681      -22.154   -15.8%" \
    "results A B: vmax row with difference and per cent"
same "$(echo "$out" | grep '^max_motor_power_kW')" "max_motor_power_kW     kW         43.1136      43.1136" \
    "results A B: no difference printed where the runs agree"
out=$(evb -e 'course flat 1; run fullthrottle as a; run constspeed 50 km/h as b; results a b')
same "$(echo "$out" | grep '^t_0_60mph_s')" "t_0_60mph_s            s          8.80685            -" \
    "results A B: a result one run lacks is marked -"
same "$(echo "$out" | grep -c '^cruise_ok ')" "1" "results A B: results of the second run are rows too"
out=$(evb -e 'course flat 1; run fullthrottle as a; run constspeed 50 km/h as b; results a b format=csv' | grep '^vmax_kmh,')
same "$out" "vmax_kmh,km/h,139.83478977912546," "results A B format=csv: empty cell where a run lacks it"
same "$(evb -e 'run fullthrottle; results nope' 2>&1)" "-e:1: results: no run called \"nope\" (runs lists them)" \
    "results of an unknown run"
same "$(evb -e 'run fullthrottle; results format=xml' 2>&1)" "-e:1: results: format=xml: expected text, csv or json" \
    "results format= refuses an unknown format"
same "$(evb -e 'run fullthrottle; results from fullthrottle' | sed -n 1p)" "vmax_kmh 139.8347898 km/h" \
    "results from RUN still works"

# JSON for scripts: results format=json and export results FILE.json.
if command -v python3 >/dev/null 2>&1; then
	evb -e 'course flat 1; run fullthrottle as base; set sprocket 4; run fullthrottle as s4; results s4 format=json' > one.json
	same "$(python3 -c 'import json; d = json.load(open("one.json")); print(d["run"], d["kind"], round(d["results"]["vmax_kmh"]["value"], 4), d["results"]["vmax_kmh"]["unit"])')" \
	    "s4 fullthrottle 117.6811 km/h" "results format=json parses and holds value and unit"
	evb -e 'course flat 1; run fullthrottle as base; set sprocket 4; run fullthrottle as s4; export results both.json base s4'
	same "$(python3 -c 'import json; d = json.load(open("both.json")); print(len(d), d[0]["run"], d[1]["run"], d[0]["results"]["peak_motor_current_A"]["value"])')" \
	    "2 base s4 540" "export results FILE.json RUN RUN writes an array"
else
	skip "results format=json parses" "no python3"
	skip "export results FILE.json" "no python3"
fi
evb -e 'course flat 1; run fullthrottle as a; run constspeed 50 km/h as b; export results ab.csv a b'
same "$(sed -n 1p ab.csv)" "name,unit,a,b" "export results FILE.csv A B: side by side"
evb -e 'course flat 1; run fullthrottle; export results one.csv'
same "$(sed -n 1,2p one.csv)" "name,value,unit
vmax_kmh,139.83478977912546,km/h" "export results FILE.csv of one run keeps name,value,unit"

# DTE wording: the sign of an error stated, changes of |error| read as better/worse,
# p-values alike, stranding shares as the results hold them.
out=$(evb -e 'vehicle use sedan-ev; dte train; dte run seed=7')
contains "$out" "errors in km are estimate minus truth" "dte run: the sign convention"
contains "$out" "(positive: an overestimate" "dte run: positive is an overestimate"
contains "$(loud -e 'seed 5; discharge' 2>&1)" "(seed 1247072105 drawn from session seed 5, markov)" \
    "discharge: a seed drawn from the session generator says so"
contains "$(evb -e 'discharge seed=3')" "(seed 3, markov)" "discharge seed=3: the given seed"
same "$(evb -e 'seed 5; discharge seed=1247072105; result distance_km' | tail -1)" \
    "$(evb -e 'seed 5; discharge; result distance_km' | tail -1)" "the printed seed repeats the discharge"
out=$(evb -e 'vehicle use sedan-ev; dte study 30 seed=4; result strand_share_regr; result slope_diff_p_temp')
contains "$out" "key-on error = estimate minus true range, km (positive: an overestimate)" \
    "dte study: the sign convention"
share=$(echo "$out" | tail -2 | sed -n 1p)
row=$(echo "$out" | awk '$1 == "regr" { print $6 }')
near "$row" "$share" 0.0005 "dte study: the table's strand_share is the result strand_share_regr"
contains "$out" "mean change -" "dte study: the change of |key-on error|"
contains "$out" "(smaller: better)" "a reduction reads as an improvement"
case "$out" in *"(9.3)"*|*"(7.9)"*) false ;; *) true ;; esac
ok "no equation numbers beside the values"
contains "$(evb -e 'dte errcurve')" "future consumption p_f underestimated by 30 % -> DTE error +42.857 % (an overestimate)" \
    "dte errcurve: the sign in words"

# Sweeps: chosen columns, the missing-result marker, a 2-D grid, tidy CSV, 80 columns.
out=$(evb -e 'course flat 1; sweep sprocket 3 5 0.25 run fullthrottle show vmax_kmh t_0_100kmh_s')
same "$(echo "$out" | sed -n 1p)" " sprocket  vmax_kmh t_0_100kmh_s" "sweep show: the chosen columns"
same "$(echo "$out" | sed -n 2p)" "        3    152.51       10.285" "sweep show: first row"
same "$(echo "$out" | tail -1)" "        5     95.19            -" \
    "a result a point lacks keeps its column, marked -"
out=$(loud -e 'course flat 1; sweep sprocket 3 5 0.5 run fullthrottle' 2>&1)
contains "$out" "t_0_60mph_s (4 of 5)" "the note names the results some points lack"
contains "$out" "(10 constant over the sweep" "constants are left out of the automatic table"
width=$(echo "$out" | grep -v '^note' | awk '{ if (length($0) > w) w = length($0) } END { print w }')
[ "$width" -le 80 ]; ok "the automatic sweep table fits 80 columns ($width)"
case "$(echo "$out" | sed -n 1p)" in *max_motor_power_kW*) false ;; *) true ;; esac
ok "a constant result (max_motor_power_kW) is not a column"
out=$(evb -e 'course flat 1; sweep sprocket 3 4 0.5 mass 250 350 50 run fullthrottle show vmax_kmh energy_kWh to grid.csv; runs')
same "$(echo "$out" | sed -n 1,3p)" " sprocket      mass  vmax_kmh energy_kWh
        3       250    152.84    0.16263
        3       300    152.57    0.19493" "sweep over two parameters: a row per grid point"
same "$(echo "$out" | grep -c '^ ')" "10" "3 x 3 grid: header and 9 rows"
contains "$out" "sweep [last] (sweep): 2 results, series: sprocket[9] mass[9] vmax_kmh[9] energy_kWh[9]" \
    "the grid run: parameters, then the shown columns"
out=$(evb -e 'course flat 1; sweep sprocket 4 5 0.5 mass 200 400 25 run fullthrottle show t_0_60mph_s')
same "$out" "t_0_60mph_s in s by sprocket (rows) and mass in kg (columns)
sprocket\\mass    200    225    250    275    300    325    350    375    400
            4 4.5506 5.1183 5.6916 6.2706 6.8556 7.4465 8.0435 8.6466  9.256
          4.5  4.004 4.5007 5.0018 5.5073 6.0174 6.5319 7.0511  7.575 8.1036
            5      -      -      -      -      -      -      -      -      -" \
    "one result over a grid: a matrix, - where 60 mph is not reached"
same "$(evb -e 'course flat 1; sweep sprocket 3 5 0.25 mass 200 400 10 run fullthrottle show vmax_kmh' | sed -n 1p)" \
    " sprocket      mass  vmax_kmh" "a matrix wider than 80 columns falls back to rows"
same "$(head -1 grid.csv | cut -d, -f1-4)" "sprocket,mass (kg),vmax_kmh (km/h),vmax_curve_kmh (km/h)" \
    "tidy CSV: a column per parameter and result, with units"
same "$(wc -l < grid.csv | tr -d ' ')" "10" "tidy CSV: a row per grid point"
col=$(head -1 grid.csv | tr , '\n' | grep -n '^t_0_90mph_s' | cut -d: -f1)
same "$(awk -F, -v c="$col" 'NR > 1 && $c == "" { n++ } END { print n + 0 }' grid.csv)" "6" \
    "tidy CSV: empty cells where 90 mph is not reached (sprocket 3.5 and 4)"
# Parameter cells are written as results and export write numbers (rfmt_exact_num):
# 17 digits that read back exactly, and a zero as 0.
evb -e 'course flat 1; sweep cda 0.4 0.6 0.1 grade -1 1 1 run constspeed 50 km/h show energy_kWh to exact.csv' > /dev/null
same "$(cut -d, -f1,2 exact.csv | tr '\n' ' ')" \
    "cda (m^2),grade (%) 0.40000000000000002,-1 0.40000000000000002,0 0.40000000000000002,1 0.5,-1 0.5,0 0.5,1 0.60000000000000009,-1 0.60000000000000009,0 0.60000000000000009,1 " \
    "tidy CSV: parameter values exact to 17 digits, zero as 0"
v=$(evb -e 'course flat 1; set sprocket 3.5; set mass 300 kg; run fullthrottle; result vmax_kmh')
near "$(awk -F, '$1 == 3.5 && $2 == 300 { print $3 }' grid.csv)" "$v" 1e-6 \
    "the grid point equals the single run"
same "$(evb -e 'course flat 1; sweep sprocket 3 4 0.5 mass 250 350 50 run fullthrottle show vmax_kmh; show sprocket; show mass' | tail -2)" \
    "sprocket 3.3125
mass 311 kg" "both parameters get their values back"
same "$(evb -e 'course flat 1; sweep sprocket 3 4 0.5 run fullthrottle show nope' 2>&1)" \
    "-e:1: sweep: show nope: no point of the sweep produced it (results from sweep lists what the command gives)" \
    "show of an unknown result"
same "$(evb -e 'sweep sprocket 3 4 0.5 sprocket 3 4 0.5 run fullthrottle' 2>&1)" \
    "-e:1: sweep: sprocket swept twice" "a parameter swept twice"
same "$(evb -e 'sweep sprocket 3 4 0.5 mass 300 200 50 run fullthrottle' 2>&1)" \
    "-e:1: sweep: mass: STEP must be non-zero and lead from FROM to TO" "the second range checked"
evb -e 'course flat 1; sweep sprocket 3 4 0.5 mass 250 300 50 run fullthrottle show vmax_kmh; plot sweep to gs.gp' > /dev/null
contains "$(cat gs.gp)" "vmax_kmh vs sprocket by mass" "plot sweep of a grid: the first shown result, a line per mass"
if command -v gnuplot >/dev/null 2>&1; then
	out=$(evb -e 'set plot.terminal dumb; course flat 1; sweep sprocket 3 5 0.5 run fullthrottle; plot sweep')
	contains "$out" "Sweep of sprocket (6 of 23 varying results)" "plot sweep counts only what varies (results some points lack too)"
	out=$(evb -e 'set plot.terminal dumb; course flat 1; sweep sprocket 3 5 0.5 run fullthrottle show energy_kWh vmax_kmh; plot sweep')
	contains "$out" "energy_kWh (kWh)" "plot sweep: the shown columns come first, with units"
else
	skip "plot sweep counts only what varies" "no gnuplot"
	skip "plot sweep: shown columns first" "no gnuplot"
fi

# export / plot of a run whose series differ in length: the main table, said.
out=$(loud -e 'course flat 1; run fullthrottle; export ft.csv' 2>&1)
contains "$out" "note: run \"fullthrottle\" holds series of different lengths; this is its main table (11 series of 378 rows, from t); left out: curve_v[201]" \
    "bare export: the main table, and which series were left out"
same "$(head -1 ft.csv)" "t (s),x (m),v (km/h),a (m/s^2),i_m (A),i_b (A),v_b (V),p_b (kW),p_m (kW),p_drag (kW),mode" \
    "bare export wrote the main table"
evb -e 'course flat 1; run fullthrottle; export cv.csv curve_v curve_p_motor'
same "$(wc -l < cv.csv | tr -d ' ')" "202" "the other table by name"
if command -v gnuplot >/dev/null 2>&1; then
	out=$(loud -e 'course flat 1; run fullthrottle; set plot.terminal dumb; plot curve_p_motor' 2>&1)
	contains "$out" "note: curve_p_motor is not in the table of t (201 rows against 378); plotted against curve_v" \
	    "plot of a series of the other table: against that table's first series"
else
	skip "plot of a series of the other table" "no gnuplot"
fi

# File patterns expand in every file argument, in the argument layer.
mkdir -p my-gps
cp "$srcdir/data/cycles/udds.csv" my-gps/a.csv
cp "$srcdir/data/cycles/hwfet.csv" my-gps/b.csv
contains "$(loud -e 'markov build my-gps/*.csv' 2>&1)" "markov: built from 2 files" \
    "markov build my-gps/*.csv reads both files"
same "$(evb -e 'markov build my-gps/*.csv; result snippets' 2>&1)" \
    "$(evb -e 'markov build my-gps/a.csv my-gps/b.csv; result snippets' 2>&1)" \
    "the pattern gives what the names give"
same "$(evb -e 'markov build nothing/*.csv' 2>&1)" "-e:1: markov: no file matches nothing/*.csv" \
    "a pattern that matches nothing is an error"
same "$(evb -e 'run cycle my-gps/*.csv' 2>&1)" "-e:1: run: my-gps/*.csv matches 2 files (run cycle takes one)" \
    "a pattern for a one-file argument must match one file"
near "$(evb -e 'run cycle my-gps/a*.csv; result distance_km')" 11.990 0.001 \
    "a pattern matching one file is that file"
printf 'echo from a script\n' > one.evb
same "$(evb -e 'source o?e.evb')" "from a script" "source takes a pattern too"
cp my-gps/a.csv 'lit[1].csv'
near "$(evb -e 'run cycle lit[1].csv; result distance_km')" 11.990 0.001 \
    "a file whose name looks like a pattern is taken as written"
evb -e 'course flat 1; run fullthrottle; export out[2].csv t v'
[ -f 'out[2].csv' ]; ok "a new file named with [brackets] is written as named"

# help: examples that run, help live, help dte run, help generate, aligned columns.
loud -e 'help syntax' | sed -n '/^  /p' | sed 's/^  //' > syntax.evb
same "$(wc -l < syntax.evb | tr -d ' ')" "6" "help syntax shows six example lines"
evb syntax.evb > /dev/null 2>syntax.err
ok "every example of help syntax runs"
contains "$(evb -e 'help live')" "q       back to the prompt (the run is kept)" "help live lists the keys"
contains "$(evb -e 'help')" "help live" "help names the live topic"
out=$(evb -e 'help dte run')
contains "$out" "positive: an overestimate" "help dte run: the sign of an error"
contains "$out" "(eq. 7.9)" "help dte run: the equation numbers live in help"
case "$(evb -e 'help generate')" in *src/*|*.c\)*) false ;; *) true ;; esac
ok "help generate points at no source file"
same "$(evb -e 'help params' | awk '{ print index($0, " " $2 " ") }' | sort -u | wc -l | tr -d ' ')" "1" \
    "help params: every group starts in one column"
# (option lines only: a long description wraps under its own start)
out=$(evb -e 'help generate' | sed -n '/options:/,$p' | sed 1d | grep '^    [a-z]')
same "$(echo "$out" | awk '{ print index($0, $2) }' | sort -u)" "25" \
    "help generate: option descriptions start in one column"

# Messages: one prefix, vehicle use confirms.
same "$(evb -e 'dte merge nothing.dte' 2>&1 | grep -c 'dte: dte')" "0" "no doubled dte: prefix"
out=$(evb -e 'vehicle use sedan-ev; dte study 2 shard=0/2' 2>&1)
same "$out" "-e:1: dte study: shard=I/K and out=FILE go together (the shard's records are written to FILE for dte merge)" \
    "a sub-command's own prefix is not doubled"
contains "$(loud -e 'vehicle use sedan-ev' 2>&1)" "vehicle sedan-ev (" "vehicle use confirms"
contains "$(loud -e 'vehicle use sedan-ev' 2>&1)" "mass 1613 kg, pack 24.5 kWh" "with its mass and pack"
same "$(evb -e 'vehicle use sedan-ev' 2>&1)" "" "-q silences the confirmation"

# -q, the same for every command: no notes, no echo of kept results; tables print.
for c in 'run fullthrottle' 'size 137 km/h' 'run constspeed 100 km/h' 'lap' \
    'vehicle use sedan-ev; vstar aux=2kW' 'curve terminal' 'generate 5 km seed=1'; do
	same "$(evb -e "$c" 2>&1)" "" "-q: $c echoes none of its kept results"
done
contains "$(loud -e 'vehicle use sedan-ev; vstar aux=2kW')" "v_star_kmh 46.53473904 km/h" \
    "without -q vstar echoes its results like every run"
same "$(evb -e 'vehicle use sedan-ev; vstar aux=2kW; result v_star_kmh')" "46.53473904" \
    "-q: result prints what was asked"
contains "$(evb -e 'course flat 1; sweep sprocket 3 4 0.5 run fullthrottle show vmax_kmh')" " sprocket  vmax_kmh" \
    "-q: a table still prints"
contains "$("$EVBENCH" --help)" "no echo of a run's" "--help says what -q hides"

# A state of charge is in per cent (efficiencies are fractions): a bare 0.9 is
# taken as 0.9 %, with a note saying how to write 90 %; with a unit, no note.
same "$(loud -e 'set soc_init 0.9; show soc_init' 2>&1 | tail -n 2)" "note: soc_init 0.9 is read as 0.9 % (a bare number is in per cent here); for 90 % write 90
soc_init 0.9 %" "set soc_init 0.9: taken as written, with a note"
same "$(loud -e 'set soc_min 0.9 %; set soc_init 90; set grade 0.5' 2>&1 | grep -c note)" "0" \
    "no note with a unit, above 1 or for a grade"
same "$(evb -e 'set soc_init 0.9' 2>&1)" "" "-q: no note"
out=$(evb -e 'help soc_init')
contains "$out" "discharge, dte and reach always start from 100 %" "help soc_init names the runs that ignore it"
case "$out" in *"every run"*) false ;; *) true ;; esac; ok "help soc_init no longer says every run"

done_testing
