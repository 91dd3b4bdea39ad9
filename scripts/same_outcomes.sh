#!/usr/bin/env bash
# Whether a change to the physics is exact (issue 35): the same fig5 campaign (THROWS, default 300;
# DS and SQP) under the ideal and the lab profile by two builds, and every trial's record compared
# field by field, the planners' measured compute times left out. Exit 1 when any differs.
#   bash scripts/same_outcomes.sh BEFORE_CATCHSIM AFTER_CATCHSIM [OUT]
set -euo pipefail
before=$1 after=$2 out=${3:-$(mktemp -d)}
throws=${THROWS:-300}
for profile in ideal lab; do
  for build in before after; do
    "${!build}" campaign --profile "$profile" --throws "$throws" --planner ds --planner sqp --progress none \
      --out "$out/$profile-$build" >/dev/null
  done
done
python3 - "$out" <<'PY'
import json, sys
out = sys.argv[1]
timing = {"plan_ms", "mean_plan_ms", "max_plan_ms", "slow_plans"}
def records(path):
    rows = [json.loads(line) for line in open(path)]
    return {(r["planner"], r["index"]): {k: v for k, v in r.items() if k not in timing} for r in rows}
bad = 0
for profile in ("ideal", "lab"):
    a, b = records(f"{out}/{profile}-before/results.jsonl"), records(f"{out}/{profile}-after/results.jsonl")
    differ = sorted(k for k in a.keys() | b.keys() if a.get(k) != b.get(k))
    outcomes = sum(a.get(k, {}).get("outcome") != b.get(k, {}).get("outcome") for k in differ)
    print(f"{profile}: {len(a)} trials, {len(differ)} records differ, {outcomes} outcomes differ"
          + (f" (first: {differ[0][0]} trial {differ[0][1]})" if differ else ""))
    bad += len(differ)
sys.exit(1 if bad else 0)
PY
