# Sweeps with results some points lack, and grids: such a result is a series of the
# sweep run (NaN where missing) that plots skip and export writes as empty cells; a
# result of a 2-D sweep is drawn as a line per value of the other parameter.
. "$srcdir/tests/bin/testlib.sh"
cd "$TESTTMP" || exit 1
mkdir -p gaps && cd gaps || exit 1

# 1-D: 60 mph is reached with sprockets 4 and 4.5 only (95.19 km/h top speed at 5).
sw='course flat 1; sweep sprocket 4 6 0.5 run fullthrottle show t_0_60mph_s'
out=$(evb -e "$sw; runs")
contains "$out" "series: sprocket[5] t_0_60mph_s[5] " "a result 3 of 5 points lack is a series of the run"
t4=$(evb -e 'course flat 1; set sprocket 4; run fullthrottle; result t_0_60mph_s')
evb -e "$sw; export s.csv sprocket t_0_60mph_s from sweep"
same "$(sed -n 1p s.csv)" "sprocket,t_0_60mph_s (s)" "export: the header"
near "$(awk -F, '$1 == 4 { print $2 }' s.csv)" "$t4" 1e-9 "export: the point equals the single run"
same "$(awk -F, 'NR > 1 && $2 == "" { n++ } END { print n + 0 }' s.csv)" "3" \
    "export: empty cells where 60 mph is not reached"
evb -e "$sw; run fullthrottle; export s2.csv t v from fullthrottle" > /dev/null
[ "$(wc -l < s2.csv)" -gt 100 ] && ! grep -q ',$\|,,' s2.csv; ok "export of a run without gaps: no empty cells"
# The figure's script and data (no gnuplot needed): NaN rows that gnuplot skips.
evb -e "$sw; plot t_0_60mph_s vs sprocket from sweep to a.gp"
same "$(grep -c ' NaN$' a-evb.dat)" "3" "plot to FILE.gp: the missing points are NaN (skipped)"
same "$(wc -l < a-evb.dat | tr -d ' ')" "5" "plot to FILE.gp: a row per point"
contains "$(cat a.gp)" "(3 of 5 points lack it)" "the title says how many points lack it"
contains "$(cat a.gp)" "with linespoints" "points between gaps are drawn as points"
if command -v gnuplot > /dev/null 2>&1; then
	out=$(evb -e "set plot.terminal dumb; $sw; plot t_0_60mph_s vs sprocket from sweep" 2>&1)
	contains "$out" "t_0_60mph_s vs sprocket (3 of 5 points lack it)" "plot: drawn, saying how many lack it"
	case "$out" in *"no series"*|*error*) false ;; *) true ;; esac; ok "plot: no error"
else
	skip "plot: drawn, saying how many lack it" "no gnuplot"
	skip "plot: no error" "no gnuplot"
fi

# 2-D: a line per mass, none for a mass where no point has the result.
grid='course flat 1; sweep sprocket 4 5 0.5 mass 200 300 50 run fullthrottle show t_0_60mph_s vmax_kmh'
v=$(evb -e 'course flat 1; set sprocket 4.5; set mass 250 kg; run fullthrottle; result t_0_60mph_s')
evb -e "$grid; plot t_0_60mph_s vs sprocket from sweep to g.gp"
same "$(ls g-grid*.dat | tr '\n' ' ')" "g-grid0.dat g-grid1.dat g-grid2.dat " "grid: a data block per mass"
near "$(awk '$1 == 4.5 { print $2 }' g-grid1.dat)" "$v" 1e-9 "grid: mass 250 kg, sprocket 4.5 equals the single run"
same "$(grep -c NaN g-grid1.dat)" "1" "grid: sprocket 5 lacks it (skipped)"
contains "$(cat g.gp)" "title 'mass 200 kg'" "grid: the legend names the mass"
contains "$(cat g.gp)" "title 'mass 300 kg'" "grid: the last mass too"
contains "$(cat g.gp)" "t_0_60mph_s vs sprocket by mass (3 of 9 points lack it)" "grid: the title"
evb -e "$grid; plot t_0_60mph_s vs mass from sweep to m.gp"
same "$(ls m-grid*.dat | tr '\n' ' ')" "m-grid0.dat m-grid1.dat " "grid vs mass: no line for sprocket 5 (no point has it)"
contains "$(cat m.gp)" "title 'sprocket 4.5'" "grid vs mass: the legend names the sprocket"
evb -e "$grid; plot sweep to p.gp"
contains "$(cat p.gp)" "t_0_60mph_s vs sprocket by mass" "plot sweep of a grid: the first shown result by mass"
same "$(evb -e "$grid; plot vmax_kmh vs energy_kWh from sweep" 2>&1 | tail -1)" \
    "-e:1: plot: run \"sweep\" is a grid over sprocket and mass: plot RESULT vs sprocket or vs mass from sweep (a line per value of the other)" \
    "grid: another x would mix the masses: refused with the way"
same "$(evb -e "$grid; plot vmax_kmh t_0_60mph_s vs sprocket from sweep" 2>&1 | tail -1)" \
    "-e:1: plot: run \"sweep\" is a grid over sprocket and mass: plot one result at a time (a line per value of the other parameter)" \
    "grid: two results at once refused"

# A point the vehicle cannot give (pack power V^2/4R_b below the 26.3 kW of 150 km/h
# from r_cell 30 mohm on) is a gap, said why, not an energy held at the pack's limit.
sw='course flat 1; sweep r_cell 10 50 20 run constspeed 150 km/h show energy_kWh'
e10=$(evb -e 'course flat 1; set r_cell 10 mohm; run constspeed 150 km/h; result energy_kWh')
out=$("$EVBENCH" -n -e "$sw" 2>&1)
near "$(echo "$out" | awk '$1 == 10 { print $2 }')" "$e10" 1e-4 "refused points: the feasible point equals the single run"
same "$(echo "$out" | awk '$1 == 30 || $1 == 50 { print $2 }' | tr '\n' ' ')" "- - " \
    "refused points are gaps (-), not energies"
contains "$out" "note: at r_cell = 30 mohm: a gap: run: this vehicle cannot give it: 480 of 480 steps" \
    "a gap says why"
evb -e "$sw; export r.csv r_cell energy_kWh from sweep"
same "$(awk -F, 'NR > 1 && $2 == "" { n++ } END { print n + 0 }' r.csv)" "2" "export: empty cells at the refused points"
contains "$(evb -e 'course flat 1; sweep mass 200 300 100 run constspeed 0 km/h' 2>&1)" \
    "sweep: at mass = 200 kg: run: speed: expected" "a bad argument still stops the sweep"
done_testing
