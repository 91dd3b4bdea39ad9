"""Gymnasium environments on catchsim's trial: the same simulator `catchsim run` flies, stepped by
a policy. Needs gymnasium (1.x, from pip; an optional dependency), checked on import.

    import gymnasium, catchsim.envs
    env = gymnasium.make("catchsim/JointVelocity-v0", profile="lab")

catchsim/JointVelocity-v0 (JointVelocityEnv): the policy commands the eight joint velocities.
- action: (8,) float32 in [-1, 1], each times its joint's Table II speed (rad/s for the six arm
  joints, m/s for base x and y), held for `control_every` control steps (1 ms each), through the
  actuation model as PD's commands go.
- observation: (25,) float32 within finite bounds, what the robot knows (Trial.observation), world frame, SI units:
  0-7 q and 8-15 qd as the controller sees them (the base through odometry); 16 whether the
  estimator has the ball (0 or 1); 17-19 its position (m) and 20-22 velocity (m/s); 23 the
  estimate's age (s); 24 the time since release (s).
- reward: 1 when the trial ends with the ball caught (held in the cup for trial.hold_time), else 0.
- terminated when the trial ends before its time limit (caught, the ball on the floor, a
  non-finite state); truncated when it reaches trial.max_time.
- info: outcome (None until the end), closest_distance (m, the ball to the catch point so far; -1
  before the first step) and t; at the end also the trial's result (Trial.result).

reset(seed=s) draws the episode's throw index from the environment's generator, so a seed gives
the same episode bit for bit; the throw is trial `index` of `distribution` for catchsim's
`throw_seed`, with the sensor noise of that index, as `catchsim run --index` flies it. The other
keyword arguments are Trial's (profile="lab", config={...}, latency=0.1, ...).
"""

import numpy as np

from ._engine import Trial, _optional

gymnasium = _optional("gymnasium", "catchsim.envs")
spaces = gymnasium.spaces

class JointVelocityEnv(gymnasium.Env):
    metadata = {"render_modes": []}

    def __init__(self, control_every=10, distribution="fig5", throw_seed=1, **scenario):
        if not (isinstance(control_every, int) and control_every >= 1):
            raise ValueError(f"control_every: expected an integer >= 1, got {control_every!r}")
        self.control_every = control_every
        self._trial_options = dict(scenario, distribution=distribution, seed=throw_seed)
        # The trial's own limits, from a trial of this scenario (InputError now for a bad one).
        probe = Trial(**self._trial_options)
        from . import load_robot

        limits = load_robot().limits
        self._speed = limits[:, 2].copy()
        self._max_time = probe.config["max_time"]
        self.action_space = spaces.Box(-1.0, 1.0, (8,), np.float32)
        # Bounds no state reaches: the joints' stops and a margin, ten times their speeds (an impact
        # jolts a joint past its limit), the envelope catchsim takes ball states in, the time limit.
        span = np.maximum(np.abs(limits[:, 0]), np.abs(limits[:, 1])) * 2.0 + 1.0
        low = np.concatenate([-span, -10.0 * self._speed, [0.0], [-100.0] * 3, [-100.0] * 3, [0.0], [0.0]])
        high = np.concatenate([span, 10.0 * self._speed, [1.0], [100.0] * 3, [100.0] * 3, [60.0], [60.0]])
        self.observation_space = spaces.Box(low.astype(np.float32), high.astype(np.float32), dtype=np.float32)
        self._trial = None
        self.index = None

    def _observation(self):
        return self._trial._trial.observation_vector()

    def _info(self):
        trial = self._trial._trial
        return {"outcome": trial.result["outcome"] if trial.done else None, "closest_distance": trial.closest_distance,
                "t": trial.time}

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self.index = int(self.np_random.integers(0, 2**31 - 1))
        self._trial = Trial(index=self.index, **self._trial_options)
        return self._observation(), self._info()

    def step(self, action):
        if self._trial is None:
            raise RuntimeError("step() before reset()")
        # One call for the control steps: the clip to [-1, 1] and the scaling by Table II in C++.
        self._trial._trial.step_normalized(action, self.control_every)
        info = self._info()
        if not info["outcome"]:
            return self._observation(), 0.0, False, False, info
        result = self._trial.result
        info["result"] = result
        caught = result["outcome"] == "caught"
        truncated = not caught and self._trial.time >= self._max_time - 1e-9
        return self._observation(), 1.0 if caught else 0.0, not truncated, truncated, info


gymnasium.register(id="catchsim/JointVelocity-v0", entry_point="catchsim.envs:JointVelocityEnv")
