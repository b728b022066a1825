# plot through a real gnuplot: text and file terminals, labels, sync, errors from
# gnuplot, a gnuplot that dies or is killed, and the recipe scripts. Skipped (77)
# without gnuplot.
. "$srcdir/tests/bin/testlib.sh"
. "$srcdir/tests/bin/pngcheck.sh"
command -v gnuplot > /dev/null 2>&1 || { echo "# gnuplot not installed"; exit 77; }
cd "$TESTTMP" || exit 1
mkdir -p plot && cd plot || exit 1
unset DISPLAY WAYLAND_DISPLAY
printf 't (s),v (km/h),p (kW)\n0,0,1\n1,10,2.5\n2,25,4\n3,30,3\n4,32,1\n' > in.csv

# Text plots (no display): labels with units, title with the run, 80 columns.
out=$(evb -e 'import in.csv; plot v' 2>&1); rc=$?
same "$rc" 0 "dumb plot succeeds"
contains "$out" "time (s)" "dumb plot shows the x label in words with unit"
contains "$out" "speed (km/h)" "dumb plot shows the y label in words with unit"
contains "$out" "v vs t: imported in (run in)" "dumb plot title names the run"
same "$(echo "$out" | awk '{ if (length($0) > m) m = length($0) } END { print m }')" "80" "dumb plot is 80 columns wide off a terminal"
out=$(evb -e 'import in.csv; plot v p vs t' 2>&1)
contains "$out" "p (kW)" "second unit labelled on the right"

# Files by extension, complete when announced, no temporaries left.
out=$("$EVBENCH" -n -e 'import in.csv; set plot.size 640x400; plot v p to a.png; plot v to a.svg; plot v to a.pdf' 2>&1); rc=$?
same "$rc" 0 "file plots succeed"
contains "$out" "wrote a.png
wrote a.svg
wrote a.pdf" "each file announced"
png_ok a.png 640 400; ok "a.png is a 640x400 PNG"
grep -q '<svg' a.svg; ok "a.svg is SVG"
same "$(head -c 5 a.pdf)" "%PDF-" "a.pdf is PDF"
same "$(ls | grep -c '\.tmp\.')" "0" "no temporary files left"
same "$(evb -e 'import in.csv; plot v to a.jpg' 2>&1)" "-e:1: plot: \"a.jpg\": unknown file type; expected a name ending in .png, .svg or .pdf (a figure) or .gp (its gnuplot script and data)" "unknown extension refused"
same "$(evb -e 'import in.csv; set plot.size big; plot v to b.png' 2>&1)" "-e:1: set: plot.size: expected WIDTHxHEIGHT in pixels, each 100 to 10000 (e.g. 900x600), got \"big\"" "bad plot.size refused at set"
[ ! -e b.png ]; ok "nothing written with a bad plot.size"

# plot.terminal png writes plot.dir/NAME.png, creating the folder.
out=$("$EVBENCH" -n -e 'import in.csv; set plot.terminal png; set plot.dir out/figs; plot v; plot p from in' 2>&1)
contains "$out" "wrote out/figs/v-vs-t.png" "plot.terminal png names the file after the plot"
png_ok out/figs/v-vs-t.png 900 600; ok "default plot.size 900x600"
png_ok out/figs/p-vs-t-in.png 900 600; ok "from RUN adds the run to the name"

# With DISPLAY set but no window terminal in this gnuplot, auto falls back to text.
if ! gnuplot -e 'print GPVAL_TERMINALS' 2>&1 | grep -Eq '(^| )(qt|wxt|x11)( |$)'; then
	out=$(DISPLAY=:99 evb -e 'import in.csv; plot v' 2>&1)
	contains "$out" "speed (km/h)" "DISPLAY without a window terminal: text plot"
fi

# Overlays: series of several runs, each against its own x.
printf 't (s),v (km/h)\n0,0\n2,20\n' > other.csv
out=$("$EVBENCH" -n -q -e 'import in.csv; import other.csv; plot in:v other:v vs t to ov.png' 2>&1); rc=$?
same "$rc" 0 "overlay of two imported runs"
png_ok ov.png 900 600; ok "overlay written"
same "$(evb -e 'import in.csv; plot nosuch:v' 2>&1)" "-e:1: plot: no run called \"nosuch\" (runs lists them)" "overlay with an unknown run"

same "$(evb -e 'import in.csv; set plot.terminal window; plot v' 2>&1)" "-e:1: plot: plot.terminal is window, but there is no display (DISPLAY is not set); set plot.terminal dumb, or plot to a file" "window without a display refused"

# Refusals with the command that makes a suitable run.
same "$(evb -e 'plot energy' 2>&1)" "-e:1: plot: energy: no size run (try: course use tt-mountain; size 137 km/h)" "recipe without its run says how to make one"
same "$(evb -e 'import in.csv; plot fullthrottle from in' 2>&1)" "-e:1: plot: fullthrottle: run \"in\" is a import run; this plot needs a fullthrottle run (try: run fullthrottle)" "recipe refuses a run of another kind"
same "$(evb -e 'import in.csv; plot nosuch' 2>&1)" "-e:1: plot: run \"in\" has no series \"nosuch\"" "unknown series"
same "$(evb -e 'plot v' 2>&1)" "-e:1: plot: no run yet to plot (import FILE.csv loads one; runs lists them)" "no run yet"
same "$(evb -e 'import in.csv; plot v vs' 2>&1)" "-e:1: plot: \"vs\" needs a series name after it" "vs without a series"

# gnuplot rejecting a command: its message is reported, the file is not written.
echo KEEP > r.png
out=$(EVBENCH_GNUPLOT="$srcdir/tests/bin/fake-gnuplot-rejects" evb -e 'import in.csv; plot v to r.png' 2>&1); rc=$?
same "$rc" 1 "rejected plot: exit 1"
contains "$out" "-e:1: plot: gnuplot: line " "rejected plot: gnuplot's message reported"
contains "$out" "no datablock named \$nosuch" "rejected plot: the message itself"
same "$(cat r.png)" "KEEP" "rejected plot: existing file untouched"

# A gnuplot that dies: reported, clean exit (no SIGPIPE death), no file, no temporary.
out=$(EVBENCH_GNUPLOT="$srcdir/tests/bin/fake-gnuplot-dies" evb -e 'import in.csv; plot v to d.png' 2>&1); rc=$?
same "$rc" 1 "gnuplot dying at once: exit 1"
same "$out" "-e:1: plot: gnuplot exited (status 3): fake-gnuplot: giving up after one line; the next plot starts a new one" "gnuplot dying at once: reported with its stderr"
awk 'BEGIN { print "t,v"; for (i = 0; i < 20000; i++) print i "," i % 97 }' > big.csv
out=$(FAKE_GNUPLOT_LINES=6 EVBENCH_GNUPLOT="$srcdir/tests/bin/fake-gnuplot-dies" evb -e 'import big.csv; plot v to d.png' 2>&1); rc=$?
same "$rc" 1 "gnuplot dying mid-plot (EPIPE): exit 1, not killed by SIGPIPE"
contains "$out" "-e:1: plot: gnuplot exited (status 3)" "gnuplot dying mid-plot: reported"
contains "$out" "input cut after 6 lines" "gnuplot dying mid-plot: its stderr reported"
out=$(FAKE_GNUPLOT_CLOSE=1 EVBENCH_GNUPLOT="$srcdir/tests/bin/fake-gnuplot-dies" evb -e 'import in.csv; plot v to d.png' 2>&1); rc=$?
same "$rc" 1 "gnuplot closing its input (EPIPE on our write): exit 1, not killed by SIGPIPE"
same "$out" "-e:1: plot: gnuplot exited (status 3): fake-gnuplot: closed its input; the next plot starts a new one" "EPIPE: reported with its stderr"
[ ! -e d.png ] && [ "$(ls | grep -c '\.tmp\.')" = 0 ]; ok "dead gnuplot: no file, no temporary"

# Killed between two plots of one session: noticed, and the next plot works.
children() { for f in /proc/[0-9]*/stat; do { read -r cp _ _ pp _ < "$f"; } 2> /dev/null && [ "$pp" = "$1" ] && echo "$cp"; done; }
mkfifo cmds
"$EVBENCH" -n < cmds > kill.out 2>&1 &
pid=$!
exec 3> cmds
echo 'import in.csv; plot v to k1.png' >&3
i=0; while [ ! -e k1.png ] && [ $i -lt 100 ]; do sleep 0.1; i=$((i + 1)); done
gp=$(children $pid)
[ -n "$gp" ] && kill -9 $gp
sleep 0.3
echo 'plot v to k2.png' >&3
exec 3>&-
wait $pid; rc=$?
same "$rc" 0 "session with a killed gnuplot goes on"
contains "$(cat kill.out)" "plot: gnuplot was killed by signal 9 since the last plot; starting a new one" "killed gnuplot reported"
png_ok k2.png 900 600; ok "the next plot works with a new gnuplot"

# The next plot after a death starts a new gnuplot (FAKE_GNUPLOT_ONCE: the second works).
FAKE_GNUPLOT_ONCE="$TESTTMP/plot/once" EVBENCH_GNUPLOT="$srcdir/tests/bin/fake-gnuplot-dies" \
    "$EVBENCH" -n -e 'import in.csv' -e 'plot v to o1.png' > once.out 2>&1; rc1=$?
FAKE_GNUPLOT_ONCE="$TESTTMP/plot/once" EVBENCH_GNUPLOT="$srcdir/tests/bin/fake-gnuplot-dies" \
    "$EVBENCH" -n -e 'import in.csv' -e 'plot v to o2.png' >> once.out 2>&1; rc2=$?
same "$rc1 $rc2" "1 0" "fake gnuplot dies once, then the real one plots"

# Every recipe script (built by tests/unit/t-plot from constructed runs) is accepted
# by this gnuplot on the text and the PNG terminal without a word on stderr.
mkdir -p gp
EVBENCH_PLOTSCRIPT_DIR="$TESTTMP/plot/gp" "$builddir/tests/unit/t-plot" > /dev/null
for f in gp/*.gp; do
	rn=$(basename "$f" .gp)
	{ echo 'set terminal dumb size 100,30 nofeed noenhanced mono'; cat "$f"; echo 'unset multiplot'; } | gnuplot > "gp/$rn.txt" 2> "gp/$rn.err"
	same "$(cat "gp/$rn.err")" "" "recipe $rn: gnuplot accepts it (dumb)"
	{ echo 'set terminal pngcairo size 800,500 noenhanced'; echo "set output 'gp/$rn.png'"; cat "$f"; echo 'unset multiplot'; echo 'unset output'; } | gnuplot 2> "gp/$rn.err2"
	same "$(cat "gp/$rn.err2")" "" "recipe $rn: gnuplot accepts it (pngcairo)"
	png_ok "gp/$rn.png" 800 500; ok "recipe $rn: PNG written"
done
same "$(ls gp/*.gp | wc -l | tr -d ' ')" "10" "ten scripts checked (eight recipes, a series plot, an overlay)"
done_testing
