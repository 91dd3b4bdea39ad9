#!/usr/bin/env bash
# What Table II costs the matched catcher: scripts/table3.sh's lab campaigns of plain and matched DS
# with the arm's q̇max and q̈max (Table II) multiplied by each of SCALES ("1 1.5 2 3"), the base
# unchanged (its 0.9 m/s sits under the Ridgeback's 1.1 m/s cap in the lab's actuation). Each robot
# file is written from the shipped one, so the geometry stays in one place.
#   bash scripts/limits.sh [OUT [FLAGS...]]     (SEEDS, default 10 campaigns of 75 fig5 throws)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-build/limits}
mkdir -p "$out"
export PLANNERS="ds ds:match=1,match_steps=10,impact_bound=false" FINE_SEEDS=0 SEEDS=${SEEDS:-10}
for scale in ${SCALES:-1 1.5 2 3}; do
  robot="$out/robot_x$scale.json"
  python3 - "$scale" "$robot" <<'PY'
import json, sys
scale, path = float(sys.argv[1]), sys.argv[2]
robot = json.load(open("assets/robot/ur10_ridgeback.json"))
for joint in robot["joints"]:
    if joint["type"] == "revolute":
        joint["qd_max_deg"] *= scale
        joint["qdd_max_deg"] *= scale
json.dump(robot, open(path, "w"), indent=1)
PY
  echo "== the arm's Table II limits x$scale"
  bash scripts/table3.sh "$out/x$scale" --robot "$robot" "${@:2}"
done
