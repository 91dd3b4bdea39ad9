#!/usr/bin/env bash
# Velocity-matched catches and soft hands under the lab set-up: scripts/table3.sh's 20 campaigns of
# 75 fig5 throws with DS, SQP and DS+SQP, each plain, matched, and matched with soft hands, paired
# on the same throws. The matched catchers take the largest share of the ball's velocity, in
# tenths, that Table II allows (match=1,match_steps=10), without the retention bound.
#   bash scripts/matching.sh [OUT [FLAGS...]]     (FINE_SEEDS, default 1, also at a 4x finer step)
set -euo pipefail
cd "$(dirname "$0")/.."
m="match=1,match_steps=10,impact_bound=false"
export PLANNERS="ds sqp ds+sqp ds:$m sqp:$m ds+sqp:$m ds:$m,soft=1 sqp:$m,soft=1 ds+sqp:$m,soft=1"
FINE_SEEDS=${FINE_SEEDS:-1} exec bash scripts/table3.sh "${1:-build/matching}" "${@:2}"
