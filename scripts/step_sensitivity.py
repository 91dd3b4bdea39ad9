#!/usr/bin/env python3
"""How far a 4x finer physics step moves a trial, sensed by the motion capture and by the room pair:
the ball's flight, the observations, the plans and the outcome, over the first N fig5 throws under
the lab profile (DS). Why camera trials agree less at a finer step (docs/how-to/cameras.md).

Usage: PYTHONPATH=build/release/python python3 scripts/step_sensitivity.py [N]   (default 30)
"""
import sys

import numpy as np

import catchsim

# catchsim converge's refinement of the lab profile: every physics step and the budget 4x finer.
FINER = ["world.contact.physics_dt=0.00025", "world.contact.finest_physics_dt=0.000005",
         "world.contact.penetration_budget=0.0000125"]


def series(index, cameras, finer):
    options = dict(planner="ds", distribution="fig5", index=index, profile="lab")
    if cameras:
        options["camera"] = ["room_pair_a", "room_pair_b"]
    if finer:
        options["set"] = FINER
    trial = catchsim.run_trial(**options)
    return trial.outcome, trial.series()


def main():
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 30
    for cameras in (False, True):
        same, flight, seen, plans = 0, [], [], []
        for i in range(n):
            (outcome_a, a), (outcome_b, b) = series(i, cameras, False), series(i, cameras, True)
            same += outcome_a == outcome_b
            steps = min(600, len(a["ball_p"]), len(b["ball_p"]))  # the first 0.6 s: no contact yet
            flight.append(np.max(np.linalg.norm(a["ball_p"][:steps] - b["ball_p"][:steps], axis=1)))
            oa, ob = a["observations"], b["observations"]
            k = min(len(oa["t_measured"]), len(ob["t_measured"]), 60)
            if np.allclose(oa["t_measured"][:k], ob["t_measured"][:k]):  # the same samples, in order
                seen.append(np.median(np.linalg.norm(oa["p"][:k] - ob["p"][:k], axis=1)))
            pa, pb = a["plans"], b["plans"]
            k = min(len(pa["t"]), len(pb["t"]))
            if k and np.allclose(pa["t"][:k], pb["t"][:k]):
                plans.append(np.nanmax(np.abs(pa["q_f"][:k] - pb["q_f"][:k])))
        print(f"{'room pair' if cameras else 'mocap'}: the same outcome in {same} of {n}; the ball's flight moves "
              f"{1e6 * np.median(flight):.0f} um (median of the largest in 0.6 s), its observations "
              f"{1e3 * np.median(seen):.3f} mm (median of medians, {len(seen)} trials), the plans' catch "
              f"configurations {1e3 * np.nanmedian(plans):.2f} mrad (median of the largest, {len(plans)} trials)")


if __name__ == "__main__":
    main()
