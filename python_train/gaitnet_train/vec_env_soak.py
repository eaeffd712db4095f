"""The Python module under load: ``gaitnet.VecEnv`` stepped for many
environment steps with random actions, every episode auto-reset over
conditions drawn from the base network's domain (body proportions and gait
goals), with resident memory sampled along the way.

    python -m gaitnet_train.vec_env_soak --out runs/vec_env_soak.json \\
        [--torque-steps 1000000] [--muscle-steps 100000] [--threads 2]

Memory growth is measured from the sample after a tenth of the steps (the
allocator's pools and the ONNX and rayon thread pools have settled) to the
end. The JSON holds, per actuation mode: environment steps, episodes ended
(terminated, truncated), non-finite observations or rewards seen, wall time,
memory samples and growth.
"""
import argparse
import json
import math
import time
from pathlib import Path

import numpy as np

import gaitnet

#: Fraction of the run after which memory is taken as settled.
SETTLED_FRACTION = 0.1
#: Memory samples per run.
MEMORY_SAMPLES = 20


def resident_mb():
    """This process's resident memory, MB (Linux ``/proc/self/status``)."""
    for line in Path("/proc/self/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024.0
    raise RuntimeError("/proc/self/status has no VmRSS line")


def config(actuation, threads, horizon=10.0):
    """The training-like VecEnv configuration of one mode, body and gait domain."""
    return {"actuation": actuation, "horizon": horizon, "pose_optimization": False, "threads": threads, "domain": {"body": True}}


def soak(actuation, env_steps, num_envs=16, threads=2, seed=1):
    """Steps a VecEnv of ``num_envs`` for ``env_steps`` environment steps; returns the measurements."""
    env = gaitnet.VecEnv(num_envs, config(actuation, threads))
    rng = np.random.default_rng(seed)
    env.reset(seed)
    steps = math.ceil(env_steps / num_envs)
    every = max(1, steps // MEMORY_SAMPLES)
    settled_step = int(SETTLED_FRACTION * steps)
    terminated = truncated = non_finite = 0
    memory = []
    t0 = time.perf_counter()
    for k in range(steps):
        actions = (0.5 * rng.standard_normal((num_envs, env.action_dim))).astype(np.float32)
        obs, reward, term, trunc, _ = env.step(actions)
        terminated += int(term.sum())
        truncated += int(trunc.sum())
        non_finite += int(not (np.isfinite(obs).all() and np.isfinite(reward).all()))
        if k % every == 0 or k == settled_step:
            memory.append(((k + 1) * num_envs, resident_mb()))
    wall = time.perf_counter() - t0
    memory.append((steps * num_envs, resident_mb()))
    settled = next(mb for s, mb in memory if s >= (settled_step + 1) * num_envs)
    return {
        "actuation": actuation,
        "env_steps": steps * num_envs,
        "num_envs": num_envs,
        "threads": threads,
        "episodes_terminated": terminated,
        "episodes_truncated": truncated,
        "non_finite_steps": non_finite,
        "wall_s": wall,
        "env_steps_per_s": steps * num_envs / wall,
        "resident_mb_settled": settled,
        "resident_mb_end": memory[-1][1],
        "growth_percent": 100.0 * (memory[-1][1] - settled) / settled,
        "memory_env_steps_mb": memory,
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", required=True, type=Path)
    ap.add_argument("--torque-steps", type=int, default=1_000_000)
    ap.add_argument("--muscle-steps", type=int, default=100_000)
    ap.add_argument("--threads", type=int, default=2)
    a = ap.parse_args()
    results = [soak("torques", a.torque_steps, threads=a.threads), soak("muscles", a.muscle_steps, threads=a.threads)]
    for r in results:
        print(f"{r['actuation']}: {r['env_steps']} env steps in {r['wall_s']:.0f} s, {r['episodes_terminated']} terminated, "
              f"{r['episodes_truncated']} truncated, {r['non_finite_steps']} non-finite, memory {r['resident_mb_settled']:.1f} -> "
              f"{r['resident_mb_end']:.1f} MB ({r['growth_percent']:+.2f} %)")
    a.out.parent.mkdir(parents=True, exist_ok=True)
    a.out.write_text(json.dumps(results, indent=1) + "\n")


if __name__ == "__main__":
    main()
