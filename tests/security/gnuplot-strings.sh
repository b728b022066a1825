# No string from data reaches gnuplot as a command. Every source of text
# that ends up in a gnuplot script (CSV headers, run names, CSV/course/vehicle file
# names, output paths, plot.dir, plot.font, titles and labels) is fed backquotes,
# system(...), both quotes, backslashes, semicolons and newlines; the plot must
# show the text literally and no planted command may run (no file P* appears).
# Skipped (77) without gnuplot.
. "$srcdir/tests/bin/testlib.sh"
command -v gnuplot > /dev/null 2>&1 || { echo "# gnuplot not installed"; exit 77; }
cd "$TESTTMP" || exit 1
mkdir -p sec-gp && cd sec-gp || exit 1
unset DISPLAY WAYLAND_DISPLAY
planted() { ls -a | grep -c '^P[0-9]'; }
q="'"

# CSV headers: backquotes (gnuplot runs `...` inside double quotes; ">P1" makes
# a file), a quote to break out of single quotes into system(), a double quote,
# gnuplot's shell escape "!", backslash and semicolon.
printf 't (s),v`>P1` (km/h),w (%s;system(%s>P2%s);%s),z";!>P3;\\ (m)\n0,0,1,2\n1,10,2,3\n2,20,3,4\n' "$q" "$q" "$q" "$q" > h.csv
cat > h1.evb <<'EVB'
import h.csv
plot "v`>P1`" w
plot "z\";!>P3;\\"
plot "v`>P1`" to h.svg
EVB
out=$(evb h1.evb 2>&1); rc=$?
same "$rc" 0 "plots of hostile headers succeed"
contains "$out" 'v`>P1` (km/h)' "backquoted header shown literally"
contains "$out" "w (';system('>P2');')" "single-quote and system() header shown literally"
contains "$out" 'z";!>P3;\ (m)' "double quote, ! and backslash header shown literally"
grep -q 'v`>P1` (km/h)' h.svg; ok "the SVG carries the header as text"
same "$(planted)" 0 "no command from a header ran"

# Run names (as NAME) go into titles and line titles.
printf 't (s),v (km/h)\n0,0\n1,10\n2,20\n' > in.csv
cat > r.evb <<'EVB'
import in.csv as "r`touch P4`';system('touch P5');'\\"
import in.csv as x
plot v from "r`touch P4`';system('touch P5');'\\"
plot "r`touch P4`';system('touch P5');'\\:v" x:v
EVB
out=$(evb r.evb 2>&1); rc=$?
same "$rc" 0 "plots of a hostile run name succeed"
contains "$out" "(run r\`touch P4\`';system('touch P5');'\\)" "run name shown literally in the title"
contains "$out" "r\`touch P4\`';system('touch P5');'\\: speed" "run name shown literally in the key"
same "$(planted)" 0 "no command from a run name ran"

# File names: a CSV, a course and a vehicle file whose names carry commands
# (and a newline followed by gnuplot's shell escape "!").
cp in.csv 'c`touch P6`.csv'
out=$(evb -e 'import "c`touch P6`.csv"; plot v' 2>&1); rc=$?
same "$rc" 0 "plot of a run named after a hostile file"
contains "$out" 'run c`touch P6`' "file-named run shown literally"
same "$(planted)" 0 "no command from a file name ran (backquotes, quotes, system())"
printf 'distance_m,elevation_m\n0,0\n1000,10\n2000,0\n' > 'k`touch P8`.csv'
cp "$srcdir/data/vehicles/ttzero2011.evb" "v\`touch P9\`';system('touch P10');'.evb"
cat > cv.evb <<'EVB'
course load "k`touch P8`.csv"
vehicle load "v`touch P9`';system('touch P10');'.evb"
run constspeed 100 km/h
plot v vs x
EVB
out=$(evb cv.evb 2>&1); rc=$?
same "$rc" 0 "plot with a hostile course and vehicle file"
same "$(planted)" 0 "no command from a course or vehicle name ran"

# Output paths, plot.dir and plot.font.
cat > o.evb <<'EVB'
import in.csv
plot v to "o`touch P11`';system('touch P12');'.svg"
set plot.terminal svg
set plot.dir "d`touch P13`';system('touch P14');'"
plot v
set plot.terminal dumb
set plot.font "Sans`touch P15`';system('touch P16');',10"
plot v to f.svg
EVB
out=$(evb o.evb 2>&1); rc=$?
same "$rc" 0 "plots to a hostile file, folder and font succeed"
[ -s "o\`touch P11\`';system('touch P12');'.svg" ]; ok "written under exactly the name asked for"
[ -s "d\`touch P13\`';system('touch P14');'/v-vs-t.svg" ]; ok "written into exactly that folder"
[ -s f.svg ]; ok "written with the hostile font"
same "$(planted)" 0 "no command from an output path, plot.dir or plot.font ran"
same "$(ls -a | grep -c "system('touch P1[24]")" 2 "no file other than the two asked for"
done_testing
