"""Shared fixtures of the Python tests of the `gaitnet` module.

Models under test:
- ``builtin``: ``gaitnet.Model.builtin()``, the built-in humanoid;
- ``skeleton_v11``: the GaitNet skeleton ``../shared/anchors/gaitnet/skeleton_v11.xml``
  relative to the repository root, skipped (with a printed reason) when absent.

The cross-check tests record their maximum errors in the session-wide
``xcheck_results`` dict; at the end of the session they are printed (run
pytest with ``-s`` to see them) and, when the environment variable
``GAITNET_XCHECK_OUT`` names a file, written there as JSON.
"""

import json
import os
from pathlib import Path

import pytest

import gaitnet

REPO_ROOT = Path(__file__).resolve().parents[2]
SKELETON_V11 = REPO_ROOT.parent / "shared" / "anchors" / "gaitnet" / "skeleton_v11.xml"

MODEL_NAMES = ["builtin", "skeleton_v11"]


def load_model(name):
    """The gaitnet.Model called `name` (see MODEL_NAMES); skips when its file is absent."""
    if name == "builtin":
        return gaitnet.Model.builtin()
    if name == "skeleton_v11":
        if not SKELETON_V11.exists():
            reason = f"GaitNet skeleton not found at {SKELETON_V11}: skipping the skeleton_v11 checks"
            print(reason)
            pytest.skip(reason)
        return gaitnet.Model.load(str(SKELETON_V11))
    raise ValueError(f"unknown model {name!r}")


@pytest.fixture(scope="session", params=MODEL_NAMES)
def named_model(request):
    """(name, gaitnet.Model) for each model under test."""
    return request.param, load_model(request.param)


@pytest.fixture(scope="session")
def policy_on_env_states():
    """Factory ``make(env, torch_seed, reset_seed, steps) -> (policy, states)``: a
    3 x 512 policy (``gaitnet_train.networks.Policy``, weights from ``torch_seed``)
    for the VecEnv ``env`` and the observations of a reset with ``reset_seed``
    followed by ``steps`` zero-action steps, which its normaliser has seen."""
    import numpy as np
    import torch

    from gaitnet_train.networks import Policy

    def make(env, torch_seed, reset_seed, steps):
        torch.manual_seed(torch_seed)
        policy = Policy(env.obs_dim, env.action_dim)
        obs, _ = env.reset(reset_seed)
        rows = [obs.copy()]
        for _ in range(steps):
            obs, *_ = env.step(np.zeros((env.num_envs, env.action_dim), np.float32))
            rows.append(obs.copy())
        states = np.concatenate(rows)
        policy.normalizer.update(states)
        return policy, states

    return make


@pytest.fixture(scope="session")
def builtin_model():
    return gaitnet.Model.builtin()


@pytest.fixture(scope="session")
def xcheck_results():
    """{model name: {quantity: max relative error}}, reported at session end."""
    results = {}
    yield results
    if not results:
        return
    print("\n\ngaitnet vs Pinocchio: max elementwise error |ours - pin| / max(1, |pin|)")
    for model, quantities in sorted(results.items()):
        for quantity, err in sorted(quantities.items()):
            print(f"  {model:14s} {quantity:22s} {err:.3e}")
    out = os.environ.get("GAITNET_XCHECK_OUT")
    if out:
        Path(out).write_text(json.dumps(results, indent=2, sort_keys=True) + "\n")
        print(f"  (written to {out})")
