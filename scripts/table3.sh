#!/usr/bin/env bash
# Table III predicted: 20 campaigns of 75 fig5 throws (seeds 1-20) of DS, SQP and DS+SQP under
# --profile lab, the first FINE_SEEDS (4) of them again at a 4x finer physics step (about 20 times
# the cost), and the table beside the paper's.
#   bash scripts/table3.sh [OUT [FLAGS...]]    e.g. bash scripts/table3.sh build/table3-bottom --cup bottle_bottom
# Resumable: run it again to finish or reprint. Any further flags go to every campaign. PLANNERS
# (space-separated specs) replaces the three, e.g. scripts/matching.sh's matched catchers; SEEDS (20)
# the number of campaigns; PROFILE (lab) the scenario.
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${CATCHSIM_BIN:-build/release/bin/catchsim}  # another build: CATCHSIM_BIN=PATH
out=${1:-build/table3}
shift $(($# > 0 ? 1 : 0))
fine=(--physics-dt 0.00025 --finest-physics-dt 0.000005 --penetration-budget 0.0000125)
fine_seeds=${FINE_SEEDS:-4}
seeds=${SEEDS:-20}
profile=${PROFILE:-lab}
read -r -a planners <<<"${PLANNERS:-ds sqp ds+sqp}"
planner_flags=()
for p in "${planners[@]}"; do planner_flags+=(--planner "$p"); done
for seed in $(seq 1 "$seeds"); do
  for step in coarse fine; do
    flags=()
    if [[ $step == fine ]]; then
      ((seed <= fine_seeds)) || continue
      flags=("${fine[@]}")
    fi
    "$bin" campaign --profile "$profile" --seed "$seed" --throws 75 "${planner_flags[@]}" \
      --progress none --resume --out "$out/$step/seed$seed" "${flags[@]}" "$@" >/dev/null
  done
done
python3 - "$out" "${planners[@]}" <<'PY'
import collections, json, math, pathlib, sys

Z = 1.959963984540054
def wilson(k, n):
    p = k / n
    d = 1 + Z * Z / n
    c, h = (p + Z * Z / (2 * n)) / d, Z * math.sqrt(p * (1 - p) / n + Z * Z / (4 * n * n)) / d
    return p, max(0.0, c - h), min(1.0, c + h)
def newcombe(a, n, b, m):
    p, l1, u1 = wilson(a, n)
    q, l2, u2 = wilson(b, m)
    return p - q, p - q - math.hypot(p - l1, u2 - q), p - q + math.hypot(u1 - p, q - l2)
def load(step):
    runs = {}
    for d in sorted(pathlib.Path(sys.argv[1], step).glob("seed*")):
        for line in open(d / "results.jsonl"):
            r = json.loads(line)
            runs[(int(d.name[4:]), r["planner"], r["index"])] = r["outcome"]
            records[(step, int(d.name[4:]), r["planner"], r["index"])] = r
    return runs
records = {}
coarse, fine = load("coarse"), load("fine")
paper = collections.defaultdict(lambda: "-", {"ds": "76.00 %", "sqp": "69.33 %"})
campaigns = sorted({k[0] for k in coarse})
n_all = 75 * len(campaigns)
seeds = sorted({k[0] for k in fine})
finer = f"seeds {seeds[0]}-{seeds[-1]} ({75 * len(seeds)} throws) also 4x finer" if seeds else "none at a finer step"
print(f"{len(campaigns)} campaigns of 75 throws; {finer}, against the same seeds at the default step")
print(f"planner   caught of {n_all}   95 % interval     per campaign of 75: mean (min-max)   failures"
      "                                   default / 4x finer   difference (95 %)         same outcome   paper")
for planner in sys.argv[2:]:
    keys = [k for k in coarse if k[1] == planner]
    caught = sum(coarse[k] == "caught" for k in keys)
    p, lo, hi = wilson(caught, len(keys))
    per = [sum(coarse[k] == "caught" for k in keys if k[0] == s) / 75 for s in campaigns]
    modes = collections.Counter(coarse[k] for k in keys if coarse[k] != "caught")
    fails = ", ".join(f"{m} {n}" for m, n in modes.most_common())
    fk = [k for k in fine if k[1] == planner]
    if fk:
        fc = sum(fine[k] == "caught" for k in fk)
        cc = sum(coarse[k] == "caught" for k in fk)
        d, dl, dh = newcombe(cc, len(fk), fc, len(fk))
        same = sum(coarse[k] == fine[k] for k in fk)
        conv = (f"{100 * cc / len(fk):5.2f} / {100 * fc / len(fk):5.2f} %     {100 * d:+5.2f} ({100 * dl:+5.2f} to"
                f" {100 * dh:+5.2f})   {100 * same / len(fk):5.2f} %")
    else:
        conv = f"{'-':>58}"
    print(f"{planner:8} {caught:5} ({100 * p:5.2f} %)  {100 * lo:5.2f}-{100 * hi:5.2f} %   "
          f"{100 * sum(per) / len(per):5.2f} % ({100 * min(per):5.2f}-{100 * max(per):5.2f} %)   {fails:42} "
          f"{conv}        {paper[planner]}")
def median(xs):
    xs = sorted(xs)
    return xs[len(xs) // 2] if xs else float("nan")
print(f"\nthe catch as the physics met it, medians over the {n_all} throws (trials whose ball struck the cup);"
      " limits: the largest of any trial")
print("planner                       share   impact m/s   impulse N s   wrist N m   caught at impact <2.5 / 2.5-3 / >3 m/s"
      "      max qd / qdd ratio")
for planner in sys.argv[2:]:
    rs = [r for k, r in records.items() if k[0] == "coarse" and k[2] == planner]
    hit = [r for r in rs if r.get("impact_speed", -1) >= 0]
    bands = []
    for lo, hi in ((0, 2.5), (2.5, 3.0), (3.0, 1e9)):
        b = [r for r in hit if lo <= r["impact_speed"] < hi]
        bands.append(f"{100 * sum(r['outcome'] == 'caught' for r in b) / len(b):5.1f} % of {len(b):4}" if b else "     - of    0")
    print(f"{planner:28} {median(r.get('match_share', -1) for r in rs):6.2f}   {median(r['impact_speed'] for r in hit):7.2f}"
          f"      {median(r['impact_impulse'] for r in hit):7.3f}      {median(r['impact_wrist_torque'] for r in hit):6.1f}"
          f"     {' / '.join(bands)}   {max(r['max_qd_ratio'] for r in rs):.3f} / {max(r['max_qdd_ratio'] for r in rs):.3f}")
base = sys.argv[2]
for planner in sys.argv[3:]:
    keys = [k for k in coarse if k[1] == planner]
    only_b = sum(coarse[k] == "caught" and coarse[(k[0], base, k[2])] != "caught" for k in keys)
    only_a = sum(coarse[k] != "caught" and coarse[(k[0], base, k[2])] == "caught" for k in keys)
    print(f"paired with {base} on the same throws: {planner} alone caught {only_b}, {base} alone {only_a}")
PY
