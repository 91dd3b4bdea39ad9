"""The paper's Table I from Python: DS and SQP on the same 9,000 throws, planned in C++ in one call
each. Prints the table and draws the distribution of compute times.

    PYTHONPATH=build/release/python python3 examples/table1.py --out docs/figures
"""

import argparse
from pathlib import Path

import numpy as np

import catchsim

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--throws", type=int, default=9000)
parser.add_argument("--out", type=Path, default=Path("."), help="where python_table1.png goes")
args = parser.parse_args()

# The three lines:
states = catchsim.throws("table1", count=args.throws)
results = {spec: catchsim.plan_batch(states, spec) for spec in ["ds(0.05,0.05,0.05)", "sqp"]}
print(f"{'planner':22} {'success':>8} {'mean cost':>10} {'median ms':>10}")
for spec, r in results.items():
    ok = r["success"]
    print(f"{spec:22} {100 * ok.mean():7.2f}% {np.mean(r['cost'][ok]):10.4f} {np.median(r['compute_ms']):10.3f}")

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

fig, ax = plt.subplots(figsize=(6, 3.2), dpi=100)
bins = np.logspace(-2.3, 0.7, 60)
for spec, r in results.items():
    ax.hist(r["compute_ms"], bins=bins, histtype="step", linewidth=1.5,
            label=f"{spec}: {100 * r['success'].mean():.2f} % caught")
ax.set_xscale("log")
ax.set_xlabel("compute time per plan, ms (measured on this machine)")
ax.set_ylabel("throws")
ax.set_title(f"Table I from Python: {len(states)} table1 throws")
ax.legend(frameon=False, fontsize=8)
fig.tight_layout()
args.out.mkdir(parents=True, exist_ok=True)
fig.savefig(args.out / "python_table1.png")
print("figure:", args.out / "python_table1.png")
