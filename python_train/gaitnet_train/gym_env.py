"""A Gymnasium vector environment over ``gaitnet.VecEnv`` for standard
tools (e.g. CleanRL-style loops, Gymnasium wrappers).

Autoreset mode ``SAME_STEP``: an environment whose episode ended in a step
returns the first observation of its next episode, and ``info["final_obs"]``
(rows marked by ``info["_final_obs"]``) holds the observation it ended in.
Arrays are copies, safe to keep. Actions are unbounded (the policy's
Gaussian); the environment scales them (0.04 rad per unit for joints,
0.01 cycle for the phase)."""
import gymnasium
import numpy as np
from gymnasium.vector import AutoresetMode
from gymnasium.vector.utils import batch_space

import gaitnet


class GaitNetVectorEnv(gymnasium.vector.VectorEnv):
    """``num_envs`` GaitNet environments; ``config`` as for ``gaitnet.VecEnv``."""

    metadata = {"autoreset_mode": AutoresetMode.SAME_STEP}

    def __init__(self, num_envs, config=None):
        self.env = gaitnet.VecEnv(num_envs, config)
        self.num_envs = num_envs
        self.single_observation_space = gymnasium.spaces.Box(-np.inf, np.inf, (self.env.obs_dim,), np.float32)
        self.single_action_space = gymnasium.spaces.Box(-np.inf, np.inf, (self.env.action_dim,), np.float32)
        self.observation_space = batch_space(self.single_observation_space, num_envs)
        self.action_space = batch_space(self.single_action_space, num_envs)

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        # Without a seed, draw one from the generator Gymnasium seeds.
        s = seed if seed is not None else int(self.np_random.integers(0, 2**63 - 1))
        obs, info = self.env.reset(s)
        return obs.copy(), dict(info)

    def step(self, actions):
        obs, reward, terminated, truncated, info = self.env.step(np.asarray(actions, np.float32))
        info = dict(info)
        info["final_obs"] = info["final_obs"].copy()
        return obs.copy(), reward.astype(np.float64), terminated.copy(), truncated.copy(), info
