# Figures a report can use: axis labels and keys in words with units, keys off the
# data, the TPM panels named by segment type and numbered by mode, the pack's
# capacity on the energy figure, the profile's key of segment types; every recipe
# readable on the text terminal (character heat map for tpm); plot ... to FILE.gp
# saving a script and its data that gnuplot renders outside evbench. Skipped (77)
# without gnuplot.
. "$srcdir/tests/bin/testlib.sh"
. "$srcdir/tests/bin/pngcheck.sh"
command -v gnuplot > /dev/null 2>&1 || { echo "# gnuplot not installed"; exit 77; }
cd "$TESTTMP" || exit 1
mkdir -p figures && cd figures || exit 1
unset DISPLAY WAYLAND_DISPLAY
has_png=0
gnuplot -e 'print GPVAL_TERMINALS' 2>&1 | grep -Eq '(^| )(pngcairo|png)( |$)' && has_png=1

# The text terminal (the default without a display).
out=$(evb -e 'seed 1; markov build; plot tpm' 2>&1); rc=$?
same "$rc" 0 "plot tpm on the text terminal"
contains "$out" "city                                    city, less aggressive" "tpm text: panels named city / city, less aggressive"
contains "$out" "highway                                 highway, less aggressive" "tpm text: and highway"
contains "$out" "from\\to    1  2  3  4  5  6  7  8  9 10" "tpm text: columns numbered as modes 1-10"
contains "$out" "     10 |" "tpm text: rows numbered to mode 10"
contains "$out" 'probability: " " 0, "." up to 0.11' "tpm text: the shade scale is given"
contains "$out" "      7 |             @@" "tpm text: city mode 7 goes to mode 5 with p near 1, shaded @@"
[ "$(echo "$out" | awk '{ if (length($0) > m) m = length($0) } END { print m }')" -le 112 ]; ok "tpm text: fits the shade legend's width"

out=$(evb -e 'seed 1; markov build; generate 50 km; plot profile' 2>&1); rc=$?
same "$rc" 0 "plot profile on the text terminal"
contains "$out" "speed (km/h)" "profile text: y axis in words with unit"
contains "$out" "time (s)" "profile text: x axis in words with unit"
contains "$out" "city *******" "profile text: key names segment type city with its character"
contains "$out" "highway, less aggressive" "profile text: and the other segment types present"
[ "$(echo "$out" | grep -c '\*')" -gt 10 ]; ok "profile text: the speed trace is drawn, not only the grid"

out=$(evb -e 'course use tt-mountain; size 137 km/h; plot energy' 2>&1)
contains "$out" "pack capacity (11.8 kWh)" "energy: the pack's capacity in the key with its value"
contains "$out" "battery energy used (kWh)" "energy: y axis in words with unit"
contains "$out" "distance (km)" "energy: x axis in words"
out=$(evb -e 'seed 3; dte run; plot dte' 2>&1)
contains "$out" "distance to empty (km)" "dte: y axis in words"
contains "$out" "1 km average" "dte: the 1 km estimator in words"
contains "$out" "regression" "dte: the regression estimator in words"
contains "$out" "true DTE" "dte: the true DTE named"

# FILE.gp: the script and its data, rendered by gnuplot alone from its folder.
mkdir -p gp
out=$("$EVBENCH" -n -e 'course use tt-mountain; lap; plot lap to gp/lap.gp' 2>&1); rc=$?
same "$rc" 0 "plot lap to FILE.gp"
contains "$out" "wrote gp/lap.gp (data: gp/lap-lap.dat)" "FILE.gp: says what it wrote"
[ -s gp/lap-lap.dat ] && [ "$(wc -l < gp/lap-lap.dat)" -gt 100 ]; ok "FILE.gp: the data file beside it"
grep -q "^plot 'lap-lap.dat' using 1:2" gp/lap.gp; ok "FILE.gp: the data read by its relative name"
! grep -q "$TESTTMP" gp/lap.gp; ok "FILE.gp: no absolute path in the script"
! grep -q 'EOD' gp/lap.gp; ok "FILE.gp: no inline datablock left"
grep -q 'set key below' gp/lap.gp; ok "lap: the key below the axes, off the data"
if [ $has_png = 1 ]; then
	(cd gp && gnuplot -e "set terminal pngcairo size 640,400 noenhanced; set output 'lap.png'" lap.gp 2> err.txt)
	same "$(cat gp/err.txt)" "" "FILE.gp: gnuplot renders it without a word on stderr"
	png_ok gp/lap.png 640 400; ok "FILE.gp: a 640x400 PNG from the saved script"
	sed 's/lw 2 title .speed./lw 4 title '"'"'lap speed'"'"'/' gp/lap.gp > gp/restyled.gp
	(cd gp && gnuplot -e "set terminal pngcairo size 640,400 noenhanced; set output 'restyled.png'" restyled.gp 2> err2.txt)
	png_ok gp/restyled.png 640 400; ok "FILE.gp: restyled outside evbench and rendered again"
	out=$(evb -e 'seed 1; markov build; plot tpm to tpm.png; generate 20 km; plot profile to prof.png; course use tt-mountain; size 137 km/h; plot energy to energy.png' 2>&1)
	png_ok tpm.png 900 600; ok "tpm PNG"
	png_ok prof.png 900 600; ok "profile PNG"
	png_ok energy.png 900 600; ok "energy PNG"
else
	skip "FILE.gp rendered by gnuplot" "no png terminal"
fi
out=$(cd gp && gnuplot -e 'set terminal dumb size 80,25 nofeed noenhanced mono' lap.gp 2>&1)
contains "$out" "corner limit" "FILE.gp: renders on the text terminal too"
out=$(evb -e 'seed 1; markov build; plot tpm to gp/t.gp' 2>&1)
out=$(cd gp && gnuplot -e 'set terminal dumb size 100,40 nofeed noenhanced mono' t.gp 2>&1)
contains "$out" "from\\to    1  2" "FILE.gp of tpm: the text heat map from gnuplot alone"

# Hostile and wrong names.
out=$(evb -e "course use tt-mountain; size 137 km/h; plot energy to \"it's \`touch P1\`.gp\"" 2>&1); rc=$?
same "$rc" 0 "FILE.gp with a quote and backquotes in the name"
grep -q "^plot 'it''s \`touch P1\`-energy.dat' using" "it's \`touch P1\`.gp"; ok "FILE.gp: the data file name quoted (quote doubled)"
(gnuplot -e 'set terminal dumb size 80,25' "it's \`touch P1\`.gp" > /dev/null 2>&1)
same "$(ls | grep -c '^P1')" 0 "FILE.gp: gnuplot runs no command from the name"
same "$(evb -e 'course use tt-mountain; size 137 km/h; plot energy to nodir/x.gp' 2>&1 | tail -1)" "-e:1: plot: nodir/x-energy.dat: No such file or directory" "FILE.gp into a missing folder: an error naming the file"
[ ! -e nodir ]; ok "FILE.gp into a missing folder: nothing made"
tab=$(printf 'a\tb.gp')
same "$(evb -e "course use tt-mountain; size 137 km/h; plot energy to \"$tab\"" 2>&1 | tail -1)" "-e:1: plot: the file name holds control characters; refused" "FILE.gp with a control character in the name: refused"
same "$(ls | grep -c '^a.b')" 0 "FILE.gp refused: nothing written"
done_testing
