"""catchsim.envs against Gymnasium's own code: its environment checker, its vector environments,
and the trial underneath (tests/gymnasium_test.sh runs these with the pinned gymnasium)."""
import warnings

import numpy as np
import pytest

import gymnasium
from gymnasium.utils.env_checker import check_env

import catchsim
import catchsim.envs

ID = "catchsim/JointVelocity-v0"


def rollout(env, seed, steps, actions):
    obs, _ = env.reset(seed=seed)
    out = [obs]
    for k in range(steps):
        obs, reward, terminated, truncated, _ = env.step(actions[k])
        out.append(obs)
        if terminated or truncated:
            break
    return np.array(out)


def test_gymnasiums_checker_passes_without_a_warning():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(gymnasium.make(ID).unwrapped)
        check_env(gymnasium.make(ID, profile="lab", control_every=5).unwrapped)


def test_a_seed_gives_the_same_episode_bit_for_bit_and_another_seed_another():
    env = gymnasium.make(ID, profile="lab")
    actions = np.random.default_rng(0).uniform(-0.3, 0.3, (40, 8)).astype(np.float32)
    a, b = rollout(env, 7, 40, actions), rollout(env, 7, 40, actions)
    assert np.array_equal(a, b)
    assert not np.array_equal(a, rollout(env, 8, 40, actions))


def test_the_environment_is_the_trial_stepped_with_its_actions():
    env = gymnasium.make(ID, profile="lab", control_every=4).unwrapped
    obs, _ = env.reset(seed=11)
    trial = catchsim.Trial(profile="lab", index=env.index, distribution="fig5", seed=1)
    speed = catchsim.load_robot().limits[:, 2]
    action = np.full(8, 0.2, dtype=np.float32)
    for _ in range(25):
        obs, *_ = env.step(action)
        for _ in range(4):
            trial.step(action.astype(np.float64) * speed)
    o = trial.observation
    assert np.array_equal(obs[:8], o["q"].astype(np.float32)) and np.array_equal(obs[17:20], o["ball_p"].astype(np.float32))


def test_a_vector_of_two_async_workers_gives_the_episodes_of_one_env():
    seeds, steps = [5, 6], 30
    actions = np.random.default_rng(1).uniform(-0.5, 0.5, (steps, 2, 8)).astype(np.float32)
    vec = gymnasium.make_vec(ID, num_envs=2, vectorization_mode="async")
    try:
        obs, _ = vec.reset(seed=seeds)
        vec_obs = [obs]
        for k in range(steps):
            obs, *_ = vec.step(actions[k])
            vec_obs.append(obs)
    finally:
        vec.close()
    vec_obs = np.array(vec_obs)
    one = gymnasium.make(ID)
    for i, seed in enumerate(seeds):
        alone = rollout(one, seed, steps, actions[:, i])
        assert np.array_equal(alone, vec_obs[: len(alone), i])


def test_episodes_end_with_the_trials_outcome():
    env = gymnasium.make(ID)
    env.reset(seed=2)
    while True:
        _, reward, terminated, truncated, info = env.step(np.zeros(8, dtype=np.float32))
        if terminated or truncated:
            break
    assert terminated and not truncated and reward == 0.0
    assert info["outcome"] == info["result"]["outcome"] != "caught"
    with pytest.raises(ValueError, match="control_every"):
        gymnasium.make(ID, control_every=0)
