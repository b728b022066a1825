# The live views hold up: a shrink or a pane resize redraws cleanly (every line in
# its place, nothing left from the larger screen), a says which estimator it shows,
# the strip chart keeps the true DTE readable and marks estimators above its scale,
# and a Part I view offers only its own keys, shows the energy row and a distance
# axis with its unit that no terminal width cuts. Driven through tmux.
. "$srcdir/tests/bin/testlib.sh"
command -v tmux > /dev/null || { echo "# tmux missing"; exit 77; }
[ -n "${VALGRIND:-}" ] && { echo "# not under valgrind"; exit 77; }
cd "$TESTTMP" || exit 1
TMUX_SESSION=lv
. "$srcdir/tests/bin/tmuxlib.sh"
start() { T new-session -d -s lv -x "$1" -y "$2" "env -u DISPLAY -u WAYLAND_DISPLAY TERM=xterm HOME=$HOME EVBENCH_HISTFILE=/dev/null EVBENCH_DATADIR=$EVBENCH_DATADIR $EVBENCH -n -q"; wait_for "evbench>" || screen; }
# clean W H: the screen is one whole frame of W x H: the title on the first line,
# the key line on the last, the chart header once, no line longer than W
clean() {
	_s=$(T capture-pane -p -t lv)
	[ "$(echo "$_s" | head -1 | grep -c '^ evbench live')" = 1 ] &&
	    [ "$(echo "$_s" | grep -c 'evbench live')" = 1 ] &&
	    [ "$(echo "$_s" | grep -c 'versus distance')" = 1 ] &&
	    echo "$_s" | sed -n "${2}p" | grep -qE '^(space pause|showing|a run view)' &&
	    [ "$(echo "$_s" | awk '{ if (length($0) > m) m = length($0) } END { print m + 0 }')" -le "$1" ]
}
start 120 36
T send-keys -t lv 'vehicle use sedan-ev; set dte.train_n 20; dte live seed=5 speed=100' Enter
wait_for "evbench live DTE" 300; ok "dte live appears at 120x36"
T send-keys -t lv ' '
wait_for "[paused]" 20
T send-keys -t lv N N N N N N N N N N N N N N N N N N N N
wait_until 'screen | grep -q "distance  *2[0-9]\."' 30
wait_until 'clean 120 36' 20; ok "a whole frame at 120x36"
T resize-window -t lv -x 80 -y 24
wait_until 'clean 80 24' 30; ok "shrunk to 80x24: redrawn cleanly"
T resize-window -t lv -x 100 -y 30
wait_until 'clean 100 30' 30; ok "grown to 100x30: redrawn cleanly"
T resize-window -t lv -x 100 -y 40
wait_until 'clean 100 40' 30
T split-window -t lv -v -l 8 'sleep 30'
T select-pane -t lv:0.0
wait_until '[ "$(T display-message -p -t lv:0.0 "#{pane_height}")" -lt 40 ]' 20
h=$(T display-message -p -t lv:0.0 '#{pane_height}')
wait_until "T capture-pane -p -t lv:0.0 | sed -n '${h}p' | grep -q '^space pause'" 30; ok "a split pane ($h rows): the key line on the pane's last row"
# tmux keeps the bottom rows when it shrinks a pane, so the key line can be there
# before the view redraws: wait for the title too (it fails if no redraw comes).
wait_until "T capture-pane -p -t lv:0.0 | head -1 | grep -q '^ evbench live DTE'" 30; ok "a split pane: the title on its first row"
T resize-pane -t lv:0.0 -U 3
h2=$(T display-message -p -t lv:0.0 '#{pane_height}')
wait_until "T capture-pane -p -t lv:0.0 | sed -n '${h2}p' | grep -q '^space pause'" 30; ok "resize-pane to $h2 rows: redrawn for it"
wait_until '[ "$(T capture-pane -p -t lv:0.0 | grep -c "evbench live")" = 1 ]' 30
same "$(T capture-pane -p -t lv:0.0 | grep -c 'evbench live')" 1 "resize-pane: one title, nothing left over"
T kill-pane -t lv:0.1
T resize-window -t lv -x 80 -y 24
wait_until 'clean 80 24' 30
# The strip chart: outliers clipped with a marker; the true DTE uses the height.
s=$(screen)
contains "$s" "^ above the scale" "the chart says what ^ means"
echo "$s" | grep -A1 'versus distance' | tail -1 | grep -q '|.*\^'; ok "an estimator above the scale marked ^ on the top row"
top=$(echo "$s" | grep -A1 'versus distance' | tail -1 | sed 's/ *|.*//; s/ //g')
near "$top" 166 2 "chart top at 1.3 x the true DTE at the start (128 km), not at the outliers"
# a: which estimator it shows.
T send-keys -t lv a
wait_for "showing estimator 1, 1 km, only" 20; ok "a names the estimator it shows"
T send-keys -t lv a
wait_for "showing estimator 2, running, only" 20; ok "a again: the next one"
T send-keys -t lv a a a a a
wait_for "showing all 6 estimators" 20; ok "a: back to all, and says so"
T send-keys -t lv q
wait_for "evbench>" 30
T send-keys -t lv 'quit' Enter
wait_gone
T kill-server 2> /dev/null

# The chart's cells: braille dots under a UTF-8 locale, plain characters otherwise.
# braille: a line holding a character of U+2800..U+28FF (UTF-8 e2 a0..a3 xx)
braille() { LC_ALL=C grep -q "$(printf '\342')[$(printf '\240\241\242\243')]"; }
if locale -a 2> /dev/null | grep -qiE '^c\.utf-?8$'; then
	T new-session -d -s lv -x 80 -y 24 "env -u DISPLAY -u WAYLAND_DISPLAY LANG= LC_ALL=C.UTF-8 TERM=xterm HOME=$HOME EVBENCH_HISTFILE=/dev/null EVBENCH_DATADIR=$EVBENCH_DATADIR $EVBENCH -n -q"
	wait_for "evbench>"
	T send-keys -t lv 'course use tt-mountain; run constspeed 100 km/h live' Enter
	wait_for "evbench live run" 100
	T send-keys -t lv ' ' N N N N N
	wait_until 'screen | grep -q "distance  *[5-9]\."' 30
	s=$(screen)
	echo "$s" | grep -A12 'versus distance' | grep '|' | braille; ok "UTF-8 locale: the speed curve in braille cells"
	contains "$s" "speed (km/h) versus distance (⠶)" "UTF-8 locale: the legend names the braille curve"
	T send-keys -t lv q 'quit' Enter
	wait_gone
	T kill-server 2> /dev/null
else
	skip "braille cells under a UTF-8 locale" "no C.UTF-8 locale"
fi
T new-session -d -s lv -x 80 -y 24 "env -u DISPLAY -u WAYLAND_DISPLAY LANG=C LC_ALL=C TERM=xterm HOME=$HOME EVBENCH_HISTFILE=/dev/null EVBENCH_DATADIR=$EVBENCH_DATADIR $EVBENCH -n -q"
wait_for "evbench>"
T send-keys -t lv 'course use tt-mountain; run constspeed 100 km/h live' Enter
wait_for "evbench live run" 100
T send-keys -t lv ' ' N N N N N
wait_until 'screen | grep -q "distance  *[5-9]\."' 30
s=$(screen)
echo "$s" | grep -A1 'versus distance' | tail -1 | grep -q '|\*\*\*'; ok "C locale: the curve in plain * characters"
! echo "$s" | braille; ok "C locale: no braille"
T send-keys -t lv q 'quit' Enter
wait_gone
T kill-server 2> /dev/null

# Part I: run ... live.
start 80 24
T send-keys -t lv 'course use tt-mountain; run constspeed 100 km/h live' Enter
wait_for "evbench live run" 100; ok "run constspeed live appears"
T send-keys -t lv ' ' N N N N N N N N N N
wait_until 'screen | grep -q "distance  *1[0-9]\."' 30
s=$(screen)
contains "$s" "space pause  n step  N +1 km  +/- speed  p plot  ? help  q quit" "Part I key line: no a key"
contains "$s" "kWh used," "the energy row: energy used"
contains "$s" "kWh left" "the energy row: what the pack has left"
contains "$s" "distance (km)" "x axis named with its unit"
echo "$s" | grep 'distance (km)' | grep -qE ' 60\.[0-9] km$'; ok "the x axis end (60.7 km) whole at 80 columns"
T send-keys -t lv a
wait_for "a run view has no estimators" 20; ok "a in a run view says it does nothing here"
T send-keys -t lv '?'
wait_for "back to the prompt" 20
! screen | grep -q "cycle the estimators"; ok "the key help of a run view has no a"
T send-keys -t lv '?'
T resize-window -t lv -x 200 -y 40
wait_until 'clean 200 40' 30; ok "widened to 200x40: redrawn cleanly"
s=$(screen)
echo "$s" | grep 'distance (km)' | grep -qE ' 60\.[0-9] km$'; ok "the x axis end whole at 200 columns"
echo "$s" | grep -q 'motor current'; ok "the right-hand panel whole at 200 columns"
T send-keys -t lv q
wait_for "evbench>" 30
T send-keys -t lv 'run fullthrottle live' Enter
wait_for "evbench live run" 100
wait_for "kWh used" 50; ok "fullthrottle view: the energy row (from the battery power)"
T send-keys -t lv q
wait_for "evbench>" 30
T send-keys -t lv 'quit' Enter
wait_gone
T kill-server 2> /dev/null
done_testing
