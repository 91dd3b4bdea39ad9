"""A motion-capture latency sweep from Python into a pandas DataFrame: both planners on the same
throws at each latency under the lab profile, with a progress callback, and the success rate with
its 95 % interval.

    PYTHONPATH=build/release/python python3 examples/sweep_dataframe.py --out docs/figures
"""

import argparse
import sys
import tempfile
from pathlib import Path

import catchsim

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--throws", type=int, default=100)
parser.add_argument("--points", type=int, default=5)
parser.add_argument("--out", type=Path, default=Path("."), help="where python_sweep.png goes")
args = parser.parse_args()


def progress(p):
    print(f"\rpoint {p['point'] + 1}/{p['points']}: {p['done']}/{p['total']} trials", end="", file=sys.stderr)


with tempfile.TemporaryDirectory() as work:
    result = catchsim.sweep(Path(work) / "sweep", param=f"mocap.latency=0:0.4:{args.points}", throws=args.throws,
                            profile="lab", planner=["ds", "sqp"], progress=progress)
    print(file=sys.stderr)
    df = result.to_dataframe()
print(df[["mocap.latency", "planner", "trials", "caught", "rate", "ci_low", "ci_high"]].to_string(index=False))

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

fig, ax = plt.subplots(figsize=(6, 3.2), dpi=100)
for planner, rows in df.groupby("planner"):
    ax.errorbar(rows["mocap.latency"], 100 * rows["rate"],
                yerr=[100 * (rows["rate"] - rows["ci_low"]).clip(lower=0),
                      100 * (rows["ci_high"] - rows["rate"]).clip(lower=0)],
                marker="o", capsize=3, label=planner)
ax.set_xlabel("motion capture latency, s")
ax.set_ylabel("caught, % (95 % interval)")
ax.set_title(f"latency sweep from Python: lab profile, {args.throws} fig5 throws per point")
ax.legend(frameon=False)
fig.tight_layout()
args.out.mkdir(parents=True, exist_ok=True)
fig.savefig(args.out / "python_sweep.png")
print("figure:", args.out / "python_sweep.png")
