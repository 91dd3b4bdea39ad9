#!/usr/bin/env bash
# Cameras against the motion capture: the same THROWS (300) fig5 throws, DS and SQP, under the ideal
# and the lab profile, sensed by the motion capture and by each CAMERAS preset (d435_848x480, the
# tripod beside the robot; A+B for cameras seen together, as the room pair room_pair_a+room_pair_b), and
# the table of success with its 95 % interval.
#   bash scripts/cameras.sh [OUT [FLAGS...]]     e.g. CAMERAS="d435_848x480 room_pair_a+room_pair_b" bash scripts/cameras.sh
# Resumable: run it again to finish or reprint. Any further flags go to every campaign.
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${CATCHSIM_BIN:-build/release/bin/catchsim}
out=${1:-build/cameras}
shift $(($# > 0 ? 1 : 0))
throws=${THROWS:-300}
read -r -a cameras <<<"${CAMERAS:-d435_848x480}"
for profile in ideal lab; do
  for sensing in mocap "${cameras[@]}"; do
    flags=()
    if [[ $sensing != mocap ]]; then
      IFS=+ read -r -a names <<<"$sensing"
      for name in "${names[@]}"; do flags+=(--camera "$name"); done
    fi
    "$bin" campaign --profile "$profile" --throws "$throws" --planner ds --planner sqp "${flags[@]}" \
      --progress none --resume --out "$out/$profile-$sensing" "$@" >/dev/null
  done
done
python3 - "$out" "${cameras[@]}" <<'PY'
import json, sys
out, cameras = sys.argv[1], sys.argv[2:]
print("| profile | sensing | DS caught | DS 95 % interval | SQP caught | SQP 95 % interval | failures (DS; SQP) |")
print("|---|---|---|---|---|---|---|")
for profile in ("ideal", "lab"):
    for sensing in ["mocap"] + cameras:
        s = json.load(open(f"{out}/{profile}-{sensing}/summary.json"))
        row = {p["planner"]: p for p in s["planners"]}
        def cells(p):
            return f"{100 * p['rate']:.2f} %", f"{100 * p['ci_low']:.1f}-{100 * p['ci_high']:.1f} %"
        def fails(p):
            return ", ".join(f"{k} {v}" for k, v in p["failures"].items() if v) or "none"
        ds, sqp = row["ds"], row["sqp"]
        print(f"| {profile} | {sensing} | {' | '.join(cells(ds))} | {' | '.join(cells(sqp))} | {fails(ds)}; {fails(sqp)} |")
PY
