"""gaitnet.VecEnv: API and shapes, auto-reset, errors, determinism per seed
(and across thread counts under resets over random bodies in muscle mode),
memory that settles under load, the GIL released while stepping, and the
Gymnasium wrapper."""
import threading
import time

import numpy as np
import pytest

import gaitnet

from gaitnet_train import vec_env_soak
from gaitnet_train.gym_env import GaitNetVectorEnv

# Six control steps per episode at 30 Hz; no pose optimisation: fast resets.
TORQUE = {"actuation": "torques", "horizon": 0.2, "pose_optimization": False, "threads": 2}


def random_actions(env, rng, scale=0.5):
    return (scale * rng.standard_normal((env.num_envs, env.action_dim))).astype(np.float32)


def test_shapes_info_and_auto_reset():
    env = gaitnet.VecEnv(3, TORQUE)
    n_act = env.n_actuated
    assert (env.num_envs, len(env), env.action_dim) == (3, 3, n_act + 1)
    assert env.obs_dim == sum(b[2] for b in env.layout) and env.layout[0][0] == "com_velocity"
    obs, info = env.reset(7)
    assert obs.shape == (3, env.obs_dim) and obs.dtype == np.float32 and np.isfinite(obs).all()
    zero = np.zeros((3, env.action_dim), np.float32)
    for step in range(1, 7):
        obs, reward, terminated, truncated, info = env.step(zero)
        assert reward.shape == (3,) and reward.dtype == np.float32 and terminated.dtype == bool
        for k in ("reward_head", "reward_stride", "reward_velocity", "reward_energy"):
            assert info[k].shape == (3,) and ((0 <= info[k]) & (info[k] <= 1)).all()
        # Torque mode has no activations: the energy term is 1; the total is the product plus it.
        total = info["reward_head"] * info["reward_stride"] * info["reward_velocity"] + info["reward_energy"]
        assert np.allclose(reward, total, rtol=1e-6)
        assert len(info["termination"]) == 3
        if step < 6:
            assert not truncated.any() and not info["_final_obs"].any()
    # The horizon (0.2 s = 6 control steps) truncates every episode; the envs restarted.
    assert truncated.all() and not terminated.any() and info["_final_obs"].all()
    assert (info["episode_length"] == 6).all() and np.isfinite(info["episode_return"]).all()
    assert not np.array_equal(info["final_obs"], obs), "obs is the new episode's first state"
    # With phase-based mirroring the policy sees phi in [0, 0.5) only.
    gait = dict((b[0], b[1]) for b in env.layout)["gait"]
    assert ((0 <= obs[:, gait]) & (obs[:, gait] < 0.5)).all()
    obs, _, _, truncated, info = env.step(zero)
    assert not truncated.any() and (info["episode_length"] == 0).all()


def test_errors_name_the_argument_or_field():
    with pytest.raises(ValueError, match="`domain.stride`"):
        gaitnet.VecEnv(1, {"domain": {"stride": [0.1, 2.0]}})
    with pytest.raises(ValueError, match="unknown key"):
        gaitnet.VecEnv(1, {"horizn": 1.0})
    with pytest.raises(ValueError, match="no muscle unit named 'L_Nothing'"):
        gaitnet.VecEnv(1, {"domain": {"muscles": ["L_Nothing"]}})
    env = gaitnet.VecEnv(2, TORQUE)
    a = np.zeros((2, env.action_dim), np.float32)
    with pytest.raises(ValueError, match="before reset"):
        env.step(a)
    env.reset(0)
    with pytest.raises(ValueError, match="'actions'.*expected \\(2, "):
        env.step(np.zeros((2, 3), np.float32))
    a[1, 4] = np.nan
    with pytest.raises(ValueError, match=r"actions\[1, 4\] is NaN"):
        env.step(a)


def rollout(seed, threads, steps=12):
    env = gaitnet.VecEnv(4, dict(TORQUE, horizon=0.3, threads=threads))
    rng = np.random.default_rng(3)
    obs, _ = env.reset(seed)
    out = [obs.copy()]
    for _ in range(steps):
        obs, reward, *_ = env.step(random_actions(env, rng))
        out += [obs.copy(), reward.copy()]
    return out


def test_same_seed_same_result_bit_for_bit_on_any_thread_count():
    a, b, c = rollout(5, threads=1), rollout(5, threads=2), rollout(6, threads=2)
    assert all(np.array_equal(x, y) for x, y in zip(a, b))
    assert not np.array_equal(a[0], c[0]), "another seed, other start phases"


def test_muscle_mode_resets_over_random_bodies_are_bit_identical_on_1_and_2_threads():
    def run(threads):
        env = gaitnet.VecEnv(4, vec_env_soak.config("muscles", threads, horizon=0.4))
        rng = np.random.default_rng(11)
        out, ended = [env.reset(2)[0].copy()], 0
        for _ in range(30):
            obs, reward, term, trunc, _ = env.step(random_actions(env, rng))
            out += [obs.copy(), reward.copy()]
            ended += int(term.sum() + trunc.sum())
        return out, ended

    (a, ended), (b, _) = run(1), run(2)
    assert ended >= 4, "every environment was reset at least once"
    assert all(np.array_equal(x, y) for x, y in zip(a, b))


def test_memory_settles_under_load_with_resets():
    # The full-length figures (10^6 torque-mode and 10^5 muscle-mode steps) come from `python -m gaitnet_train.vec_env_soak`.
    for actuation, steps in (("torques", 40_000), ("muscles", 4_000)):
        r = vec_env_soak.soak(actuation, steps, threads=2)
        assert r["episodes_terminated"] + r["episodes_truncated"] > 100 and r["non_finite_steps"] == 0, r
        assert r["growth_percent"] < 5.0, (actuation, r["memory_env_steps_mb"])


def test_gil_is_released_during_step():
    env = gaitnet.VecEnv(2, {"actuation": "muscles", "pose_optimization": False, "threads": 1})
    env.reset(0)
    zero = np.zeros((2, env.action_dim), np.float32)
    count, stop = [0], threading.Event()

    def spin():
        while not stop.is_set():
            count[0] += 1

    t = threading.Thread(target=spin)
    t.start()
    progress, wall, steps = 0, 0.0, 0
    try:
        # Steps until 0.1 s were spent inside them (however fast the machine), at most 400.
        while wall < 0.1 and steps < 400:
            before, t0 = count[0], time.perf_counter()
            env.step(zero)
            wall += time.perf_counter() - t0
            progress += count[0] - before
            steps += 1
    finally:
        stop.set()
        t.join()
    # Holding the GIL for the whole step, the other thread could hardly count during it.
    assert progress > 1000, (progress, wall, steps)


def test_gymnasium_wrapper():
    env = GaitNetVectorEnv(2, TORQUE)
    obs, info = env.reset(seed=1)
    assert env.observation_space.shape == (2, obs.shape[1]) and obs.shape[0] == 2
    actions = env.action_space.sample() * 0.0
    obs2, reward, terminated, truncated, info = env.step(actions)
    assert obs2.shape == obs.shape and reward.dtype == np.float64 and terminated.shape == (2,)
    obs3, _ = env.reset(seed=1)
    assert np.array_equal(obs, obs3)
