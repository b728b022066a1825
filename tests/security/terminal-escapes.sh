# Issue 12: control characters from files never reach the terminal. A CSV header
# or file name holding ESC (a terminal escape sequence: clear screen, set title),
# BEL or a C1 control (U+009B, CSI) is shown escaped as \xHH, in listings,
# informational lines and error messages alike; printable UTF-8 stays as it is.
. "$srcdir/tests/bin/testlib.sh"
cd "$TESTTMP" || exit 1
mkdir -p sec-te && cd sec-te || exit 1
esc=$(printf '\033') bel=$(printf '\007') csi=$(printf '\302\233')
printf 't (s),v%s[2J%s]0;pwned%s (km/h),w%s31m,caf\303\251\n0,0,1,2\n1,10,2,3\n' "$esc" "$esc" "$bel" "$csi" > h.csv
out=$(evb -e 'import h.csv; runs' 2>&1)
case $out in *"$esc"*|*"$bel"*|*"$csi"*) false ;; *) true ;; esac; ok "no ESC, BEL or CSI byte reaches the terminal"
contains "$out" 'v\x1b[2J\x1b]0;pwned\x07' "ESC and BEL in a header shown as \\xHH"
contains "$out" 'w\xc2\x9b31m' "a UTF-8 C1 control shown as \\xHH"
contains "$out" "café" "printable UTF-8 kept"
cp h.csv "n${esc}]0;x${bel}.csv"
out=$("$EVBENCH" -n -e "import \"n${esc}]0;x${bel}.csv\"" 2>&1)
case $out in *"$esc"*|*"$bel"*) false ;; *) true ;; esac; ok "a file name with ESC: informational line escaped"
contains "$out" 'n\x1b]0;x\x07' "and shown as \\xHH"
out=$(evb -e "import h.csv; plot nosuch${esc}[31m" 2>&1)
case $out in *"$esc"*) false ;; *) true ;; esac; ok "an error message naming it is escaped too"
contains "$out" 'nosuch\x1b[31m' "as \\xHH"
out=$(evb -e "source missing${esc}[2J.evb" 2>&1)
same "$out" '-e:1: source: missing\x1b[2J.evb: No such file or directory' "a missing file's name escaped in the error"

# The front end's own messages (src/ui/main.c): a FILE, an option, the startup
# file's path from $XDG_CONFIG_HOME, all from outside, all escaped.
out=$("$EVBENCH" -n "gone${esc}]0;t${bel}.evb" 2>&1)
same "$out" 'evbench: gone\x1b]0;t\x07.evb: No such file or directory' "a missing FILE on the command line: named escaped"
out=$("$EVBENCH" -n "--x${esc}[2J" 2>&1)
case $out in *"$esc"*) false ;; *) true ;; esac; ok "an unknown option with ESC: no raw ESC"
contains "$out" "evbench: unrecognized option '--x\\x1b[2J'" "and named escaped"
out=$("$EVBENCH" -n -e 2>&1 | head -n 1)
same "$out" "evbench: option requires an argument -- 'e'" "a missing -e argument still says so"
mkdir -p "cfg${esc}[5m/evbench" && printf 'nosuchcommand\n' > "cfg${esc}[5m/evbench/init.evb"
out=$(XDG_CONFIG_HOME="$PWD/cfg${esc}[5m" "$EVBENCH" -q -e 'echo up' 2>&1)
case $out in *"$esc"*) false ;; *) true ;; esac; ok "a bad startup file under a path with ESC: no raw ESC"
contains "$out" 'cfg\x1b[5m/evbench/init.evb: the rest of the startup file was skipped' \
    "its path escaped in the message"
contains "$out" "up" "and the -e commands still run"

# The live view's title line shows the run name escaped (tmux renders what it gets:
# a raw ESC would vanish into an attribute change, the escaped one reads \x1b).
if command -v tmux > /dev/null && [ -z "${VALGRIND:-}" ]; then
	TMUX_SESSION=secte
	. "$srcdir/tests/bin/tmuxlib.sh"
	printf 'vehicle use sedan-ev\nset dte.train_n 4\ndte live seed=5 speed=1000 as "r%s[7mX"\n' "$esc" > live.evb
	T new-session -d -s secte -x 100 -y 30 "env TERM=xterm HOME=$HOME EVBENCH_HISTFILE=/dev/null EVBENCH_DATADIR=$EVBENCH_DATADIR $EVBENCH -n -q"
	wait_for "evbench>"
	T send-keys -t secte 'source live.evb' Enter
	wait_for "evbench live DTE" 300; ok "the live view starts"
	screen | grep -qF 'run r\x1b[7mX'; ok "its title line shows the run name escaped"
	T send-keys -t secte q
	T kill-server 2> /dev/null
else
	skip "the live view's title escaped" "no tmux"
	skip "its title line shows the run name escaped" "no tmux"
fi
done_testing
