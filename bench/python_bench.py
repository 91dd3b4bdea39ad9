"""Prints what the Python binding costs over the C++ core (issue 17's targets; printed, not asserted):
per-call overhead of catchsim.plan() over the C++ plan it wraps, plan_batch() against
`catchsim bench-planners` on the same 9000 Table I throws, read_replay() of every golden replay,
a trial run from Python against the same trial from `catchsim bench-trial`'s loop, and what a loop
driven from Python costs per control step (step(), step(action)) over the C++ loop (run()), and a
planner written in Python per call over the same planner as a spec; and, where gymnasium imports
(build/release/gymnasium-harness, which CTest's gymnasium_env installs), the environment's steps
per second and their overheads (JointVelocity-v0 over Trial.step, CatchPoint-v0 with DS as the
policy over the trial that plans for itself).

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
    loop_overheads()
    gymnasium_rates()


def loop_overheads():
    import numpy as np

    def run(trial):
        trial.run()
        return len(trial.series()["t"])

    def stepped(trial):
        n = 1
        while trial.step():
            n += 1
        return n

    def acted(trial):
        # Each step's action the command PD gave the step before: the same kind of flight, driven
        # from Python (no planning: the references stay the start pose's).
        n, action = 1, np.zeros(8)
        while trial.step(action):
            action = trial.state["cmd"]
            n += 1
        return n

    # Paired and alternating, 11 times: this machine is shared.
    per = {run: [], stepped: [], acted: []}
    for _ in range(11):
        for drive in per:
            trial = catchsim.Trial(planner="ds")
            start = time.perf_counter()
            steps = drive(trial)
            per[drive].append((time.perf_counter() - start) * 1e6 / steps)
    cpp, py, act = (statistics.median(per[d]) for d in (run, stepped, acted))
    diff = statistics.median(b - a for a, b in zip(per[run], per[stepped]))
    print(f"control step, nominal throw: run() {cpp:.1f} us, a Python loop of step() {py:.1f} us (paired difference "
          f"{diff:+.1f} us, {100 * diff / cpp:+.0f} %), of step(action) with state['cmd'] read back {act:.1f} us; "
          f"medians of 11")

    model = catchsim.load_robot()
    ds = catchsim.Planner(model, "ds")

    def my_ds(problem):
        p = ds.plan(problem)
        return p if p.success else None

    # Paired: each Python-planned trial against the spec's trial just before it, 11 pairs.
    extra, calls = [], 0
    for _ in range(11):
        walls = []
        for planner in ("ds", my_ds):
            start = time.perf_counter()
            t = catchsim.run_trial(planner=planner)
            walls.append((time.perf_counter() - start) * 1e6)
        calls = t.result["plans"]
        extra.append((walls[1] - walls[0]) / calls)
    print(f"a Python planner (DS through catchsim.Planner): {statistics.median(extra):+.1f} us per call over the "
          f"spec 'ds' (median of 11 paired trials, {calls} calls each; quartiles "
          f"{statistics.quantiles(extra, n=4)[0]:+.1f} to {statistics.quantiles(extra, n=4)[2]:+.1f} us)")


def gymnasium_rates():
    """Steps per second of catchsim/JointVelocity-v0 (10 control steps a step), one process and a
    vector of two, and its overhead over Trial.step(action) at the same control rate."""
    try:
        import gymnasium
        import catchsim.envs  # noqa: F401
    except ImportError as e:
        print(f"gymnasium: not measured ({e}); PYTHONPATH=build/release/gymnasium-harness:... measures it")
        return
    import numpy as np

    action = np.full(8, 0.1, dtype=np.float32)
    speed = catchsim.load_robot().limits[:, 2]
    env = gymnasium.make("catchsim/JointVelocity-v0").unwrapped
    env_us, trial_us = [], []
    for k in range(11):
        env.reset(seed=k)
        start, n = time.perf_counter(), 0
        while True:
            n += 1
            if any(env.step(action)[2:4]):
                break
        env_us.append((time.perf_counter() - start) * 1e6 / n)
        trial = catchsim.Trial(index=env.index, distribution="fig5", seed=1)
        command = action.astype(np.float64) * speed
        start, m, going = time.perf_counter(), 0, True
        while going:
            m += 1
            for _ in range(10):
                going = trial.step(command)
                if not going:
                    break
        trial_us.append((time.perf_counter() - start) * 1e6 / m)
    e, t = statistics.median(env_us), statistics.median(trial_us)
    print(f"gymnasium JointVelocity-v0: {1e6 / e:.0f} steps/s in one process ({e:.0f} us a step of 10 control steps), "
          f"Trial.step(action) x10 {t:.0f} us: overhead {100 * (e / t - 1):+.1f} % (target <= 15 %), medians of 11")
    vec = gymnasium.make_vec("catchsim/JointVelocity-v0", num_envs=2, vectorization_mode="async")
    try:
        vec.reset(seed=[1, 2])
        actions = np.tile(action, (2, 1))
        start, n = time.perf_counter(), 300
        for _ in range(n):
            vec.step(actions)
        rate = 2 * n / (time.perf_counter() - start)
    finally:
        vec.close()
    print(f"gymnasium make_vec(num_envs=2, async): {rate:.0f} env steps/s ({n} steps of the vector, auto-reset)")
    catch_point_rates(gymnasium)


def catch_point_rates(gymnasium):
    """catchsim/CatchPoint-v0 with DS as its policy: episodes against the same trials planning for
    themselves (run()), and env steps (planning calls) per second, one process and a vector of two."""
    env = gymnasium.make("catchsim/CatchPoint-v0").unwrapped
    ds = catchsim.Planner(catchsim.load_robot(), "ds")
    env_ms, run_ms, calls = [], [], 0
    for k in range(11):
        start = time.perf_counter()
        _, info = env.reset(options={"index": k})
        while True:
            calls += 1
            _, _, terminated, truncated, info = env.step(env.cell_of(ds.plan(info["problem"])))
            if terminated or truncated:
                break
        env_ms.append((time.perf_counter() - start) * 1e3)
        start = time.perf_counter()
        catchsim.Trial(index=k, distribution="fig5", seed=1).run()
        run_ms.append((time.perf_counter() - start) * 1e3)
    e, r = statistics.median(env_ms), statistics.median(run_ms)
    print(f"gymnasium CatchPoint-v0, DS as the policy: {e:.1f} ms an episode ({calls / sum(env_ms) * 1e3:.0f} steps/s, "
          f"{calls / 11:.0f} planning calls an episode), Trial.run() {r:.1f} ms: overhead {100 * (e / r - 1):+.1f} %, "
          "medians of 11")
    vec = gymnasium.make_vec("catchsim/CatchPoint-v0", num_envs=2, vectorization_mode="async")
    try:
        vec.reset(seed=[1, 2])
        vec.action_space.seed(0)
        start, n = time.perf_counter(), 300
        for _ in range(n):
            vec.step(vec.action_space.sample())
        rate = 2 * n / (time.perf_counter() - start)
    finally:
        vec.close()
    print(f"gymnasium CatchPoint-v0 make_vec(num_envs=2, async), random cells: {rate:.0f} env steps/s ({n} steps)")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "catchsim")
