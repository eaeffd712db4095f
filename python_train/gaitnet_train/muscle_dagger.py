"""The muscle regression network trained on the states it leads to itself
(DAgger, Ross, Gordon & Bagnell 2011, AISTATS): a network fitted only to the
exact QP's own rollouts meets, in closed loop, states the QP never visits and
falls within a second or two. Each *round*:

1. exports the current muscle network to ONNX and rolls the frozen policy
   (``policy_checkpoint``, a muscle-mode run's checkpoint) out with the
   **network coordinator** driving the muscles (``VecEnv`` config
   ``muscle_network``), while every ``every_qp``-th coordination problem is
   also solved by the exact QP: its label;
2. measures the closed loop on the way (failures, simulated seconds per
   failure) and the network's accuracy on the new, unseen problems;
3. adds the problems to an aggregated dataset of at most ``dataset``
   problems (the oldest dropped) and takes ``fit.steps`` minibatch Adam
   steps on it (loss of ``muscle_net.MuscleTrainer``).

The network starts from the policy checkpoint's muscle network, or from
that of ``init_muscle_from`` (optional: another run's checkpoint, e.g. a
DAgger run's, which holds no policy). A cascade child's run (its ``env`` has
a ``cascade``) refits the child's network on top of the frozen networks'
(``muscle_net.MuscleTrainer`` with ``residual``): the rollouts compose them
all, as the runtime does, and each problem keeps the frozen networks'
summed logits and the child's confidence. Config (JSON; every key required
but ``fit`` entries, ``init_muscle_from`` and ``network``):
``seed``, ``policy_checkpoint``, ``num_envs``, ``steps_per_env`` (control
steps per round), ``every_qp``, ``action_noise`` (the policy's action noise
as a fraction of its std; 0: the mean action, as ``gaitnet simulate``),
``env`` (the ``VecEnv`` config of the policy's run), ``rounds``,
``dataset``, ``fit`` (``steps``, ``minibatch``, ``lr``, ``mirror``: also
fit the mirror image of every problem, ``muscle_net.CoordinationMirror``;
default false; not for a cascade child, whose frozen networks' outputs on
the mirrors are not recorded), ``torch_threads``, ``checkpoint_rounds``,
``network`` (the network's name in its manifest; default ``base``). With ``mirror`` the
log's ``mirrored_activation_error_mean`` is the network's error on the
mirrors of the round's new problems (beside ``activation_error_mean`` on
the problems themselves: the gap is the network's left/right asymmetry).

Outputs in the run folder: ``progress.csv`` (one row per round),
``checkpoint.pt`` (network, optimiser, counters; atomic, every
``checkpoint_rounds`` rounds), ``dataset.npz`` (the aggregated problems at
the same moment; large, not committed) and ``<network>.muscle.onnx`` (the
network after the last round). ``--resume`` continues bit for bit when
``dataset.npz`` is there; without it the dataset starts empty again (said on
the console). A round depends only on the network and the round's seeds."""
import argparse
import json
import resource
import sys
import time
from pathlib import Path

import numpy as np
import torch

import gaitnet

from . import checkpoint, export
from .logs import RunLog
from .muscle_net import FIELDS, CoordinationMirror, MuscleTrainer
from .networks import Policy
from .rollout import iteration_seed

COLUMNS = ["iteration", "samples", "problems", "dataset", "episodes", "failures", "sim_seconds_per_failure", "episode_length_mean",
           "activation_error_mean", "activation_error_max", "torque_residual_rms_net", "torque_residual_rms_qp", "mirrored_activation_error_mean", "loss",
           "wall_s", "env_s", "fit_s", "core_hours"]


class Dataset:
    """The aggregated coordination problems: at most ``capacity``, the oldest dropped."""

    def __init__(self, capacity, fields=FIELDS):
        self.capacity, self.fields, self.data = capacity, fields, None

    def add(self, samples):
        new = {k: np.asarray(samples[k], np.float32) for k in self.fields}
        self.data = new if self.data is None else {k: np.concatenate([self.data[k], new[k]])[-self.capacity:] for k in self.fields}

    def __len__(self):
        return 0 if self.data is None else self.data["activations"].shape[0]

    def save(self, path):
        tmp = path.with_name(path.stem + ".tmp.npz")
        np.savez(tmp, **self.data)
        tmp.replace(path)

    def load(self, path):
        with np.load(path) as f:
            self.data = {k: f[k] for k in self.fields}


def rollout(env, policy, steps, noise, seed):
    """``steps`` control steps of every environment from a seeded reset; the
    recorded problems and the closed loop's statistics."""
    gen = torch.Generator().manual_seed(seed)
    obs, _ = env.reset(seed)
    lengths, failures = [], 0
    with torch.no_grad():
        for _ in range(steps):
            dist = policy.distribution(torch.from_numpy(obs.copy()))
            action = dist.mean + noise * dist.stddev * torch.randn(dist.mean.shape, generator=gen)
            obs, _, terminated, _, info = env.step(action.numpy())
            failures += int(terminated.sum())
            lengths += info["episode_length"][info["_final_obs"]].tolist()
    return env.coordination_samples(), {"failures": failures, "episodes": len(lengths), "lengths": lengths}


class DaggerRun:
    """The muscle network, its optimiser and dataset, and the frozen policy."""

    def __init__(self, config, out):
        self.cfg, self.out = config, Path(out)
        torch.set_num_threads(config["torch_threads"])
        source = checkpoint.load(config["policy_checkpoint"])
        if not source.get("muscle"):
            raise ValueError(f"{config['policy_checkpoint']}: the checkpoint has no muscle network (field `muscle`)")
        self.env_cfg = dict(config["env"], record_coordination=config["every_qp"])
        probe = gaitnet.VecEnv(1, dict(self.env_cfg, threads=1))
        pc = source["config"]["policy"]
        self.policy = Policy(probe.obs_dim, probe.action_dim, tuple(pc["widths"]), pc["log_std"])
        try:
            self.policy.load_state_dict(source["policy"])
        except RuntimeError as e:
            raise ValueError(f"{config['policy_checkpoint']}: its policy does not fit the config's env ({e})") from None
        fit = config["fit"]
        self.muscle = MuscleTrainer(probe.coordination_pattern, probe.n_actuated, len(probe.muscle_names), lr=fit.get("lr", 1e-4),
                                    capacity=0, minibatch=fit.get("minibatch", 512),
                                    mirror=CoordinationMirror.of(probe) if fit.get("mirror", False) else None,
                                    residual=bool(config["env"].get("cascade")))
        # The network to start from: the policy checkpoint's, or `init_muscle_from`'s (a DAgger run's).
        init = checkpoint.load(config["init_muscle_from"]) if config.get("init_muscle_from") else source
        self.muscle.load_state_dict(init["muscle"])
        for group in self.muscle.optimizer.param_groups:
            group["lr"] = fit.get("lr", 1e-4)
        self.dataset = Dataset(config["dataset"], self.muscle.fields)
        self.round, self.samples, self.problems, self.wall, self.core_seconds = 0, 0, 0, 0.0, 0.0

    def state(self):
        return {"config": self.cfg, "round": self.round, "samples": self.samples, "problems": self.problems, "wall": self.wall,
                "core_seconds": self.core_seconds, "muscle": self.muscle.state_dict()}

    def save(self):
        self.dataset.save(self.out / "dataset.npz")
        checkpoint.save_atomic(self.state(), self.out / "checkpoint.pt")

    def load(self):
        s = checkpoint.load(self.out / "checkpoint.pt")
        self.round, self.samples, self.problems, self.wall, self.core_seconds = s["round"], s["samples"], s["problems"], s["wall"], s["core_seconds"]
        self.muscle.load_state_dict(s["muscle"])
        data = self.out / "dataset.npz"
        if data.exists():
            self.dataset.load(data)
        else:
            print(f"{data} is missing: the dataset starts empty again (the run does not continue bit for bit)")

    def step(self):
        """One round; its log row."""
        cfg = self.cfg
        t0, cpu0 = time.perf_counter(), cpu_seconds()
        onnx = export.export_muscle_net(self.muscle.net, self.out / "round.muscle.onnx")
        env = gaitnet.VecEnv(cfg["num_envs"], dict(self.env_cfg, muscle_network=str(onnx)))
        seed = iteration_seed(cfg["seed"], self.round, 0)
        t_env = time.perf_counter()
        problems, loop = rollout(env, self.policy, cfg["steps_per_env"], cfg["action_noise"], seed)
        t_env = time.perf_counter() - t_env
        steps = cfg["num_envs"] * cfg["steps_per_env"]
        row = {"iteration": self.round + 1, "episodes": loop["episodes"], "failures": loop["failures"],
               "sim_seconds_per_failure": steps / self.env_cfg.get("control_hz", 30.0) / max(loop["failures"], 1),
               "episode_length_mean": float(np.mean(loop["lengths"])) if loop["lengths"] else float(cfg["steps_per_env"])}
        # Accuracy on problems not yet trained on, then aggregate and fit.
        row.update(self.muscle.accuracy(problems))
        if self.muscle.mirror is not None:
            row["mirrored_activation_error_mean"] = self.muscle.accuracy(self.muscle.mirror(problems))["activation_error_mean"]
        fitted = self.muscle.with_mirrors(problems)
        self.muscle.update_normalizer(fitted)
        self.dataset.add(fitted)
        t_fit = time.perf_counter()
        rng = np.random.default_rng([cfg["seed"], self.round, 1])
        row["loss"] = self.muscle.fit_steps(self.dataset.data, cfg["fit"]["steps"], rng)
        row["fit_s"] = round(time.perf_counter() - t_fit, 2)
        self.round += 1
        self.samples += steps
        self.problems += problems["activations"].shape[0]
        self.wall += time.perf_counter() - t0
        self.core_seconds += cpu_seconds() - cpu0
        row.update(samples=self.samples, problems=self.problems, dataset=len(self.dataset), wall_s=round(self.wall, 2), env_s=round(t_env, 2),
                   core_hours=self.core_seconds / 3600)
        return row


def cpu_seconds():
    u = resource.getrusage(resource.RUSAGE_SELF)
    return u.ru_utime + u.ru_stime


def run(config, out, resume=False, minutes=None):
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    r = DaggerRun(config, out)
    if resume and (out / "checkpoint.pt").exists():
        r.load()
    (out / "config.json").write_text(json.dumps(config, indent=2) + "\n")
    log = RunLog(out, COLUMNS, r.round if resume else None)
    deadline = time.monotonic() + 60 * minutes if minutes else float("inf")
    while r.round < config["rounds"] and time.monotonic() < deadline:
        row = r.step()
        log.write(row)
        print(f"round {row['iteration']}: {row['failures']} failures, {row['sim_seconds_per_failure']:.1f} s per failure, "
              f"act. error {row['activation_error_mean']:.3f}, residual {row['torque_residual_rms_net']:.2f} (QP {row['torque_residual_rms_qp']:.2f}) N·m, "
              f"dataset {row['dataset']}, {row['wall_s']:.0f} s", flush=True)
        if r.round % config["checkpoint_rounds"] == 0:
            r.save()
    if r.round % config["checkpoint_rounds"]:
        r.save()
    export.export_muscle_net(r.muscle.net, out / f"{config.get('network', 'base')}.muscle.onnx")
    log.close()
    return r


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--config", required=True, help="DAgger config (JSON)")
    ap.add_argument("--out", required=True, help="run folder")
    ap.add_argument("--resume", action="store_true", help="continue from the run folder's checkpoint.pt (and dataset.npz)")
    ap.add_argument("--minutes", type=float, help="stop after the round that passes this much wall time")
    a = ap.parse_args(argv)
    run(json.loads(Path(a.config).read_text()), a.out, a.resume, a.minutes)
    return 0


if __name__ == "__main__":
    sys.exit(main())
