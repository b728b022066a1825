# Every kind of run has a result schema. The kinds are read from the sources (each
# run_new("KIND", ...)), so a new producer fails here until it is in the table below;
# each is made by a real command under EVBENCH_CHECK_RESULTS (which refuses a run with
# no schema or an undeclared result), and its kind is one help results lists.
. "$srcdir/tests/bin/testlib.sh"
cd "$TESTTMP" || exit 1
same "$EVBENCH_CHECK_RESULTS" "1" "the suite checks results against their schemas"

logs=$srcdir/data/logs
leaf=$logs/leafspy_2025-06-29_2109.csv
tum=$(shared_root data/logs/bmw_i3_tum/TripA01.csv) && tum=$tum/data/logs/bmw_i3_tum
printf 't_s,v_kmh\n0,0\n1,10\n2,20\n' > imp.csv
dte='vehicle use sedan-ev; set dte.train_n 4'
# KIND<TAB>a command that makes a run of it (the last run of the line).
table=$(cat << EOF
fullthrottle	run fullthrottle
constspeed	run constspeed 100 km/h
constpower	run constpower 20 kW
cycle	run cycle udds
log	run log $leaf
consumption	curve consumption
terminal	curve terminal
vstar	vehicle use sedan-ev; vstar
size	size 137 km/h
lap	course flat 1; lap
course	course use tt-mountain; course show
sweep	course flat 1; sweep sprocket 3 4 0.5 run fullthrottle
strategy	course flat 1; strategy
sprocket	course flat 1; strategy sprocket 3 3.4 0.2
budget	course flat 1; strategy curve 0.05 0.07 0.01
profile	seed 1; generate 600 s
tpm	seed 1; markov build
compare	seed 1; markov build; generate 20 km; markov compare
import	import imp.csv
discharge	vehicle use sedan-ev; discharge seed=2
reach	vehicle use sedan-ev; reach 50 km
dte	$dte; dte run seed=3
dtetrain	$dte; dte train
dtestudy	$dte; dte study 4 seed=1
dteshard	$dte; dte study 4 seed=1 shard=0/2 out=s0.txt
errcurve	dte errcurve
dtescore	$dte; dte score 4 seed=1
dteadapt	$dte; dte adapt 2 reps=2
fit	fit cda aux_power to $leaf apply=no
auxfit	vehicle use i3-tum; aux fit $tum/TripA01.csv $tum/TripA04.csv $tum/TripA17.csv $tum/TripB13.csv $tum/TripB29.csv $tum/TripB37.csv
EOF
)
declared=$(evb -e 'help results nosuch' 2>&1 | sed -n 's/.*declared for: //p' | tr -d ',')
kinds=$(grep -rhoE --include='*.c' 'run_new\("[a-z ]+"' "$srcdir/src" | sed 's/run_new("//; s/"$//' | sort -u)
[ "$(echo "$kinds" | wc -l)" -ge 29 ]; ok "the sources' run kinds are found ($(echo $kinds | wc -w))"
for k in $kinds; do
	case " $declared " in *" $k "*) ok "kind $k has a result schema (help results)" ;;
	*) false; ok "kind $k has a result schema (help results): declared for $declared" ;; esac
	cmd=$(printf '%s\n' "$table" | awk -F '\t' -v k="$k" '$1 == k { print $2; exit }')
	if [ -z "$cmd" ]; then
		false; ok "kind $k: a command that makes one is in this test's table"
		continue
	fi
	if [ "$k" = auxfit ] && [ -z "$tum" ]; then
		skip "$k: $cmd" "no shared data beside the source (set EVBENCH_SHARED)"
		continue
	fi
	out=$(evb -e "$cmd; runs" 2>&1); rc=$?
	same "$rc" 0 "$k: its command stores a run under the check"
	[ "$rc" -eq 0 ] || echo "$out" | tail -n 3 | sed 's/^/#   /'
	last=$(echo "$out" | grep '\[last\]' | sed 's/.*\[last\] (\([^)]*\)).*/\1/')
	same "$last" "$k" "$k: the command's last run is of that kind"
	for r in $(echo "$out" | sed -n 's/^[^ ]* .*(\([a-z]*\)): [0-9]* results.*/\1/p' | sort -u); do
		case " $declared " in *" $r "*) ;; *) false; ok "$k: its run of kind $r has a schema" ;; esac
	done
done
h=$(evb -e 'help results')
contains "$h" "usage: results [RUN...]" "help results: the results command's help"
for k in $kinds; do
	echo "$h" | grep -q "^  $k  *[^ ]"; ok "help results lists kind $k with its summary"
done
contains "$(evb -e 'help results fit')" "PARAM_se                   of PARAM its standard error" \
    "help results fit: a row per fitted parameter's standard error, in that parameter's unit"
# A fit's results are named after the parameters fitted, in their own units.
out=$(evb -e "fit cda aux_power to $leaf apply=no; results" 2>&1)
contains "$out" "cda_se " "fit: cda_se is set" && contains "$out" "aux_power_se " "fit: and aux_power_se"
same "$(echo "$out" | awk 'NF == 3 && ($1 == "aux_power" || $1 == "aux_power_se") { print $3 }' | tr '\n' ' ')" "W W " \
    "fit: aux_power and its SE in W, the parameter table's unit"
# dte replay (kind dte) and dte merge (kind dtestudy) are producers of kinds above too.
out=$(evb -e "set dte.train_n 4; dte replay $leaf; runs" 2>&1)
contains "$out" "(dte):" "dte replay makes a dte run, stored under the check"
evb -e "$dte; dte study 4 seed=1 shard=0/2 out=m0.txt; dte study 4 seed=1 shard=1/2 out=m1.txt" > /dev/null
contains "$(evb -e "dte merge m0.txt m1.txt; runs" 2>&1)" "[last] (dtestudy):" \
    "dte merge makes a dtestudy run, stored under the check"
done_testing
