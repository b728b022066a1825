# Issue 12: input limits and odd files. A directory, FIFO or device where a script
# or vehicle file is expected gets a clear error (source DIR and vehicle load DIR
# used to succeed silently, vehicle load /dev/zero reset the vehicle); lines over
# 1 MiB are refused (not read forever); an error in init.evb is reported FILE:LINE:
# and the workbench still starts, -e still runs.
. "$srcdir/tests/bin/testlib.sh"
cd "$TESTTMP" || exit 1
mkdir -p sec-in && cd sec-in || exit 1
mkdir dir
same "$(evb -e 'source dir' 2>&1)" "-e:1: source: dir: is a directory, not a file" "source DIR refused"
same "$(evb -e 'set mass 500; vehicle load dir' 2>&1)" "-e:1: vehicle: dir: is a directory, not a file" "vehicle load DIR refused"
same "$(evb -e 'set mass 500; vehicle load /dev/zero' 2>&1)" "-e:1: vehicle: /dev/zero: not a regular file (a device)" "vehicle load /dev/zero refused"
mkfifo fifo
same "$(timeout 10 "$EVBENCH" -n -q -e 'source fifo' 2>&1)" "-e:1: source: fifo: not a regular file (a FIFO)" "source FIFO refused (would block)"
same "$(evb /dev/zero 2>&1; echo "rc=$?")" "error: /dev/zero: not a regular file (a device)
rc=1" "evbench /dev/zero refused"
mkfifo pipe.evb
( echo 'show mass' > pipe.evb & )
same "$(timeout 10 "$EVBENCH" -n -q pipe.evb 2>&1)" "mass 311 kg" "a pipe on the command line (evbench <(...)) is still a script"

# Line length: 1 MiB (man page); longer lines are refused, not read to the end.
head -c 2000000 /dev/zero | tr '\0' a > long.evb
same "$(timeout 20 "$EVBENCH" -n -q long.evb 2>&1; echo "rc=$?")" "long.evb:1: line longer than 1048576 bytes (the limit for a command line); is this a command script?
rc=1" "a 2 MB line in a script is refused"
same "$(head -c 5000000 /dev/zero | timeout 20 "$EVBENCH" -n -q 2>&1; echo "rc=$?")" "stdin:1: line longer than 1048576 bytes (the limit for a command line); is this a command script?
rc=1" "endless NULs on stdin stop at the limit"
same "$(evb -e "$(head -c 100000 /dev/zero | tr '\0' ' ')show mass" 2>&1)" "mass 311 kg" "a 100 kB -e line is fine"
grep -q '1 MiB' "$srcdir/man/evbench.1"; ok "the man page states the limit"

# init.evb: a bad line is reported with FILE:LINE:, the rest skipped, evbench runs.
mkdir -p "$XDG_CONFIG_HOME/evbench"
init="$XDG_CONFIG_HOME/evbench/init.evb"
printf 'set mass 400\nset mass -3\nset cda 9\n' > "$init"
out=$("$EVBENCH" -q -e 'show mass; show cda' 2>&1); rc=$?
same "$rc" 0 "-e still runs after a bad init.evb"
contains "$out" "$init:2: set: mass: -3 kg is out of range [1, 100000] kg" "the error names FILE:LINE:"
contains "$out" "evbench: $init: the rest of the startup file was skipped (evbench -n starts without it)" "and says what happened"
contains "$out" "mass 400 kg" "lines before the error took effect"
contains "$out" "cda 0.41 m^2" "lines after it did not"
out=$(echo 'show mass' | "$EVBENCH" -q 2>&1); rc=$?
same "$rc" 0 "the workbench still reads its commands"
contains "$out" "mass 400 kg" "and runs them"
mkdir -p "$XDG_CONFIG_HOME/evbench/x"; rm -f "$init"; mkdir "$init"
out=$("$EVBENCH" -q -e 'show mass' 2>&1); rc=$?
same "$rc" 0 "an init.evb that is a directory does not stop evbench"
contains "$out" "init.evb: is a directory, not a file" "and is reported"
rmdir "$init"
done_testing
