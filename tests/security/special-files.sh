# A file is written beside its name and renamed over it (atomic-writes.sh), so a
# name that is not a regular file is refused instead of replaced: a FIFO or a link
# to /dev/null stays what it was (as root, export results /dev/full had replaced
# the device with a regular file), and a directory is named as one.
. "$srcdir/tests/bin/testlib.sh"
cd "$TESTTMP" || exit 1
mkdir -p sec-sf && cd sec-sf || exit 1
unset DISPLAY WAYLAND_DISPLAY
tmps() { ls -a "$@" 2>/dev/null | grep -c '\.tmp\.'; }

mkfifo fifo
out=$(evb -e 'run fullthrottle; export results fifo' 2>&1); rc=$?
same "$rc" 1 "export results to a FIFO: refused"
contains "$out" "fifo: not written: it is a FIFO, and a file is written by replacing it" "and says why"
[ -p fifo ]; ok "the FIFO is still a FIFO"

ln -s /dev/null nul
out=$(evb -e 'vehicle save nul' 2>&1); rc=$?
same "$rc" 1 "vehicle save to a link to /dev/null: refused"
contains "$out" "nul: not written: it is a device" "and says it is a device"
[ -L nul ] && [ "$(readlink nul)" = /dev/null ] && [ -c /dev/null ]; ok "the link and /dev/null are untouched"

for w in 'run fullthrottle; plot v to nul.png' 'run fullthrottle; export nul t v' \
    'course flat 1; sweep sprocket 3 4 1 run fullthrottle to nul.csv'; do
	ln -sf /dev/null "$(echo "$w" | sed 's/.* \(nul[.a-z]*\).*/\1/')"
	out=$(evb -e "$w" 2>&1)
	contains "$out" "not written: it is a device" "refused: $w"
done
[ -c /dev/null ]; ok "/dev/null is still a device"

mkdir d
contains "$(evb -e 'run fullthrottle; export results d' 2>&1)" "d: is a directory, not a file" \
    "export to a directory names it as one"
same "$(tmps . d)" "0" "no temporaries left"
done_testing
