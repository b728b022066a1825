# The column vocabulary end to end (issue 14): the misreads of the issue fail loudly
# or read correctly; evbench's own exports read back; notes for unused columns.
. "$srcdir/tests/bin/testlib.sh"
cd "$TESTTMP" || exit 1
mkdir -p columns && cd columns || exit 1
udds="$srcdir/data/cycles/udds.csv"

ref=$(evb -e 'run cycle udds; result distance_km; result energy_kWh')
km=$(echo "$ref" | sed -n 1p); kwh=$(echo "$ref" | sed -n 2p)
near "$km" 11.99 0.005 "the shipped UDDS is 11.99 km"

# A plain speed column logged in km/h was read as m/s: 43 km, 16 kWh.
awk -F, 'NR == 1 { print "time_s,speed"; next } { printf "%s,%.17g\n", $1, $2 * 3.6 }' \
    "$udds" > plain.csv
out=$(evb -e 'run cycle plain.csv' 2>&1); rc=$?
same "$rc" 1 "a speed column without a unit is refused"
contains "$out" "column 2 (speed) names no unit; write it as speed_mps, speed_kmh, speed_mph" \
    "naming the column and the spellings accepted"
out=$(evb -e 'run cycle plain.csv speed=km/h; result distance_km; result energy_kWh')
near "$(echo "$out" | sed -n 1p)" "$km" 1e-6 "speed=km/h on the command line: 11.99 km"
near "$(echo "$out" | sed -n 2p)" "$kwh" 1e-9 "and the energy of the m/s file"

# speed_kmh, speed_mph and the export form were refused by run cycle.
awk -F, 'NR == 1 { print "time_s,speed_mph"; next } { printf "%s,%.17g\n", $1, $2 / 0.44704 }' \
    "$udds" > mph.csv
near "$(evb -e 'run cycle mph.csv; result distance_km')" "$km" 1e-6 "speed_mph reads"
evb -e 'run cycle udds as u; export out.csv t v from u' > /dev/null
same "$(head -1 out.csv)" "t (s),v (km/h)" "a cycle run exports t (s),v (km/h)"
out=$(evb -e 'run cycle out.csv; result distance_km; result energy_kWh')
near "$(echo "$out" | sed -n 1p)" "$km" 1e-6 "and the export reads back: 11.99 km"
near "$(echo "$out" | sed -n 2p)" "$kwh" 1e-9 "with the same energy"

# A grade_rad column was silently ignored.
awk -F, 'NR == 1 { print "time_s,speed_mps,grade_rad"; next } { print $1 "," $2 ",0.05" }' \
    "$udds" > rad.csv
awk -F, 'NR == 1 { print "time_s,speed_mps,grade_pct"; next } { printf "%s,%s,%.17g\n", $1, $2, 100 * sin(0.05) / cos(0.05) }' \
    "$udds" > pct.csv
erad=$(evb -e 'run cycle rad.csv; result energy_kWh')
epct=$(evb -e 'run cycle pct.csv; result energy_kWh')
near "$erad" "$epct" 1e-9 "grade_rad 0.05 is grade_pct 100 tan(0.05)"
awk -v a="$erad" -v b="$kwh" 'BEGIN { exit !(a > b + 0.5) }'; ok "and is used: $erad kWh uphill, $kwh flat"

# Notes: recognised but unused, and unknown columns.
printf 'time_s;speed_kmh;elevation_m;Heater [kW]\n0;0;5;1\n1;3,6;5;1\n2;7,2;5;1\n' > semi.csv
out=$("$EVBENCH" -n -e 'run cycle semi.csv' 2>&1)
contains "$out" "note: semi.csv: not used here, ignored: elevation_m (elevation)" "unused columns noted"
contains "$out" "note: semi.csv: not recognised, ignored: Heater [kW]" "unknown columns noted"
contains "$out" "distance_km 0.002 km" "decimal commas with ';': 3,6 km/h is 1 m/s, 2 m in all"
out=$("$EVBENCH" -n -e 'markov build semi.csv' 2>&1)
contains "$out" "note: semi.csv: not used here, ignored: elevation_m (elevation)" \
    "markov build notes them too"

# import: timestamps to seconds from the start; units through the vocabulary.
printf 'timestamp,Velocity [kph],odd\n2024-03-01T08:00:00Z,36,1\n2024-03-01T08:00:02.5Z,72,2\n' > ts.csv
evb -e 'import ts.csv; export ts2.csv' > /dev/null
same "$(cat ts2.csv)" "timestamp (s),Velocity (km/h),odd
0,36,1
2.5,72,2" "import: ISO 8601 to seconds from the start; kph is km/h"
out=$("$EVBENCH" -n -e 'import ts.csv' 2>&1)
contains "$out" "note: ts.csv: imported without a known unit" "import notes the unknown column"

printf 'unix_time,v (km/h)\n1709280000.5,1\n1709280001.5,2\n' > ux.csv
evb -e 'import ux.csv; export ux2.csv' > /dev/null
same "$(cat ux2.csv)" "unix_time (s),v (km/h)
0,1
1,2" "import: Unix seconds to seconds from the start"

# The same argument forms everywhere: temp=5 degC and temp=5degC.
a=$(evb -e 'discharge temp=5 degC seed=3; result temp_degC' 2>&1)
b=$(evb -e 'discharge temp=5degC seed=3; result temp_degC' 2>&1)
same "$a" "$b" "temp=5 degC is temp=5degC"
near "$(echo "$a" | tail -1)" 5 0 "and it is 5 degC"

# A real logger file (TUM BMW i3 drive log: ';', 10 Hz, a Latin-1 degree sign), when
# the shared data is there: run cycle's distance is the trapezoidal one of the file.
bmw=/work/shared/data/logs/bmw_i3_tum/TripA01.csv
if [ -r "$bmw" ]; then
	want=$(awk -F';' 'NR > 1 { if (NR > 2) d += 0.5 * (v + $2) / 3.6 * ($1 - t); t = $1; v = $2 }
	    END { printf "%.9f", d / 1000 }' "$bmw")
	out=$("$EVBENCH" -n -e "run cycle $bmw" 2>&1)
	contains "$out" "Ambient Temperature [" "BMW log: recognised columns noted as ignored"
	near "$(echo "$out" | sed -n 's/^distance_km \([0-9.]*\) km/\1/p')" "$want" 1e-6 \
	    "BMW log: run cycle drives its $want km"
fi

# help files and the man page list the vocabulary.
out=$(evb -e 'help files')
for w in time_s speed_kmh grade_rad elevation_m soc_pct lat_deg "Velocity [km/h]"; do
	contains "$out" "$w" "help files mentions $w"
done
done_testing
