#!/bin/bash
# Reading and cutting a one-hour motion-capture session at 250 Hz: prints the samples, the throws
# found against the flights written, the wall time and the peak memory of `catchsim recording`,
# for the session as CSV and as ROS 2 bags of PointStamped and of TFMessage (`recording --bag-out`).
# Usage: bench/recording_hour.sh CATCHSIM_BINARY [MINUTES]   (60 by default)
set -eu
bin=$1
minutes=${2:-60}
tmp=$(mktemp -d)
trap "rm -rf $tmp" EXIT; [[ -n ${KEEP:-} ]] && trap - EXIT && echo "kept $tmp"
python3 - "$tmp/session.csv" "$minutes" <<'PY'
import math, random, sys
path, minutes = sys.argv[1], float(sys.argv[2])
random.seed(14)
rate, sigma, g = 250.0, 0.002, 9.81
dt = 1.0 / rate
flights = 0
with open(path, "w") as f:
    f.write("t,x,y,z\n")
    t = 0.0
    def put(p):
        global t
        f.write("%.6f,%.5f,%.5f,%.5f\n" % (t, *(c + random.gauss(0, sigma) for c in p)))
        t += dt
    while t < 60.0 * minutes:
        hand = (2.8 + random.uniform(-0.3, 0.3), 2.8 + random.uniform(-0.3, 0.3), 1.5 + random.uniform(-0.2, 0.2))
        for _ in range(int(rate * random.uniform(0.5, 1.0))):  # at rest in the hand
            put(hand)
        speed = random.uniform(5.0, 7.0)
        v = (-speed * 0.45, -speed * 0.45, speed * 0.75)
        windup = 0.15  # accelerated from rest to v, ending at the release point
        for k in range(int(windup * rate), 0, -1):
            tau = -k * dt
            put(tuple(hand[i] + v[i] * tau + v[i] * tau * tau / (2 * windup) for i in range(3)))
        tau = 0.0
        while True:  # the flight, until the catcher's hand at 1.2 m
            p = (hand[0] + v[0] * tau, hand[1] + v[1] * tau, hand[2] + v[2] * tau - 0.5 * g * tau * tau)
            if p[2] < 1.2 and tau > 0.3:
                break
            put(p)
            tau += dt
        flights += 1
        for _ in range(int(rate * random.uniform(0.3, 0.6))):  # caught, at rest
            put(p)
print(flights, file=open(path + ".flights", "w"))
PY
samples=$(($(wc -l <"$tmp/session.csv") - 1))
flights=$(cat "$tmp/session.csv.flights")
"$bin" recording "$tmp/session.csv" --bag-out "$tmp/point.mcap" >/dev/null
"$bin" recording "$tmp/session.csv" --bag-out "$tmp/tf.mcap" --bag-type tf2_msgs/msg/TFMessage >/dev/null
echo "recording_hour: $minutes min at 250 Hz, $samples samples, $flights flights (targets: <= 2 s and <= 200 MB for an hour)"
# measure LABEL FILE FLAGS...: the throws found, wall time and peak memory of reading and cutting FILE.
measure() {
  local label=$1 file=$2
  shift 2
  /usr/bin/time -v "$bin" recording "$file" "$@" --out "$tmp/throws.csv" >"$tmp/out.txt" 2>"$tmp/time.txt"
  local found=$(($(wc -l <"$tmp/throws.csv") - 1))
  local wall rss
  wall=$(grep "Elapsed (wall clock)" "$tmp/time.txt" | awk '{print $NF}')
  rss=$(grep "Maximum resident set size" "$tmp/time.txt" | awk '{print $NF}')
  printf '  %-24s %5s  %5d throws found, %s wall, %d MB peak\n' "$label" "$(du -h "$file" | cut -f1)" "$found" "$wall" \
    $((rss / 1024))
}
measure "CSV" "$tmp/session.csv"
measure "bag, PointStamped" "$tmp/point.mcap" --topic /ball
measure "bag, TFMessage" "$tmp/tf.mcap" --topic /ball --child-frame ball
