"""Rollouts: the policy batched over a ``gaitnet.VecEnv``, locally or in
rollout workers that are Ray actors (``--ray-address``), each holding its own
``VecEnv``.

Every iteration starts from a seeded reset of every environment (seed from
the run seed, the iteration and the worker), and the action noise comes from a
torch generator seeded the same way: a rollout depends only on the weights
and the iteration, which makes runs resumable bit for bit. Episodes still
running at the end of a rollout are bootstrapped with the value of the last
state; episodes cut by the horizon with the value of their final state
(time-limit bootstrapping)."""
import os
import time
from pathlib import Path

import numpy as np
import torch

import gaitnet

PACKAGE_ROOT = str(Path(__file__).resolve().parents[1])
REWARD_TERMS = ("reward_head", "reward_stride", "reward_velocity", "reward_energy")


def iteration_seed(seed, iteration, worker):
    """A 63-bit seed for (run seed, iteration, worker)."""
    return int(np.random.SeedSequence([seed, iteration, worker]).generate_state(2, np.uint64)[0] >> np.uint64(1))


@torch.no_grad()
def collect(env, policy, value, steps, gamma, seed):
    """``steps`` control steps of every environment of ``env``. Returns flat
    float32 arrays ``obs``, ``actions``, ``logp``, ``adv``-ready ``rewards``,
    ``values``, ``dones`` (T, n), ``last_value`` (n,), plus statistics:
    finished episodes' returns and lengths, the mean of each reward term,
    termination counts, and the muscle network's coordination samples."""
    n, d, a = env.num_envs, env.obs_dim, env.action_dim
    gen = torch.Generator().manual_seed(seed)
    obs_buf = np.zeros((steps, n, d), np.float32)
    act_buf = np.zeros((steps, n, a), np.float32)
    logp_buf = np.zeros((steps, n), np.float32)
    rew_buf = np.zeros((steps, n), np.float32)
    val_buf = np.zeros((steps, n), np.float32)
    done_buf = np.zeros((steps, n), np.float32)
    terms = {k: 0.0 for k in REWARD_TERMS}
    returns, lengths, reasons, alphas = [], [], {}, []
    obs, _ = env.reset(seed)
    obs = torch.from_numpy(obs.copy())
    t0 = time.perf_counter()
    for t in range(steps):
        dist = policy.distribution(obs)
        action = dist.mean + dist.stddev * torch.randn(dist.mean.shape, generator=gen)
        obs_buf[t] = obs.numpy()
        act_buf[t] = action.numpy()
        logp_buf[t] = dist.log_prob(action).sum(-1).numpy()
        val_buf[t] = value(policy.normalizer(obs)).numpy()
        next_obs, reward, terminated, truncated, info = env.step(action.numpy())
        reward = reward.astype(np.float32)
        if truncated.any():
            final = torch.from_numpy(info["final_obs"][truncated])
            reward[truncated] += gamma * value(policy.normalizer(final)).numpy()
        rew_buf[t] = reward
        done_buf[t] = terminated | truncated
        for k in REWARD_TERMS:
            terms[k] += float(info[k].sum())
        ended = info["_final_obs"]
        returns += info["episode_return"][ended].tolist()
        lengths += info["episode_length"][ended].tolist()
        for why in info["termination"]:
            if why:
                key = why.split(" ")[0].rstrip(":")
                reasons[key] = reasons.get(key, 0) + 1
        reasons["horizon"] = reasons.get("horizon", 0) + int(truncated.sum())
        if "alpha" in info:
            alphas.append(float(info["alpha"].mean()))
        obs = torch.from_numpy(next_obs.copy())
    wall = time.perf_counter() - t0
    last_value = value(policy.normalizer(obs)).numpy()
    samples = env.coordination_samples()
    return {
        "obs": obs_buf, "actions": act_buf, "logp": logp_buf, "rewards": rew_buf, "values": val_buf, "dones": done_buf,
        "last_value": last_value,
        "episode_returns": returns, "episode_lengths": lengths,
        "terms": {k: v / (steps * n) for k, v in terms.items()},
        "terminations": reasons, "alpha": float(np.mean(alphas)) if alphas else None,
        "coordination": samples if samples["activations"].shape[0] else None,
        "env_seconds": wall,
    }


class LocalSampler:
    """One ``VecEnv`` in this process."""

    def __init__(self, num_envs, env_config):
        self.env = gaitnet.VecEnv(num_envs, env_config)

    def spaces(self):
        return self.env.obs_dim, self.env.action_dim

    def sample(self, policy, value, steps, gamma, seed, iteration):
        return [collect(self.env, policy, value, steps, gamma, iteration_seed(seed, iteration, 0))]


class RaySampler:
    """``workers`` Ray actors, each with a ``VecEnv`` of ``num_envs``
    environments; every iteration they receive the weights and return
    their rollouts."""

    def __init__(self, address, workers, num_envs, env_config, threads_per_worker=1, num_cpus=None):
        """``address``: a Ray cluster address (``"auto"``, ``"host:port"``) or
        ``"local"`` to start a local instance of ``num_cpus`` CPUs."""
        import ray

        if not ray.is_initialized():
            # The workers import this package: put it on their path.
            path = os.pathsep.join(p for p in [PACKAGE_ROOT, os.environ.get("PYTHONPATH", "")] if p)
            ray.init(address=address, num_cpus=num_cpus, include_dashboard=False, log_to_driver=False,
                     runtime_env={"env_vars": {"PYTHONPATH": path}})
        self.ray = ray
        cfg = dict(env_config, threads=threads_per_worker)

        @ray.remote(num_cpus=threads_per_worker)
        class RolloutWorker:
            def __init__(self, policy_args, value_args):
                from gaitnet_train.networks import Policy, Value

                torch.set_num_threads(1)
                self.env = gaitnet.VecEnv(num_envs, cfg)
                self.policy, self.value = Policy(*policy_args), Value(*value_args)

            def spaces(self):
                return self.env.obs_dim, self.env.action_dim

            def sample(self, policy_state, value_state, steps, gamma, seed):
                self.policy.load_state_dict(policy_state)
                self.value.load_state_dict(value_state)
                return collect(self.env, self.policy, self.value, steps, gamma, seed)

        probe = gaitnet.VecEnv(1, dict(cfg, threads=1))
        self.obs_dim, self.action_dim = probe.obs_dim, probe.action_dim
        self.actor_class, self.actors = RolloutWorker, []
        self.workers = workers

    def spaces(self):
        return self.obs_dim, self.action_dim

    def start(self, policy_args, value_args):
        self.actors = [self.actor_class.remote(policy_args, value_args) for _ in range(self.workers)]

    def sample(self, policy, value, steps, gamma, seed, iteration):
        ps = {k: v.clone() for k, v in policy.state_dict().items()}
        vs = {k: v.clone() for k, v in value.state_dict().items()}
        futures = [w.sample.remote(ps, vs, steps, gamma, iteration_seed(seed, iteration, i)) for i, w in enumerate(self.actors)]
        return self.ray.get(futures)
