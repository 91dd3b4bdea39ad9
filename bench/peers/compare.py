#!/usr/bin/env python3
"""The peers beside catchsim on one scene, as a markdown table: cost per step, real-time factor, and
the ball's and cup's distance from catchsim's trajectories (scene.json's "catchsim").

Usage: compare.py SCENE_DIR RESULT.json...
Results of the same engine (one per round) are pooled: the median of their medians, the best of their
bests; the trajectories are the first round's (a round whose trajectories differ is reported).
"""
import json
import math
import os
import statistics
import sys

def dist(a, b):
    return math.dist(a, b)


def fmt(x, digits=2):
    return "–" if x is None else f"{x:.{digits}f}"


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    scene = json.load(open(os.path.join(sys.argv[1], "scene.json")))
    ref = scene["catchsim"]
    dt, steps = scene["dt"], scene["steps"]
    # The free flight: the positions before the step in which catchsim's ball first touched anything.
    contact = ref["first_contact_step"]
    flight = steps + 1 if contact < 0 else contact + 1

    rounds = {}
    for path in sys.argv[2:]:
        r = json.load(open(path))
        if r["steps"] != steps or r["dt"] != dt or len(r["ball"]) != steps + 1:
            sys.exit(f"compare: {path} is not of this scene ({r['steps']} steps of {r['dt']} s)")
        rounds.setdefault(r["engine"], []).append((path, r))

    rows, warnings = [], []
    if not any(e.startswith("catchsim") for e in rounds):
        rows.append([ref["engine"] + " (scene.json)", ref["us_per_step_median"], None, None, 0.0, 0.0, 0.0, 0.0, 0.0])
    for engine, rs in rounds.items():
        first = rs[0][1]
        for path, r in rs[1:]:
            if r["ball"] != first["ball"] or r["cup"] != first["cup"]:
                warnings.append(f"{engine}: {path}'s trajectories differ from {rs[0][0]}'s")
        ball = [dist(a, b) for a, b in zip(first["ball"], ref["ball"])]
        cup = [dist(a, b) for a, b in zip(first["cup"], ref["cup"])]
        diffs = [1e3 * max(ball), 1e3 * ball[-1], 1e3 * max(ball[:flight]), 1e3 * max(cup),
                 1e3 * math.sqrt(sum(x * x for x in cup) / len(cup))]
        overheads = [r["python_overhead_us_per_step"] for _, r in rs if "python_overhead_us_per_step" in r]
        overhead = statistics.median(overheads) if overheads else None
        rows.append([engine, statistics.median(r["us_per_step_median"] for _, r in rs),
                     min(r["us_per_step_best"] for _, r in rs), overhead] + diffs)
        if "python_loop_us_per_step_median" in first:
            rows.append([engine + ", Python mj_step loop",
                         statistics.median(r["python_loop_us_per_step_median"] for _, r in rs),
                         min(r["python_loop_us_per_step_best"] for _, r in rs), overhead] + diffs)

    print(f"Scene: {steps} steps of {dt * 1e3:g} ms; the ball's free flight is its first {flight} positions "
          f"(until its first contact in catchsim). Rounds per engine: "
          + ", ".join(f"{e} {len(rs)}" for e, rs in rounds.items()) + ".\n")
    print("| engine | µs/step median | µs/step best | real-time factor | Python overhead µs/step "
          "| ball Δ max mm | ball Δ end mm | ball Δ free flight max mm | cup Δ max mm | cup Δ RMS mm |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for engine, median, best, overhead, *d in rows:
        rtf = 1e6 * dt / median
        print(f"| {engine} | {fmt(median)} | {fmt(best)} | {rtf:.1f} | {fmt(overhead)} | "
              + " | ".join(fmt(x) for x in d) + " |")
    for engine, rs in rounds.items():
        print(f"\n{engine}:")
        for n in rs[0][1].get("notes", []):
            print(f"- {n}")
    for w in warnings:
        print(f"\nwarning: {w}")


if __name__ == "__main__":
    main()
