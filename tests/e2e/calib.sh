#!/bin/sh
# Calibration from logs: fit and aux fit refuse bad input with why (always run),
# and, when the project's shared data is beside the source tree (../shared, or
# $EVBENCH_SHARED), the i3-tum preset is reproduced from its public starting
# values on the TUM trips, with held-out run log errors.
. "$srcdir/tests/bin/testlib.sh"
cd "$TESTTMP" || exit 1

# --- bad input, on shipped data ---
out=$(evb -e "fit cdx to $srcdir/data/logs/leafspy_2025-06-29_2109.csv" 2>&1)
contains "$out" "cdx is not a parameter: fittable parameters are cda crr crr.per_degc eta_m" \
    "unknown parameter refused with the fittable list"
out=$(evb -e "fit sprocket to $srcdir/data/logs/leafspy_2025-06-29_2109.csv" 2>&1)
contains "$out" "sprocket cannot be fitted: fittable parameters are cda" \
    "a parameter outside the fittable list refused"
out=$(evb -e 'fit cda crr to' 2>&1)
contains "$out" "fit: no logs to fit to" "fit with no logs refused"
out=$(evb -e "fit cda crr $srcdir/data/logs/leafspy_2025-06-29_2109.csv" 2>&1)
contains "$out" "no \"to\" between the parameters and the logs" "fit without 'to' refused"
out=$(evb -e 'fit cda to nosuch.csv' 2>&1)
contains "$out" "nosuch.csv" "a missing log file refused by name"
out=$(evb -e "fit cda crr to $srcdir/data/logs/leafspy_2025-06-29_2109.csv apply=maybe" 2>&1)
contains "$out" "apply=maybe: expected yes or no" "apply=maybe refused"
# The loss model's coefficients are fitted under it, eta_m and eta_mc are not.
leaf=$srcdir/data/logs/leafspy_2025-06-29_2109.csv
out=$(evb -e "set motor_losses coefficients; fit eta_m to $leaf" 2>&1)
contains "$out" "eta_m is not used while motor_losses is coefficients" \
    "fit eta_m under the loss model refused"
out=$(evb -e "fit loss_ki to $leaf" 2>&1)
contains "$out" "loss_ki is not used while motor_losses is constant" \
    "fit loss_ki under the constant model refused"
# A log of time and speed only (a user format over the UDDS trace).
mkdir -p xdg/evbench/logformats
printf 'time=time_s\nspeed=speed_mps\nspeed.unit=m/s\n' > xdg/evbench/logformats/plain.evb
out=$(XDG_DATA_HOME="$PWD/xdg" evb -e "fit cda to $srcdir/data/cycles/udds.csv" 2>&1)
contains "$out" "udds has no battery power (neither a power column nor voltage and current): nothing to compare the model with" \
    "a log without battery channels refused with why"
out=$(XDG_DATA_HOME="$PWD/xdg" "$EVBENCH" -n -e "set crr.per_degc 0.8; run log $srcdir/data/cycles/udds.csv" 2>&1)
contains "$out" "road load: the log has no ambient temperature: crr and rho as set" \
    "run log with crr.per_degc on a log without ambient says crr is as set"
out=$(evb -e "set crr.per_degc 3" 2>&1)
contains "$out" "crr.per_degc" "crr.per_degc beyond 2 % per degC refused"
out=$(XDG_DATA_HOME="$PWD/xdg" evb -e "aux fit $srcdir/data/cycles/udds.csv" 2>&1)
contains "$out" "udds has no auxiliary (heater + A/C) power channel" \
    "aux fit on a log without aux power refused"
# LeafSpy: 21-27 degC only, too narrow for two slopes.
out=$(evb -e "aux fit $srcdir/data/logs/leafspy_2025-06-29_2109.csv" 2>&1)
contains "$out" "a heating and a cooling slope need at least 10 degC of spread" \
    "aux fit over 6 degC of ambient refused"
# A fit on the shipped LeafSpy trip runs and, with apply=no, changes nothing.
out=$(evb -e "vehicle use sedan-ev; fit cda aux_power to $srcdir/data/logs/leafspy_2025-06-29_2109.csv apply=no; show cda; result trips; result leafspy_2025-06-29_2109.energy_err_pct" 2>&1)
contains "$out" "cda 0.67 m^2" "apply=no leaves cda as it was"
same "$(echo "$out" | tail -2 | head -1)" 1 "result trips = 1"
near "$(echo "$out" | tail -1)" 0 20 "the LeafSpy trip's energy error after the fit is a result"

shared=""
for d in "${EVBENCH_SHARED:-}" "$srcdir/../shared" "$srcdir/../../shared"; do
	if [ -n "$d" ] && [ -r "$d/data/logs/summary.csv" ]; then shared=$d/data/logs/bmw_i3_tum; break; fi
done
if [ -z "$shared" ]; then
	skip "fit on the TUM trips" "no shared data beside the source (set EVBENCH_SHARED)"
	done_testing
	exit
fi

# --- the i3-tum preset, reproduced from its public starting values ---
all=""
for t in A01 A04 A17 A32 B13 B29 B32 B37; do all="$all $shared/Trip$t.csv"; done
fitset="$shared/TripA01.csv $shared/TripA32.csv $shared/TripB32.csv $shared/TripB37.csv"
public='vehicle use i3-tum; set cda 0.69; set crr 0.008; set eta_m 0.92; set regen_eff 0.65; set aux_power 300 W; set aux.per_degc 100; set aux.t_comfort 18'
nres=9
out=$(evb -e "$public; aux fit $all as af; result v.per_degc; result v.per_degc_se; result v.t_comfort_C; result two.heat_per_degc; result two.heat_per_degc_se; result two.cool_per_degc; result two.cool_per_degc_se; result best_two_slope; show aux.per_degc" 2>&1)
r() { echo "$out" | tail -n "$nres" | sed -n "$1p"; }
near "$(r 1)" 115.8 0.1 "aux fit: v slope 115.8 W/degC (the preset's)"
ok "$(awk -v x="$(r 1)" -v s="$(r 2)" 'BEGIN { exit !(s > 0 && x > 3 * s) }')" \
    "aux fit: v slope positive by more than 3 SE ($(r 1) +- $(r 2))"
near "$(r 3)" 21.2 0.05 "aux fit: comfort 21.2 degC"
ok "$(awk -v h="$(r 4)" -v hs="$(r 5)" -v c="$(r 6)" -v cs="$(r 7)" \
    'BEGIN { exit !(h > 2 * hs && c > 2 * cs && h > c) }')" \
    "two slopes: heating $(r 4) and cooling $(r 6) W/degC, both above 2 SE, heating steeper"
same "$(r 8)" 0 "aux fit keeps the v: two slopes do not lower AICc by 2"
contains "$(r 9)" "aux.per_degc 115.8" "aux fit sets aux.per_degc"

# Both models offered: the slopes' difference with its SE, and model=two-slope sets it.
nres=7
out=$(evb -e "$public; aux fit $all model=two-slope; result two.heat_minus_cool; result two.heat_minus_cool_se; result set_two_slope; show aux.shape; show aux.per_degc; show aux.per_degc_cool; show aux.t_comfort" 2>&1)
near "$(r 1)" "$(awk -v h=142.3 -v c=75.65 'BEGIN { print h - c }')" 0.1 "heating - cooling slope 66.7 W/degC"
ok "$(awk -v d="$(r 1)" -v s="$(r 2)" 'BEGIN { exit !(s > 20 && s < 50 && d / s < 2.5) }')" \
    "its SE $(r 2) W/degC: not even 2.5 SE from equal slopes"
same "$(r 3)" 1 "model=two-slope: set_two_slope 1"
same "$(r 4)" "aux.shape two-slope" "model=two-slope sets aux.shape"
contains "$(r 5)" "aux.per_degc 142.3" "aux.per_degc is the heating slope"
contains "$(r 6)" "aux.per_degc_cool 75.6" "aux.per_degc_cool the cooling slope"
contains "$(r 7)" "aux.t_comfort 17.5" "aux.t_comfort the balance temperature"
nres=1
out=$(evb -e "vehicle use i3-tum; aux fit $all apply=no model=v2" 2>&1)
contains "$out" "model=v2: expected best, v or two-slope" "bad model= refused with the choices"

nres=10
out=$(evb -e "$public; fit cda crr eta_m regen_eff aux_power to $fitset; result cda; result cda_se; result crr; result crr_se; result eta_m; result regen_eff; result aux_power; result aux_power_se; result identifiable; show cda" 2>&1)
near "$(r 1)" 0.470 0.0025 "fit: cda 0.470 m^2 (the preset's)"
near "$(r 3)" 0.0119 0.00006 "fit: crr 0.0119 (the preset's)"
near "$(r 5)" 0.818 0.001 "fit: eta_m 0.818"
near "$(r 6)" 0.913 0.001 "fit: regen_eff 0.913"
near "$(r 7)" 952 5 "fit: aux_power 952 W"
ok "$(awk -v x="$(r 1)" -v s="$(r 2)" 'BEGIN { exit !(x > 0.4 && x < 0.8 && s > 0 && s < 0.1) }')" \
    "cda $(r 1) +- $(r 2) m^2: a car's drag area, with a stated SE"
ok "$(awk -v x="$(r 3)" -v s="$(r 4)" 'BEGIN { exit !(x > 0.006 && x < 0.015 && s > 0 && s < x / 2) }')" \
    "crr $(r 3) +- $(r 4): a tyre's, with a stated SE"
ok "$(awk -v x="$(r 7)" -v s="$(r 8)" 'BEGIN { exit !(x > 0 && s > 0) }')" \
    "aux_power $(r 7) +- $(r 8) W"
same "$(r 9)" 1 "four summer and winter trips determine all five (identifiable 1)"
contains "$(r 10)" "cda 0.4699" "the vehicle is left set to the fit"

# The fit's own table, and the same numbers as the preset.
out=$("$EVBENCH" -n -e "$public; fit cda crr eta_m regen_eff aux_power to $fitset" 2>&1)
contains "$out" "fit to 4 trips, 490 windows of 10 s" "fit says what it compared"
contains "$out" "TripB37              142" "fit prints each trip's windows"
contains "$out" "the vehicle's parameters are now set to the fit" "fit says it set the vehicle"
plist="cda crr eta_m regen_eff aux_power aux.per_degc aux.t_comfort"
shows=""; for p in $plist; do shows="$shows; show $p"; done
want=$(evb -e "vehicle use i3-tum$shows")
got=$(evb -e "$public; aux fit $all; fit cda crr eta_m regen_eff aux_power to $fitset$shows" | tail -7)
i=0
for p in $plist; do
	i=$((i + 1))
	a=$(echo "$got" | sed -n "${i}p" | awk '{ print $2 }')
	b=$(echo "$want" | sed -n "${i}p" | awk '{ print $2 }')
	near "$a" "$b" "$(awk -v b="$b" 'BEGIN { print 0.006 * (b < 0 ? -b : b) }')" \
	    "i3-tum's $p ($b) is what the cited fit gives ($a)"
done

# Held out: run log on every trip after the fit reports its error.
trips="A01 A04 A17 A32 B13 B29 B32 B37"
runs=""; for t in $trips; do runs="$runs; run log $shared/Trip$t.csv aux=log; result energy_err_pct"; done
errs=$(evb -e "$public; fit cda crr eta_m regen_eff aux_power to $fitset$runs" 2>&1 | grep -E '^[-+]?[0-9.]+(e[-+]?[0-9]+)?$' | tail -8)
same "$(echo "$errs" | wc -l | tr -d ' ')" 8 "run log gives a number for each of the 8 trips"
i=0
for t in $trips; do
	i=$((i + 1))
	err=$(echo "$errs" | sed -n "${i}p")
	case $t in
	A01|A32|B32|B37) lim=10; what=fitted ;;
	B13) lim=40; what="held out (2.8 km)" ;;
	*) lim=8; what="held out" ;;
	esac
	near "$err" 0 $lim "run log Trip$t after the fit ($what): energy error $err % within $lim %"
	echo "# Trip$t energy_err_pct $err"
done
# The preset predicts a held-out trip with its own aux model (no logged heater).
err=$(evb -e "vehicle use i3-tum; run log $shared/TripB29.csv; result energy_err_pct" 2>&1 | tail -1)
near "$err" 0 10 "i3-tum on held-out B29 with its aux model: $err %"
echo "# i3-tum B29 aux=model energy_err_pct $err"

# --- the loss model (motor_losses coefficients) on the same trips ---
# It does not bring the road load to the public values: its speed terms are
# road-load terms in disguise (k_i w and crr m g v are both proportional to v
# with one gear, k_w w^3 and drag to v^3; only braking windows tell them apart),
# the data drive k_i and k_w to 0, and the residual is larger than the constant
# model's 4.42 kW (no term proportional to the shaft power). The preset keeps the
# constant model; these pin what the loss model says, so a change is seen.
loss='set motor_losses coefficients; set loss_kc 0.05; set loss_ki 0.5; set loss_kw 5e-7; set loss_c 0'
nres=6
out=$(evb -e "$public; $loss; fit cda crr regen_eff aux_power loss_kc loss_ki loss_kw to $fitset; result cda; result cda_se; result crr; result loss_kc; result rms_kW; result applied" 2>&1)
near "$(r 1)" 0.5554 0.0005 "loss model: cda 0.555 +- $(r 2) m^2, still below the public 0.69"
near "$(r 3)" 0.01881 0.00005 "loss model: crr 0.0188, further from the public 0.008"
near "$(r 4)" 0.4457 0.0005 "loss model: loss_kc 0.446 W/Nm^2 (copper, the one loss the trips determine)"
near "$(r 5)" 4.632 0.002 "loss model: residual 4.63 kW rms (constant model 4.42)"
same "$(r 6)" 0 "loss model: not applied (not well determined)"
contains "$out" "crr and loss_ki cannot be told apart from these trips (correlation -1.00" \
    "loss model: iron loss and rolling resistance not separable, said"
contains "$out" "cda and loss_kw cannot be told apart from these trips (correlation -1.00" \
    "loss model: windage and drag not separable, said"
contains "$out" "loss_ki stopped at its bound 0" "loss model: the data drive k_i to 0, said"
# The summer trips alone give the public drag area within one SE; the winter ones
# a rolling resistance three times the public one: the seasons disagree about
# the road load, which one set of parameters cannot follow.
nres=3
out=$(evb -e "$public; $loss; fit cda crr regen_eff aux_power loss_kc to $shared/TripA01.csv $shared/TripA32.csv apply=no; result cda; result cda_se; result crr" 2>&1)
near "$(r 1)" 0.6725 0.0005 "loss model, summer trips: cda 0.673 +- $(r 2) m^2"
ok "$(awk -v x="$(r 1)" -v s="$(r 2)" 'BEGIN { d = x - 0.69; exit !((d < 0 ? -d : d) < s) }')" \
    "loss model, summer trips: the public 0.69 m^2 within one SE"
out=$(evb -e "$public; $loss; fit cda crr regen_eff aux_power loss_kc to $shared/TripB32.csv $shared/TripB37.csv apply=no; result crr" 2>&1)
near "$(echo "$out" | tail -1)" 0.02737 0.0001 "loss model, winter trips: crr 0.027"
# Public cda and crr, regen_eff 1 (where the data put it), the copper and iron
# losses and aux_power fitted: held-out errors no better than the constant model's.
errs=$(evb -e "$public; $loss; set regen_eff 1; set loss_kw 0; fit aux_power loss_kc loss_ki to $fitset$runs" 2>&1 | grep -E '^[-+]?[0-9.]+(e[-+]?[0-9]+)?$' | tail -8)
same "$(echo "$errs" | wc -l | tr -d ' ')" 8 "run log gives a number for each of the 8 trips"
i=0
for t in $trips; do
	i=$((i + 1))
	err=$(echo "$errs" | sed -n "${i}p")
	case $t in
	A01|A32|B32|B37) lim=12; what=fitted ;;
	B13) lim=40; what="held out (2.8 km)" ;;
	*) lim=8; what="held out" ;;
	esac
	near "$err" 0 $lim "loss model, public road load: run log Trip$t ($what): $err % within $lim %"
	echo "# loss model Trip$t energy_err_pct $err"
done

# --- the road load at the logged ambient temperature ---
# rho.source ambient (dry air at the logged temperature and the standard pressure
# at the logged elevation: 1.23 kg/m^3 at -3 degC, 1.09 at 31 degC, against the
# fixed 1.13) and crr.per_degc 0.8 (UN R117 Annex 6's temperature correction for
# passenger-car tyres, from crr.t_ref 25 degC) halve the trips' energy errors, but
# the drag area stays at 0.48, far below the public 0.69, and fitting the
# temperature coefficient drives it to its bound (2 %/degC, beyond the literature's
# 0.5-1): the winter trips need more road load than cold air and cold tyres give.
# These pin what the physical model says, so a change is seen; the preset keeps
# the fixed rho and a temperature-free crr (its notes give these numbers).
phys='set rho.source ambient; set crr.per_degc 0.8'
nres=11
out=$(evb -e "$public; $phys; fit cda crr eta_m regen_eff aux_power to $fitset; result cda; result cda_se; result crr; result crr_se; result eta_m; result aux_power; result aux_power_se; result rms_kW; result applied; result TripA01.energy_err_pct; result TripB37.energy_err_pct" 2>&1)
near "$(r 1)" 0.4849 0.0005 "ambient road load: cda 0.485 +- $(r 2) m^2, still below the public 0.69"
ok "$(awk -v x="$(r 1)" -v s="$(r 2)" 'BEGIN { exit !(0.69 - x > 4 * s) }')" \
    "ambient road load: the public 0.69 m^2 is more than 4 SE away"
near "$(r 3)" 0.01150 0.00005 "ambient road load: crr 0.0115 +- $(r 4) at 25 degC"
near "$(r 5)" 0.8189 0.0005 "ambient road load: eta_m 0.819"
near "$(r 6)" 790.6 3 "ambient road load: aux_power 791 +- $(r 7) W"
near "$(r 8)" 4.303 0.002 "ambient road load: residual 4.30 kW rms (fixed rho, no tyre term: 4.42)"
same "$(r 9)" 0 "ambient road load: not applied (aux_power SE over 50 %)"
near "$(r 10)" 1.58 0.05 "ambient road load: A01 energy error +1.6 % (fixed: +7.9)"
near "$(r 11)" -4.17 0.05 "ambient road load: B37 energy error -4.2 % (fixed: -8.4)"
out=$(evb -e "$public; $phys; fit cda crr crr.per_degc eta_m regen_eff aux_power to $fitset apply=no; result crr.per_degc" 2>&1)
contains "$out" "crr.per_degc stopped at its bound" \
    "fitting crr.per_degc: the data want more than 2 %/degC (literature 0.5-1), said"
same "$(echo "$out" | tail -1)" 2 "fitting crr.per_degc: at its upper bound 2 %/degC"
# Road load alone per season (drivetrain and aux_power held at the fit above and
# the logs' standstill 500 W): at the same 25 degC reference the winter crr is
# still twice the summer one.
fixed='set eta_m 0.82; set regen_eff 0.91; set aux_power 500 W'
out=$(evb -e "$public; $phys; $fixed; fit cda crr to $shared/TripA01.csv $shared/TripA32.csv apply=no; result crr" 2>&1)
sc=$(echo "$out" | tail -1)
out=$(evb -e "$public; $phys; $fixed; fit cda crr to $shared/TripB32.csv $shared/TripB37.csv apply=no; result crr" 2>&1)
wc_=$(echo "$out" | tail -1)
near "$sc" 0.00738 0.00005 "ambient road load, summer: crr(25 degC) 0.0074"
near "$wc_" 0.01564 0.00005 "ambient road load, winter: crr(25 degC) 0.0156"
ok "$(awk -v s="$sc" -v w="$wc_" 'BEGIN { exit !(w > 2 * s) }')" \
    "ambient road load: winter crr over twice summer's after the tyre correction"
# Held out with the ambient road load applied: every trip but B13 within 5 %.
errs=$(evb -e "$public; $phys; fit cda crr eta_m regen_eff aux_power to $fitset apply=yes$runs" 2>&1 | grep -E '^[-+]?[0-9.]+(e[-+]?[0-9]+)?$' | tail -8)
same "$(echo "$errs" | wc -l | tr -d ' ')" 8 "run log gives a number for each of the 8 trips"
i=0
for t in $trips; do
	i=$((i + 1))
	err=$(echo "$errs" | sed -n "${i}p")
	case $t in
	B13) lim=40; what="held out (2.8 km)" ;;
	A01|A32|B32|B37) lim=5; what=fitted ;;
	*) lim=5; what="held out" ;;
	esac
	near "$err" 0 $lim "ambient road load: run log Trip$t ($what): $err % within $lim %"
	echo "# ambient road load Trip$t energy_err_pct $err"
done
# The defaults change nothing: explicitly fixed rho and crr.per_degc 0 give the
# same bits as the preset.
a=$(evb -e "vehicle use i3-tum; run log $shared/TripB37.csv; result energy_kWh")
b=$(evb -e "vehicle use i3-tum; set rho.source fixed; set crr.per_degc 0; run log $shared/TripB37.csv; result energy_kWh")
same "$b" "$a" "rho.source fixed and crr.per_degc 0: run log bit-identical"
c=$(evb -e "vehicle use i3-tum; $phys; run log $shared/TripB37.csv; result energy_kWh")
ok "$(awk -v a="$a" -v c="$c" 'BEGIN { exit !(c > a * 1.01) }')" \
    "run log B37 at -3 degC with the ambient road load uses more energy ($c against $a kWh)"

# --- per season: a summer calibration, and winter rolling resistance on top ---
# Summer (A01 A32 fitted, A04 A17 held out) with the air density and tyre term of
# the ambient road load and the copper-loss model (loss_ki and loss_kw 0: the data
# cannot tell them from crr and cda, see above; aux_power the logs' standstill
# 500 W, since a constant loss and aux_power are the same term): cda and crr come
# out at the public values, but the two trips barely separate them (correlation
# -0.91, crr SE 42 %), regen_eff goes to its bound, loss_kc is twice the four-trip
# fit's, and the held-out summer trips come out worse than with the preset.
cu='set motor_losses coefficients; set loss_kc 0.05; set loss_ki 0; set loss_kw 0; set loss_c 0; set aux_power 500 W'
summer="$public; $phys; $cu; fit cda crr regen_eff loss_kc to $shared/TripA01.csv $shared/TripA32.csv apply=yes"
nres=11
out=$(evb -e "$summer; result cda; result cda_se; result crr; result crr_se; result regen_eff; result loss_kc; result loss_kc_se; result identifiable; result rms_kW; result TripA01.energy_err_pct; result TripA32.energy_err_pct" 2>&1)
near "$(r 1)" 0.7349 0.0005 "summer: cda 0.735 +- $(r 2) m^2"
ok "$(awk -v x="$(r 1)" -v s="$(r 2)" 'BEGIN { d = x - 0.69; exit !((d < 0 ? -d : d) < s) }')" \
    "summer: the public 0.69 m^2 within one SE of the summer cda"
near "$(r 3)" 0.007566 0.00003 "summer: crr 0.0076 +- $(r 4) at 25 degC (public 0.008)"
ok "$(awk -v x="$(r 3)" -v s="$(r 4)" 'BEGIN { exit !(s > 0.4 * x) }')" \
    "summer: crr SE over 40 % of the estimate: two summer trips hardly separate it from cda"
same "$(r 5)" 1 "summer: regen_eff at its bound 1"
near "$(r 6)" 0.9914 0.001 "summer: loss_kc 0.99 +- $(r 7) W/Nm^2 (four trips: 0.46)"
same "$(r 8)" 0 "summer: identifiable 0 (regen_eff on its bound)"
near "$(r 9)" 5.276 0.002 "summer: residual 5.28 kW rms"
near "$(r 10)" -2.83 0.05 "summer: A01 energy error -2.8 %"
near "$(r 11)" 1.00 0.05 "summer: A32 energy error +1.0 %"
contains "$out" "correlations of 0.5 or more: cda/crr -0.91" "summer: cda and crr correlate -0.91, said"
# Held out, and the winter trips with the summer set (nothing fitted on them).
errs=$(evb -e "$summer$runs" 2>&1 | grep -E '^[-+]?[0-9.]+(e[-+]?[0-9]+)?$' | tail -8)
same "$(echo "$errs" | wc -l | tr -d ' ')" 8 "summer set: run log gives a number for each of the 8 trips"
i=0
for t in $trips; do
	i=$((i + 1))
	err=$(echo "$errs" | sed -n "${i}p")
	case $t in
	A01) want=-2.64 ;; A04) want=-3.72 ;; A17) want=-9.39 ;; A32) want=1.15 ;;
	B13) want=15.71 ;; B29) want=-2.97 ;; B32) want=-2.79 ;; B37) want=-14.45 ;;
	esac
	near "$err" "$want" 0.05 "summer set: run log Trip$t: $err % (pinned $want)"
	echo "# summer set Trip$t energy_err_pct $err"
done
# Winter: cda and the drivetrain held at the summer fit, crr fitted on B32 B37
# (B29 and B13 held out). It comes out 1.6 times the summer crr at the same 25 degC
# reference, but the two winter trips disagree (+6.6 and -4.6 %), and the held-out
# B29, which the summer set predicted to -3.0 %, comes out +6.4 %: only B37, the
# coldest trip (-3.3 degC), needs the extra load. So no winter preset is shipped.
nres=5
out=$(evb -e "$summer; fit crr to $shared/TripB32.csv $shared/TripB37.csv apply=yes; result crr; result crr_se; result identifiable; result TripB32.energy_err_pct; result TripB37.energy_err_pct" 2>&1)
near "$(r 1)" 0.011962 0.00003 "winter on the summer set: crr 0.0120 +- $(r 2) at 25 degC"
same "$(r 3)" 1 "winter on the summer set: crr identifiable"
ok "$(awk -v w="$(r 1)" -v ws="$(r 2)" 'BEGIN { exit !(w - 0.007566 > 2 * (ws + 0.003184)) }')" \
    "winter crr $(r 1) above the summer 0.0076 by more than both SEs twice"
near "$(r 4)" 6.64 0.05 "winter fit: B32 +6.6 %"
near "$(r 5)" -4.64 0.05 "winter fit: B37 -4.6 %"
errs=$(evb -e "$summer; fit crr to $shared/TripB32.csv $shared/TripB37.csv apply=yes$runs" 2>&1 | grep -E '^[-+]?[0-9.]+(e[-+]?[0-9]+)?$' | tail -4)
near "$(echo "$errs" | sed -n 1p)" 28.37 0.05 "winter crr: held-out B13 +28 % (summer set +16 %)"
near "$(echo "$errs" | sed -n 2p)" 6.37 0.05 "winter crr: held-out B29 +6.4 % (summer set -3.0 %)"
ok "$(awk -v w="$(echo "$errs" | sed -n 2p)" 'BEGIN { exit !(w > 2.97) }')" \
    "winter crr predicts held-out B29 worse than the summer set"
# Trip by trip (crr alone fitted, the rest at the summer set): summer 0.0073-0.0117,
# winter B29 0.0106, B32 0.0101 (inside the summer spread), B37 0.0141, B13 not
# determined (2.8 km of city): the winter excess is one trip's.
for t in $trips; do
	c=$(evb -e "$summer; fit crr to $shared/Trip$t.csv apply=no; result crr" 2>&1 | tail -1)
	case $t in
	A01) want=0.011715 ;; A04) want=0.010024 ;; A17) want=0.009481 ;; A32) want=0.007298 ;;
	B13) want=0.004466 ;; B29) want=0.010647 ;; B32) want=0.010146 ;; B37) want=0.014103 ;;
	esac
	near "$c" "$want" 0.00003 "crr of Trip$t alone on the summer set: $c"
	echo "# summer set Trip$t crr alone $c"
done

# City-only: one short trip cannot pin both drag and rolling resistance.
out=$(evb -e "$public; fit cda crr to $shared/TripB13.csv apply=no; result identifiable" 2>&1)
contains "$out" "warning: crr stopped at its bound 0" "B13 alone: crr driven to its bound, said"
same "$(echo "$out" | tail -1)" 0 "B13 alone: identifiable 0"
out=$(evb -e "$public; fit cda crr to $shared/TripA01.csv apply=no" 2>&1)
contains "$out" "cda is poorly determined by these trips" "A01 (city, 53 km/h top) alone: cda flagged"

# The aux model is not used where the log has heater/A-C power: said, not guessed.
out=$(evb -e "vehicle use i3-tum; fit aux.per_degc cda to $shared/TripB37.csv apply=no; result identifiable" 2>&1)
contains "$out" "warning: aux.per_degc does not change the model on these trips" \
    "aux.per_degc on a log with heater power: no effect, said"
contains "$out" "fit that model with aux fit" "and where to fit it instead"
same "$(echo "$out" | tail -1)" 0 "identifiable 0"

# The preset loads from an installed copy: a data folder holding only it.
mkdir -p inst/vehicles
cp "$srcdir/data/vehicles/i3-tum.evb" inst/vehicles/
same "$(EVBENCH_DATADIR="$PWD/inst" evb -e 'vehicle use i3-tum; show cda')" "cda 0.47 m^2" \
    "i3-tum loads from a data folder without ../shared"
done_testing
