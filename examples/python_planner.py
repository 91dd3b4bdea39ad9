"""A planner written in Python, run in a campaign beside the built-in ones on the same throws:
it plans with DS and with SQP and keeps the cheaper answer that passes catchsim's own check.

    PYTHONPATH=build/release/python python3 examples/python_planner.py --throws 75 --out build/py_planner
"""

import argparse
from pathlib import Path

import catchsim

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--throws", type=int, default=75)
parser.add_argument("--out", type=Path, default=Path("py_planner"))
args = parser.parse_args()

model = catchsim.load_robot()
ds, sqp = catchsim.Planner(model, "ds"), catchsim.Planner(model, "sqp")


def best_of_two(problem):
    """The cheaper of DS's and SQP's plans that verifies, or None: no catch."""
    plans = [p for p in (ds.plan(problem), sqp.plan(problem))
             if p.success and catchsim.verify_catch(model, problem, p.q_f, p.t_f)["ok"]]
    return min(plans, key=lambda p: p.cost) if plans else None


# The five lines: a campaign with the Python planner and DS and SQP, on the lab's set-up.
c = catchsim.campaign(args.out, planner=[best_of_two, "ds", "sqp"], throws=args.throws, profile="lab",
                      resume=(args.out / "manifest.json").exists())
for row in c.summary["planners"]:
    print(f"{row['planner']:16} {row['trials']:4d} trials  {100 * row['rate']:6.2f} % caught "
          f"({100 * row['ci_low']:.1f}-{100 * row['ci_high']:.1f} %)  plan p50 {row['plan_ms_p50']:.3f} ms")
