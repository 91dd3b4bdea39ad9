"""catchsim from Python: the UR10-on-Ridgeback model, its kinematics, the catch planners, closed-loop
trials, campaigns, sweeps and replay files.

Units are SI (m, s, rad) and every position is in the world frame W: z up, the floor at z = 0,
the base at (x_b, y_b) on it. A joint vector is (q1..q6 of the UR10, base x, base y).

    import catchsim
    p = catchsim.problem(position=[2.0, 2.0, 1.5], velocity=[-2.3, -2.3, 3.9])
    plan = catchsim.plan(p, "ds(0.05,0.05,0.05)")
    plan.success, plan.t_f, plan.q_f
    trial = catchsim.run_trial(planner="sqp", distribution="fig5", index=3)
    trial.outcome, trial.series()["ball_p"]

Bad input raises catchsim.InputError (a ValueError) with the C++ message; a read or write the
machine refuses (a full disk, permissions) raises catchsim.IoError (an OSError); a plug-in's planner
or controller that fails in a trial raises catchsim.PluginError (a RuntimeError).
"""

import csv
import os
import sys
from pathlib import Path

# What the module needs from this interpreter, said before the first call fails without it.
try:
    import numpy  # noqa: F401
except ImportError:
    raise ImportError(f"catchsim needs NumPy, which this interpreter ({sys.executable}) cannot import: "
                      f"{sys.executable} -m pip install numpy") from None
try:
    from . import _catchsim  # noqa: F401
except ImportError as e:
    built = sorted(p.name for p in Path(__file__).parent.glob("_catchsim*"))
    raise ImportError(f"catchsim's C++ module ({', '.join(built) or 'none found'}) does not load in this interpreter "
                      f"({sys.executable}, Python {sys.version.split()[0]}): {e}. Build catchsim for it "
                      f"(cmake -DPython3_EXECUTABLE={sys.executable}) or run the Python it was built for") from None

from ._catchsim import (CatchProblem, InputError, IoError, Plan, Planner, PluginError, RobotModel, check_feasibility,
                        controller_spec_help, loaded_plugins, planner_spec_help, verify_catch)
from . import _catchsim
from ._engine import Campaign, Replay, Sweep, Trial, bounce, campaign, explain, read_replay, run_trial, sweep, throws

__all__ = ["Campaign", "CatchProblem", "InputError", "IoError", "Plan", "Planner", "PluginError", "Replay", "RobotModel",
           "Sweep", "Trial", "assets_dir", "bounce", "campaign", "check_feasibility", "controller_spec_help",
           "explain", "forward_kinematics",
           "inverse_kinematics", "load_plugin", "load_robot", "loaded_plugins", "plan", "plan_batch", "planner",
           "planner_spec_help", "problem", "read_replay", "read_throws_csv", "run_trial", "sweep", "throws",
           "verify_catch"]


def assets_dir():
    """catchsim's data directory: $CATCHSIM_ASSETS, else share/catchsim/assets above this package
    (the build tree's and an installed prefix's)."""
    env = os.environ.get("CATCHSIM_ASSETS")
    if env:
        return Path(env)
    for parent in Path(__file__).resolve().parents:
        candidate = parent / "share" / "catchsim" / "assets"
        if candidate.is_dir():
            return candidate
    raise InputError("catchsim: no assets found above " + str(Path(__file__).parent) + "; set CATCHSIM_ASSETS")


_default_model = None
_planners = {}


def load_robot(path=None):
    """The robot's kinematic model (JSON), by default assets/robot/ur10_ridgeback.json."""
    global _default_model
    if path is not None:
        return _catchsim.load_robot_model(str(path))
    if _default_model is None:
        _default_model = _catchsim.load_robot_model(str(assets_dir() / "robot" / "ur10_ridgeback.json"))
    return _default_model


def forward_kinematics(q, model=None):
    """Catch point and approach normal (world) of joint vectors q, shape (8,) or (N, 8).
    Returns (p, n), each (3,) or (N, 3)."""
    return _catchsim.forward_kinematics(model or load_robot(), q)


def inverse_kinematics(position, normal, base_x=0.0, base_y=0.0, q6=None, model=None):
    """Every arm solution (k, 6), k <= 8, that puts the catch point at `position` with the cup's
    axis along `normal` (world, any length > 0) from a base at (base_x, base_y); q6 defaults to the
    model's fixed sixth joint. Angles are wrapped into the joint limits."""
    return _catchsim.inverse_kinematics(model or load_robot(), position, normal, base_x, base_y, q6)


def problem(position, velocity, q0=None, qd0=None, weight_arm=1.0, weight_base=5.0, floor_z=0.0, model=None):
    """The catch problem (Eqn 3) for a ball at `position` (m) with `velocity` (m/s) now, a ballistic
    flight, and the robot at q0 (default: the model's start) moving at qd0 (default: rest)."""
    return CatchProblem(model or load_robot(), position, velocity, q0, qd0, weight_arm, weight_base, floor_z)


def planner(spec="ds", model=None):
    """The planner of a spec (see planner_spec_help()), kept for reuse: a plan then allocates nothing."""
    model = model or load_robot()
    key = (id(model), spec)
    if key not in _planners:
        _planners[key] = (model, Planner(model, spec))
    return _planners[key][1]


def plan(problem, spec="ds", model=None):
    """Plans one catch. Returns a Plan: status, success, q_f (8,), t_f (s), cost (Eqn 9),
    compute_ms, evaluations, grid_samples."""
    return planner(spec, model).plan(problem)


def plan_batch(states, spec="ds", q0=None, model=None):
    """Plans N throws from ball states (N, 6) = (px, py, pz, vx, vy, vz), world, now, each from q0
    (default: the model's start) at rest, without the GIL. Returns a dict of arrays: success (N,),
    t_f (N,), q_f (N, 8), cost (N,) (NaN where no catch) and compute_ms (N,)."""
    return planner(spec, model).plan_batch(states, q0)


def load_plugin(path):
    """Loads a plug-in (a shared library built with CATCHSIM_PLUGIN, examples/plugin): its planners
    and controllers then work wherever a spec does, Planner(model, spec) and every keyword that
    takes one. Once per file; InputError naming the file when it cannot be loaded. The keyword
    plugin= of Trial, campaign and sweep loads one too and records it in the manifest."""
    _catchsim.load_plugin(str(path))


def read_throws_csv(path):
    """Ball states (N, 6) from a throws CSV as `catchsim throws --out` writes it (px..vz columns)."""
    import numpy as np

    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise InputError(str(path) + ": no throws")
    keys = ["px", "py", "pz", "vx", "vy", "vz"]
    missing = [k for k in keys if k not in rows[0]]
    if missing:
        raise InputError(str(path) + ": missing column " + missing[0])
    return np.array([[float(r[k]) for k in keys] for r in rows])
