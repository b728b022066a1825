# End-to-end tests of the Markov generator: markov build/show/save/load/thesis/compare/
# write and generate, with named cycles of the data folder.
. "$srcdir/tests/bin/testlib.sh"
cd "$TESTTMP" || exit 1
d="$srcdir/data/cycles"
B="markov build $d/udds.csv $d/hwfet.csv $d/us06.csv"

out=$(evb -e "$B; markov show; result matrices")
contains "$out" "TPM 3 (highway, less aggressive)" "markov show prints the four TPMs"
contains "$out" "   10 idle" "markov show lists mode 10 idle"
same "$(echo "$out" | tail -1)" "4" "markov show stores a tpm run with 4 matrices"
same "$(evb -e "$B; markov show; runs" | tail -1)" "$(evb -e "$B; runs" | tail -1)" "build stores the tpm run too"

g1=$(evb -e "$B; generate 20 km seed=3; results")
g2=$(evb -e "$B; generate 20 km seed=3; results")
g3=$(evb -e "$B; generate 20 km seed=4; results")
same "$g1" "$g2" "same seed: identical profile results"
[ "$g1" != "$g3" ]; ok "different seed: different results"
dist=$(evb -e "$B; generate 20 km seed=3; result distance_km")
awk -v x="$dist" 'BEGIN { exit !(x >= 20 && x < 20.1) }'; ok "generate 20 km stops at the first sample past 20 km ($dist)"
same "$(evb -e "$B; generate 30 min seed=1; result duration_s")" "1800" "generate 30 min lasts 1800 s"
same "$(evb -e "$B; generate 1:00:00 seed=1; result duration_s")" "3600" "generate 1:00:00 lasts 3600 s"
same "$(evb -e "$B; generate 1 h city=1 aggressive=1 seed=2; result city_frac")" "1" "city=1: all city"
same "$(evb -e "$B; generate 1 h city=0 aggressive=0 seed=2; result aggressive_frac")" "0" "aggressive=0: all less aggressive"
same "$(evb -e "$B; generate 2 h aggressive=1 seed=2; result aggressive_frac")" "1" "aggressive=1: all normal"
# aggressive_frac counts segments 0 and 2: the normal matrices, the only ones that
# keep modes 4 and 8 (the less aggressive 1 and 3 zero those columns, Sec. 6.2.4).
# Counted again from the profile's own series.
af=$(evb -e "$B; generate 3 h seed=11 aggressive=0.5 city=0.5; result aggressive_frac; export profile.csv")
counts=$(awk -F, 'NR > 1 { n++; if ($5 == 0 || $5 == 2) a++
	if ($4 == 4 || $4 == 8) { if ($5 == 0 || $5 == 2) g++; else b++ } }
	END { printf "%.10f %d %d\n", a / n, g, b }' profile.csv)
near "$af" "${counts%% *}" 1e-9 "aggressive_frac ($af) is the share of seconds in segments 0 and 2"
awk -v c="$counts" 'BEGIN { split(c, f, " "); exit !(f[2] > 0 && f[3] == 0 && c ~ /^0\.[1-9]/) }'
ok "modes 4 and 8 only in segments 0 and 2, the ones counted aggressive ($counts)"
v1=$(evb -e "$B; seed 9; generate 10 km; result max_speed_kmh")
v2=$(evb -e "$B; seed 9; generate 10 km; result max_speed_kmh")
same "$v1" "$v2" "without seed= the session seed makes it reproducible"

# Save, load, save: identical files; a loaded model generates the same profile.
evb -e "$B; markov save m1.txt; markov load m1.txt; markov save m2.txt"
cmp -s m1.txt m2.txt; ok "markov save/load round trip is byte-identical"
contains "$(head -1 m1.txt)" "evbench-markov 1" "model file has its header"
same "$(evb -e "markov load m1.txt; generate 20 km seed=3; results")" "$g1" "a loaded model generates the same profile"
echo "junk" > bad-model.txt
out=$(evb -e "markov load bad-model.txt" 2>&1)
contains "$out" 'bad-model.txt:1: expected "evbench-markov"' "a bad model file is refused naming its line"

# The profile as a drive cycle, read back by the trace loader.
evb -e "$B; generate 5 km seed=1; markov write p.csv"
same "$(head -2 p.csv)" "time_s,speed_mps
0,0" "markov write writes time_s,speed_mps from rest"
same "$(evb -e "markov build p.csv; result matrices")" "4" "a written profile builds a model"

out=$(evb -e "markov thesis")
contains "$out" "6  0.616  0.007  0.135" "markov thesis prints Figure 6.7 (row 6)"
contains "$out" "row sums: 0.999 1.002 0.999" "and the printed rows' sums"

out=$(evb -e "$B; generate 300 km seed=5 city=1 aggressive=1; markov compare; result tpm_maxdiff")
md=$(echo "$out" | tail -1)
awk -v x="$md" 'BEGIN { exit !(x >= 0 && x < 0.1) }'; ok "markov compare: transition frequencies near the TPM ($md)"
contains "$out" "mean micro-trip length km" "markov compare reports micro-trips"
contains "$out" "  TPM 0 (" "markov compare: a TPM by its segment number and name"
echo "$out" | grep -q '^  TPM 0 ([a-z ]*), from mode  *[1-9][0-9]*: ' && ! echo "$out" | grep -q 'from mode  *0:'
ok "markov compare: its rows by the mode they leave, from 1 as markov show numbers them"
contains "$(evb -e 'markov compare' 2>&1)" "no generated profile to compare" "compare needs a profile"
# A short profile has no row with 100 transitions: the section says so instead of
# ending empty, and tpm_rows_compared is 0.
out=$(evb -e "generate 30 km seed=2; markov compare; result tpm_rows_compared")
contains "$out" "  none: no row has 100 transitions in this profile" "markov compare: a short profile's empty TPM section says why"
same "$(echo "$out" | tail -n 1)" 0 "markov compare: no TPM row compared on 30 km"

# Errors name what was expected.
contains "$(evb -e "$B; generate 50" 2>&1)" "expected a distance with its unit" "generate 50 asks for a unit"
contains "$(evb -e "$B; generate 5 km city=2" 2>&1)" "city=2: expected a fraction in [0, 1]" "city=2 refused"
contains "$(evb -e "$B; generate 5 km speed=2" 2>&1)" "unknown option \"speed\"" "unknown option refused"
printf 'time_s,speed_mps\n0,0\n1,1\n1,2\n' > back.csv
contains "$(evb -e "markov build back.csv" 2>&1)" "back.csv:4: time 1 s is not after" "repeated time names the row"
printf 'time_s,speed\n0,0\n1,1\n' > nounit.csv
contains "$(evb -e "markov build nounit.csv" 2>&1)" "names no unit" "a speed column without unit is refused"
printf 'time_s,speed_kmh\n' > kmh.csv
awk -F, 'NR > 1 { printf "%s,%.10g\n", $1, $2 * 3.6 }' "$d/udds.csv" >> kmh.csv
same "$(evb -e "markov build kmh.csv; markov show" | head -3 | tail -1)" \
	"$(evb -e "markov build $d/udds.csv; markov show" | head -3 | tail -1)" "a km/h trace gives the same model"
same "$(evb -e "set markov.speed_unit km/h; markov build kmh.csv; result matrices")" "4" "markov.speed_unit is accepted"

# The default build reads the data folder's cycles/ (not-a-trace tables skipped).
mkdir -p dd/cycles empty/cycles
cp "$d/udds.csv" "$d/hwfet.csv" dd/cycles/
printf 'cycle,rows\nudds,1370\n' > dd/cycles/summary.csv
same "$(EVBENCH_DATADIR=$TESTTMP/dd evb -e 'markov build; markov show' | head -1)" \
	"markov model from 2 shipped cycles: 2 pieces, 2136 s; $(evb -e "markov build $d/udds.csv $d/hwfet.csv; markov show" | head -1 | sed 's/.*2136 s; //')" \
	"markov build without files uses cycles/*.csv and skips summary.csv"
contains "$(EVBENCH_DATADIR=$TESTTMP/empty evb -e 'markov build' 2>&1)" "no driving cycles in" "an empty cycles folder is a clear error"
contains "$(EVBENCH_DATADIR=$TESTTMP/empty evb -e 'generate 5 km' 2>&1)" "no driving cycles in" "generate without a model says why"
done_testing
