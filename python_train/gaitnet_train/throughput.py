"""Measures VecEnv throughput (control steps per second, all environments
together) in torque mode and in muscle mode (with the exact QP, and with the
network coordinator running the shipped muscle network): the environment
alone (zero actions, falls and auto-resets included) and with a 3 x 512
policy sampled in the loop, as in training. Release build of the extension
required.

    gaitnet-throughput [--envs 16] [--seconds 20] [--threads 2] [--json out.json]
"""
import argparse
import json
import os
import time
from pathlib import Path

import numpy as np
import torch

import gaitnet
from gaitnet_train.networks import Policy


SHIPPED_MUSCLE_NETWORK = Path(__file__).resolve().parents[2] / "assets" / "policies" / "gaitnet" / "base.muscle.onnx"


def measure(actuation, envs, seconds, threads, with_policy, muscle_network=None):
    config = {"actuation": actuation, "pose_optimization": False, "threads": threads}
    if muscle_network is not None:
        config["muscle_network"] = str(muscle_network)
    env = gaitnet.VecEnv(envs, config)
    obs, _ = env.reset(0)
    policy = Policy(env.obs_dim, env.action_dim) if with_policy else None
    zero = np.zeros((envs, env.action_dim), np.float32)
    steps, t0 = 0, time.perf_counter()
    while time.perf_counter() - t0 < seconds:
        if policy is None:
            action = zero
        else:
            with torch.no_grad():
                action = policy.distribution(torch.from_numpy(obs.copy())).sample().numpy()
        obs, *_ = env.step(action)
        steps += envs
    return steps / (time.perf_counter() - t0)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--envs", type=int, default=16)
    ap.add_argument("--seconds", type=float, default=20.0)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--json")
    a = ap.parse_args()
    torch.set_num_threads(1)
    out = {"envs": a.envs, "threads": a.threads, "load_average_before": os.getloadavg()[0]}
    for actuation, network in (("torques", None), ("muscles", None), ("muscles", SHIPPED_MUSCLE_NETWORK)):
        for with_policy in (False, True):
            key = f"{actuation}{'_network' if network else ''}{'_with_policy' if with_policy else ''}"
            out[key] = measure(actuation, a.envs, a.seconds, a.threads, with_policy, network)
            print(f"{key:32s} {out[key]:9.0f} control steps/s")
    out["load_average_after"] = os.getloadavg()[0]
    print(f"1-min load average: {out['load_average_before']:.2f} before, {out['load_average_after']:.2f} after")
    if a.json:
        Path(a.json).write_text(json.dumps(out, indent=2) + "\n")


if __name__ == "__main__":
    main()
