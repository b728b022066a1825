# The command line (getopt_long): combined short options, long forms, order of -e
# texts and files, errors; where the data comes from (build tree, installed copy,
# the user's presets and cycles under $XDG_DATA_HOME/evbench).
. "$srcdir/tests/bin/testlib.sh"
cd "$TESTTMP" || exit 1
same "$("$EVBENCH" -nqe 'show mass')" "mass 311 kg" "-nqe COMMANDS: short options combine"
same "$("$EVBENCH" --no-init --quiet --eval 'show mass')" "mass 311 kg" "--no-init --quiet --eval COMMANDS"
same "$("$EVBENCH" -nq --eval='set mass 400; show mass')" "mass 400 kg" "--eval=COMMANDS"
same "$("$EVBENCH" -n --qui -e 'show mass')" "mass 311 kg" "a long option abbreviated while unambiguous"
echo 'set mass 500' > five.evb
echo 'show mass' > show.evb
same "$("$EVBENCH" -nq -e 'set mass 400' show.evb five.evb -e 'show mass' | tr '\n' ,)" \
    "mass 400 kg,mass 500 kg," "-e texts and FILEs run in command-line order"
echo 'show mass' > ./-dash.evb
same "$("$EVBENCH" -nq -- -dash.evb)" "mass 311 kg" "after --, a FILE may start with -"
same "$(echo 'show mass' | "$EVBENCH" -nq -)" "mass 311 kg" "FILE - reads standard input"
mkdir -p "$XDG_CONFIG_HOME/evbench" && echo 'set mass 600' > "$XDG_CONFIG_HOME/evbench/init.evb"
same "$("$EVBENCH" -qe 'show mass')" "mass 600 kg" "the startup file runs without -n"
same "$("$EVBENCH" -q --no-init -e 'show mass')" "mass 311 kg" "--no-init skips it"
rm "$XDG_CONFIG_HOME/evbench/init.evb"
out=$("$EVBENCH" --version)
contains "$out" "evbench " "--version names the program"
contains "$out" "License GPL-3.0-or-later" "--version gives the licence"
out=$("$EVBENCH" --help)
for o in --eval --interactive --quiet --no-init --help --version --complete; do
	contains "$out" "$o" "--help lists $o"
done
"$EVBENCH" --bogus > out.txt 2> err.txt; same $? 2 "an unknown long option: exit 2"
contains "$(cat err.txt)" "unrecognized option '--bogus'" "an unknown long option is named"
"$EVBENCH" -x > /dev/null 2> err.txt; same $? 2 "an unknown short option: exit 2"
"$EVBENCH" -n -e > /dev/null 2> err.txt; same $? 2 "-e without commands: exit 2"
contains "$(cat err.txt)" "requires an argument" "-e without commands says so"
same "$("$EVBENCH" --dump-man=bogus 2>&1)" "evbench: --dump-man takes commands, params, columns or results" "--dump-man=WHAT checked"

# The user's presets and cycles ($XDG_DATA_HOME/evbench), listed with their folder.
u="$XDG_DATA_HOME/evbench"
mkdir -p "$u/vehicles" "$u/cycles"
printf 'set mass 1234\n' > "$u/vehicles/mine.evb"
printf 'set mass 999\n' > "$u/vehicles/sedan-ev.evb"
printf 'time_s,speed_mps\n0,0\n1,1\n2,2\n3,2\n4,1\n5,0\n' > "$u/cycles/tiny.csv"
out=$(evb -e 'vehicle list')
contains "$out" "mine                 $u/vehicles" "vehicle list shows a user preset with its folder"
contains "$out" "sedan-ev             $u/vehicles" "and a user preset of a shipped name first"
contains "$out" "sedan-ev             $EVBENCH_DATADIR/vehicles (hidden by the user's)" \
    "the shipped preset it hides is marked"
contains "$out" "ttzero2011           $EVBENCH_DATADIR/vehicles (in use)" "shipped presets with theirs"
same "$(evb -e 'vehicle use mine; show mass')" "mass 1234 kg" "vehicle use takes a user preset"
same "$(evb -e 'vehicle use sedan-ev; show mass')" "mass 999 kg" "the user's preset of a shipped name wins"
same "$(evb -e 'run cycle tiny; result duration_s' 2>&1 | tail -1)" "$(evb -e "run cycle $u/cycles/tiny.csv; result duration_s" 2>&1 | tail -1)" \
    "run cycle NAME finds a user cycle"
same "$(XDG_DATA_HOME= HOME="$TESTTMP/h2" sh -c 'mkdir -p "$HOME/.local/share/evbench/vehicles"; echo "set mass 321" > "$HOME/.local/share/evbench/vehicles/h.evb"; "$EVBENCH" -nq -e "vehicle use h; show mass"')" \
    "mass 321 kg" "without XDG_DATA_HOME: ~/.local/share/evbench"
rm -r "$u"

# Which shipped data: the build tree's program finds the source tree's data/ through
# src/evbench-datadir beside it; a copy elsewhere (as installed) never does.
if [ -z "${VALGRIND:-}" ]; then
	srcdata=$(cd "$srcdir/data" && pwd -P)
	dir=$(env -u EVBENCH_DATADIR "$EVBENCH" -nq -e 'vehicle list' | awk '$1 == "ttzero2011" { print $2 }')
	same "$(cd "$dir" 2> /dev/null && pwd -P)" "$srcdata/vehicles" \
	    "the build tree's program reads the source tree's data/"
	mkdir -p copy && cp "$builddir/src/evbench" copy/
	out=$(env -u EVBENCH_DATADIR copy/evbench -nq -e 'vehicle list' 2>&1)
	dir=$(echo "$out" | awk '$1 == "ttzero2011" { print $2 }')
	[ -z "$dir" ] || [ "$(cd "$dir" && pwd -P)" != "$srcdata/vehicles" ]
	ok "a copy outside the build tree does not read it (it reads the installed data)"
	if grep -q '\.gcda' copy/evbench; then
		# gcc's -fprofile-arcs writes each object's absolute .gcda path into the program.
		skip "no build or source path is compiled into the program" "a coverage build holds its .gcda paths"
	else
		! grep -qF "$builddir" copy/evbench && ! grep -qF "$(cat "$builddir/src/evbench-datadir")" copy/evbench
		ok "no build or source path is compiled into the program"
	fi
else
	skip "which data folder the program finds" "under valgrind /proc/self/exe is valgrind"
fi
done_testing
