"""Gymnasium rollouts on the same throws: a random policy of catchsim/JointVelocity-v0, and of
catchsim/CatchPoint-v0 a random choice of cells and DS as the policy (which flies `catchsim
campaign`'s trials exactly); each policy's catch rate, and the last frame of DS's first episode as
an RGB and a depth image (.npy files, for numpy.load).

    PYTHONPATH=build/release/gymnasium-harness:build/release/python python3 examples/gymnasium_rollout.py --episodes 20
"""

import argparse
from pathlib import Path

import numpy as np

import catchsim
import catchsim.envs  # noqa: F401 (registers the environments)
import gymnasium

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--episodes", type=int, default=20)
parser.add_argument("--profile", default="lab")
parser.add_argument("--out", type=Path, default=Path("rollout"))
args = parser.parse_args()
args.out.mkdir(parents=True, exist_ok=True)

ds = catchsim.Planner(catchsim.load_robot(), "ds")


def rollout(env, policy, index):
    """One episode on throw `index`; its final info."""
    obs, info = env.reset(seed=index, options={"index": index})
    while True:
        obs, reward, terminated, truncated, info = env.step(policy(env, obs, info))
        if terminated or truncated:
            return info


policies = {
    ("catchsim/JointVelocity-v0", "random"): lambda env, obs, info: env.action_space.sample(),
    ("catchsim/CatchPoint-v0", "random"): lambda env, obs, info: env.action_space.sample(),
    ("catchsim/CatchPoint-v0", "ds"): lambda env, obs, info: env.unwrapped.cell_of(ds.plan(info["problem"])),
}
for (env_id, name), policy in policies.items():
    env = gymnasium.make(env_id, profile=args.profile)
    env.action_space.seed(0)
    outcomes = [rollout(env, policy, i)["outcome"] for i in range(args.episodes)]
    caught = outcomes.count("caught")
    print(f"{env_id:26} {name:6} {caught:3d} of {args.episodes} caught ({100 * caught / args.episodes:5.1f} %); "
          f"{', '.join(f'{o} {outcomes.count(o)}' for o in sorted(set(outcomes)))}")

# DS's first episode to its end, as a camera beside the robot sees it there: the picture, and the
# depth (the same episode again: a seed and index give it bit for bit).
frames = {}
for mode in ("rgb_array", "depth_array"):
    env = gymnasium.make("catchsim/CatchPoint-v0", profile=args.profile, render_mode=mode, width=320, height=240)
    rollout(env, policies[("catchsim/CatchPoint-v0", "ds")], 0)
    frames[mode] = env.render()
    np.save(args.out / f"last_frame_{mode}.npy", frames[mode])
depth = frames["depth_array"]
seen = depth[depth < depth.max()]
print(f"last frame of DS's episode 0: {args.out}/last_frame_rgb_array.npy {frames['rgb_array'].shape}, "
      f"last_frame_depth_array.npy {depth.shape}, {seen.min():.2f}-{seen.max():.2f} m where something is")
