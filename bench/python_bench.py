"""Prints what the Python binding costs over the C++ core (issue 17's targets; printed, not asserted):
per-call overhead of catchsim.plan() over the C++ plan it wraps, plan_batch() against
`catchsim bench-planners` on the same 9000 Table I throws, read_replay() of every golden replay,
and a trial run from Python against the same trial from `catchsim bench-trial`'s loop.

    PYTHONPATH=build/release/python python3 bench/python_bench.py build/release/bin/catchsim
"""

import json
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import catchsim


def main(cli):
    with tempfile.TemporaryDirectory() as tmp:
        csv = Path(tmp) / "throws.csv"
        subprocess.run([cli, "throws", "--distribution", "table1", "--throws", "9000", "--out", str(csv)],
                       check=True, capture_output=True)
        states = catchsim.read_throws_csv(csv)
        for spec in ["ds(0.10,0.10,0.05)", "ds"]:
            planner = catchsim.planner(spec)
            problems = [catchsim.problem(s[:3], s[3:]) for s in states[:2000]]
            overhead = []
            for p in problems:
                start = time.perf_counter()
                plan = planner.plan(p)
                overhead.append((time.perf_counter() - start) * 1e6 - plan.compute_ms * 1e3)
            # Seven of each, alternating, and their medians: this machine is shared, and three swung by 20 %.
            cli_runs, batch_runs = [], []
            for _ in range(7):
                out = Path(tmp) / "bench.json"
                subprocess.run([cli, "bench-planners", "--throws-file", str(csv), "--planner", spec, "--json",
                                str(out)], check=True, capture_output=True)
                row = json.loads(out.read_text())["rows"][0]
                cli_runs.append(row["mean_ms"] * len(states))
                start = time.perf_counter()
                r = catchsim.plan_batch(states, spec)
                batch_runs.append((time.perf_counter() - start) * 1e3)
            cli_ms, batch_ms = statistics.median(cli_runs), statistics.median(batch_runs)
            print(f"{spec:22s} plan() overhead over the C++ plan: median {statistics.median(overhead):.2f} us, "
                  f"p90 {statistics.quantiles(overhead, n=10)[-1]:.2f} us (target <= 3 us)")
            print(f"{'':22s} plan_batch of {len(states)} throws: {batch_ms:.1f} ms against bench-planners' "
                  f"{cli_ms:.1f} ms of planning, medians of 7 ({100 * (batch_ms / cli_ms - 1):+.1f} %; target within 10 %); "
                  f"{int(r['success'].sum())} caught, as the CLI's {row['successes']}")


    golden = Path(__file__).resolve().parents[1] / "replays" / "golden"
    for path in sorted(golden.glob("*.mcap")):
        times = []
        for _ in range(20):
            start = time.perf_counter()
            r = catchsim.read_replay(path)
            times.append((time.perf_counter() - start) * 1e3)
        print(f"read_replay {path.name:34s} {path.stat().st_size / 1024:6.0f} KiB, {len(r.state['t']):4d} states: "
              f"median {statistics.median(times):.2f} ms, max {max(times):.2f} ms of 20 (target <= 20 ms)")
    times = []
    for _ in range(5):
        start = time.perf_counter()
        catchsim.run_trial(planner="ds")
        times.append((time.perf_counter() - start) * 1e3)
    print(f"run_trial(planner='ds') of the nominal throw, series kept: median {statistics.median(times):.1f} ms of 5")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "catchsim")
