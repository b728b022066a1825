# import and export (no gnuplot needed), and plot with gnuplot missing.
. "$srcdir/tests/bin/testlib.sh"
cd "$TESTTMP" || exit 1
mkdir -p export && cd export || exit 1

# Numbers written with 17 digits read back exactly: import + export is the identity.
printf 't (s),v (km/h),p (kW)\n0,0,1\n0.10000000000000001,0.33333333333333331,-2.5\n2,1e-300,3\n' > in.csv
out=$("$EVBENCH" -n -e 'import in.csv; export out.csv' 2>&1); rc=$?
same "$rc" 0 "import + export succeed"
same "$out" "imported 3 rows of 3 series from in.csv as run in
wrote out.csv" "import and export say what they did"
same "$(head -1 out.csv)" "t (s),v (km/h),p (kW)" "export header carries the units"
cmp -s in.csv out.csv; ok "export of an import reproduces the file byte for byte (%.17g)"
same "$(evb -e 'import in.csv; result rows; result columns')" "3
3" "import records rows and columns"
evb -e 'import in.csv; export sub.csv p t' > /dev/null
same "$(cat sub.csv)" "p (kW),t (s)
1,0
-2.5,0.10000000000000001
3,2" "export SERIES picks and orders the columns"
evb -e 'import in.csv as a; import in.csv as b; export results r.csv from a' > /dev/null
same "$(cat r.csv)" "name,value,unit
rows,3,
columns,3," "export results writes name,value,unit"

# Unit suffixes in the header: time_s is in s, speed_mps in m/s.
printf 'time_s,speed_mps,grade\n0,1.5,0\n1,2.5,0.01\n' > suffix.csv
evb -e 'import suffix.csv; export s2.csv' > /dev/null
same "$(head -1 s2.csv)" "time_s (s),speed_mps (m/s),grade" "import reads unit suffixes; no unit for others"
printf 'v [km/h],odd name (A)\n1,2\n' > brackets.csv
evb -e 'import brackets.csv; export b2.csv' > /dev/null
same "$(head -1 b2.csv)" "v (km/h),odd_name (A)" "import reads [unit] and (unit); blanks become _"
out=$(evb -e 'import logs/tsdc_trip42648.csv; result rows' 2>&1)
contains "$out" "301" "a relative name is looked for in the data folder"

# Refusals leave an existing file untouched and no temporary behind.
echo KEEP > keep.csv
out=$(evb -e 'import in.csv; export keep.csv v nosuch' 2>&1); rc=$?
same "$rc" 1 "unknown series: exit 1"
same "$out" "-e:1: export: run \"in\" has no series \"nosuch\" (runs lists them)" "unknown series message"
same "$(cat keep.csv)" "KEEP" "unknown series: existing file untouched"
out=$(evb -e 'import in.csv; export in.csv/x.csv' 2>&1); rc=$?
same "$rc" 1 "export into a non-folder: exit 1"
contains "$out" "in.csv/x.csv: Not a directory" "export into a non-folder names the error"
if [ "$(id -u)" != 0 ]; then
	mkdir ro && echo KEEP > ro/keep.csv && chmod 555 ro
	out=$(evb -e 'import in.csv; export ro/keep.csv' 2>&1); rc=$?
	same "$rc" 1 "unwritable folder: exit 1"
	contains "$out" "Permission denied" "unwritable folder: message"
	same "$(cat ro/keep.csv)" "KEEP" "unwritable folder: existing file untouched"
	chmod 755 ro
else
	skip "unwritable folder refused" "root writes into any folder"
fi
# /proc refuses new files even to root: the existing /proc/version stays as it is.
if [ -r /proc/version ]; then
	before=$(cat /proc/version)
	out=$(evb -e 'import in.csv; export /proc/version' 2>&1); rc=$?
	same "$rc" 1 "folder refusing new files: exit 1"
	contains "$out" "-e:1: export: /proc/version: " "folder refusing new files: message names the file"
	same "$(cat /proc/version)" "$before" "folder refusing new files: existing file untouched"
else
	skip "folder refusing new files" "no /proc/version"
fi
same "$(ls | grep -c '\.tmp\.')" "0" "no temporary files left"
same "$(evb -e 'export x.csv' 2>&1)" "-e:1: export: no run yet to export (import FILE.csv loads one)" "export with no run"
same "$(evb -e 'import in.csv; export results' 2>&1)" "-e:1: export: usage: export results FILE.csv|FILE.json [[from] RUN...]" "export results needs a file"

# import errors
out=$(evb -e 'import nosuch.csv' 2>&1); rc=$?
same "$rc" 1 "import of a missing file: exit 1"
contains "$out" "nosuch.csv: No such file or directory" "import names the missing file"
printf 'a,a\n1,2\n' > dup.csv
same "$(evb -e 'import dup.csv' 2>&1)" "-e:1: import: dup.csv: column 2 repeats the name \"a\"" "repeated column names refused"
printf 'a,b\n1,x\n' > bad.csv
same "$(evb -e 'import bad.csv' 2>&1)" "-e:1: import: bad.csv:2: column 2 (b): not a number \"x\"" "bad cells named by row and column"

# gnuplot missing: the message, a clean exit (status 1, no signal), nothing written.
out=$(EVBENCH_GNUPLOT=/nonexistent evb -e 'import in.csv; plot v to v.png' 2>&1); rc=$?
same "$rc" 1 "EVBENCH_GNUPLOT=/nonexistent: exit 1, no signal"
same "$out" "-e:1: plot: gnuplot not found (EVBENCH_GNUPLOT=/nonexistent is not an executable; install the Debian package gnuplot-nox, or set EVBENCH_GNUPLOT)" "EVBENCH_GNUPLOT=/nonexistent message"
# A PATH without gnuplot (keeping valgrind, which CI may run evbench under).
mkdir -p nogp
if p=$(command -v valgrind); then printf '#!/bin/sh\nexec %s "$@"\n' "$p" > nogp/valgrind; chmod +x nogp/valgrind; fi
out=$(PATH="$PWD/nogp" "$EVBENCH" -n -q -e 'import in.csv; plot v' 2>&1); rc=$?
same "$rc" 1 "gnuplot not in PATH: exit 1, no signal"
same "$out" "-e:1: plot: gnuplot not found (install the Debian package gnuplot-nox, or set EVBENCH_GNUPLOT)" "gnuplot not in PATH message"
[ ! -e v.png ]; ok "nothing written without gnuplot"

# Completion offers the recipes, the plot parameters and their choices.
same "$("$EVBENCH" -n --complete 'plot e')" "energy
errcurve" "plot e<Tab>: the recipes"
same "$("$EVBENCH" -n --complete 'set plot.t')" "plot.terminal
plot.timeout" "set plot.t<Tab>: the parameters"
same "$("$EVBENCH" -n --complete 'set plot.terminal ' | tr '\n' ' ')" "auto dumb png svg pdf window " "plot.terminal choices"
same "$("$EVBENCH" -n --complete 'plot v f')" "from
(files)" "plot v f<Tab>: from, else file names"
same "$("$EVBENCH" -n --complete 'export r')" "results
(files)" "export r<Tab>: results, else file names"
done_testing
