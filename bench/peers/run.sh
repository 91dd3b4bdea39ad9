#!/usr/bin/env bash
# catchsim beside MuJoCo and PyBullet on one scene (issue 35): catchsim bench-peers writes the scene
# and times catchsim; mujoco_peer.py and pybullet_peer.py run it; the three alternate for ROUNDS rounds
# so that a slow spell of the machine falls on all of them; compare.py prints the table.
# The pinned peers of requirements.txt (hashes checked, NumPy is Debian's) are installed from PyPI
# into build/peers-harness once, and reused while the file is unchanged.
# Usage: bash bench/peers/run.sh [SCENE_DIR [ROUNDS [SCENARIO FLAGS...]]]   e.g. ... build/peers-lab 5 --profile lab
#   (CATCHSIM_BIN; REPEAT: runs per round, default 20; the flags go to catchsim bench-peers)
set -euo pipefail
cd "$(dirname "$0")/../.."
scene=${1:-build/peers-scene} rounds=${2:-5} repeat=${REPEAT:-20}
shift $(($# > 2 ? 2 : $#))
catchsim=${CATCHSIM_BIN:-build/release/bin/catchsim}
python=/usr/bin/python3 harness=build/peers-harness requirements=bench/peers/requirements.txt

echo "date: $(date -u '+%Y-%m-%d %H:%M:%S UTC')"
echo "nproc: $(nproc)"
echo "cpu: $(sed -n 's/^model name[[:space:]]*: //p' /proc/cpuinfo | head -n 1)"

source scripts/pip_target.sh
catchsim_pip_target "$python" "$requirements" "$harness"
export PYTHONPATH=$harness PYTHONDONTWRITEBYTECODE=1

mkdir -p "$scene"
rm -f "$scene"/catchsim-r*.json "$scene"/mujoco-r*.json "$scene"/pybullet-r*.json
results=()
for ((k = 1; k <= rounds; k++)); do
  echo "round $k of $rounds"
  if "$catchsim" bench-peers --scene "$scene" --out "$scene/catchsim-r$k.json" --repeat "$repeat" "$@"; then
    results+=("$scene/catchsim-r$k.json")
  else
    echo "run.sh: $catchsim bench-peers failed: catchsim skipped, the scene as it is"
  fi
  if ! [[ -f $scene/scene.json ]]; then
    echo "run.sh: no $scene/scene.json"
    exit 1
  fi
  # Without the URDF compiler's warning for each duplicate collision name and PyBullet's build banner.
  for peer in mujoco pybullet; do
    "$python" bench/peers/${peer}_peer.py "$scene" --repeat "$repeat" --out "$scene/$peer-r$k.json" 2>&1 |
      grep -v -e 'duplicate name' -e '^pybullet build time'
  done
  results+=("$scene/mujoco-r$k.json" "$scene/pybullet-r$k.json")
done
echo
"$python" bench/peers/compare.py "$scene" "${results[@]}" | tee "$scene/compare.md"
