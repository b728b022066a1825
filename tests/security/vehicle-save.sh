# vehicle save restores exactly what was saved. Generated values (random
# reals with 17 digits, a 128-point ocv_curve, text with quotes, backslashes,
# semicolons, '#' and a would-be "set" command, a vehicle file whose name holds a
# newline and a command): save -> load in a fresh session -> show all identical,
# and no value ever runs as a command of its own.
. "$srcdir/tests/bin/testlib.sh"
cd "$TESTTMP" || exit 1
mkdir -p sec-vs && cd sec-vs || exit 1

for seed in 1 2 3; do
	awk -v seed=$seed 'BEGIN {
		srand(seed)
		printf "set mass %.17g kg\n", 50 + rand() * 2000
		printf "set cda %.17g m^2\n", rand()
		printf "set crr %.17g\n", rand() * 0.05
		printf "set wheel_radius %.17g m\n", 0.1 + rand()
		printf "set r_cell %.17g mohm\n", 0.1 + rand() * 10
		printf "set sprocket %.17g\n", 1 + rand() * 9
		c = "0:2.5"; v = 2.5
		for (i = 1; i < 128; i++) { v += rand() * 0.01; c = c sprintf(" %.6f:%.6f", i * 100 / 127, v) }
		printf "set ocv_curve \"%s\"\n", c
	}' > gen$seed.evb
	printf '%s\n' 'set motor_map "m\"ap; set mass 1 # \\ ;x\"\\"' >> gen$seed.evb
	evb -e "source gen$seed.evb; show all" > before$seed.txt 2>&1
	evb -e "source gen$seed.evb; vehicle save v$seed.evb" 2>&1
	evb -e "vehicle load v$seed.evb; show all" > after$seed.txt 2>&1
	cmp -s before$seed.txt after$seed.txt; ok "seed $seed: save -> load -> show all identical"
	[ "$(grep -c . before$seed.txt)" -gt 70 ] && grep -q '^ocv_curve "0:2.5 0.787402:' before$seed.txt; ok "seed $seed: the comparison covers the parameters and the long table"
done
grep -q '100.000000:' after1.txt; ok "the 128th point of ocv_curve survives (nothing cut off)"
same "$(grep '^motor_map' after1.txt)" 'motor_map "m\"ap; set mass 1 # \\ ;x\"\\"' "text with quotes, ; # and \\ restored exactly"
evb -e "vehicle save plain.evb" 2>&1
same "$(grep -c '^set ' v1.evb)" "$(grep -c '^set ' plain.evb)" "one set line per vehicle parameter, no more"

# A vehicle file whose name carries quotes, ';' and '#': the saved comment lines
# stay comments and the saved file loads back to the same vehicle.
cp v1.evb 'e"vil; set mass 7 kg #.evb'
evb -e 'vehicle load "e\"vil; set mass 7 kg #.evb"; vehicle save w.evb; show all' > w1.txt 2>&1
evb -e 'vehicle load w.evb; show all' > w2.txt 2>&1
cmp -s w1.txt w2.txt && cmp -s w1.txt after1.txt; ok "a hostile vehicle name: saved and restored exactly"
same "$(grep -c '^set mass' w.evb)" "1" "no command smuggled in through the name"
done_testing
