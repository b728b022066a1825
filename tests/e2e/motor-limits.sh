#!/bin/sh
# The forward model's motor limits against what real cars did: a step the car drove
# cannot be beyond full throttle. With the shared TUM data (../shared or
# $EVBENCH_SHARED), i3-tum's full throttle covers every step of the trips that reach
# 130-152 km/h; before, its DC constants ran out of voltage at 142 km/h on low SoC
# and run log called 79 (A32), 432 (B29) and 109 (B32) steps impossible (277, 452
# and 158 with k_tau = 1/k_theta and the 125 kW limit, before the new k_theta).
. "$srcdir/tests/bin/testlib.sh"
cd "$TESTTMP" || exit 1

# Always: i3-tum at full throttle tops out at its speed limiter, not far beyond the
# 150 km/h BMW gives (11600 rpm at 0.340 m and 9.665: 153.8 km/h, the 2 % band below).
out=$(evb -e 'vehicle use i3-tum; run fullthrottle; result vmax_kmh; result speed_limited_s; result peak_motor_power_kW')
near "$(echo "$out" | sed -n 1p)" 153.55 0.05 "i3-tum's full-throttle top speed is the limiter's"
awk -v x="$(echo "$out" | sed -n 2p)" 'BEGIN { exit !(x != "" && x + 0 > 0) }'
ok "and it reaches the limiter"
same "$(echo "$out" | sed -n 3p)" 125 "at 125 kW peak"
out=$(evb -e 'vehicle use sedan-ev; run fullthrottle; result vmax_kmh')
near "$out" 151.13 0.05 "sedan-ev tops out at its 10390 rpm (151.5 km/h no-load)"

shared=$(shared_root data/logs/summary.csv) && shared=$shared/data/logs/bmw_i3_tum
if [ -z "$shared" ]; then
	skip "i3-tum on the fast TUM trips" "no shared data beside the source (set EVBENCH_SHARED)"
	done_testing
	exit
fi
for t in A32 B29 B32; do
	out=$(evb -e "vehicle use i3-tum; run log $shared/Trip$t.csv; result beyond_full_throttle_steps; result infeasible_steps" 2>&1)
	same "$(echo "$out" | tr '\n' ' ')" "0 0 " "Trip$t: no step beyond i3-tum's full throttle, none infeasible"
done
done_testing
