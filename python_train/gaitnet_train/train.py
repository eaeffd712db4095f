"""A training run: PPO on ``gaitnet.VecEnv`` from an experiment config file,
resumable after a kill, logged to CSV and TensorBoard, exported to ONNX.

    python -m gaitnet_train.train --config configs/torque_pi0.json --out runs/torque_pi0 [--resume]
        [--ray-address auto --ray-workers 4] [--minutes 20] [--export-only [--checkpoint checkpoint.pt]] [--quantize int8]

Run folder: ``config.json`` (the config used), ``progress.csv``,
``tensorboard/``, ``checkpoint.pt`` (the last finished rollout segment,
written atomically; ``--resume`` continues from it bit for bit), ``best.pt``
(the longest mean simulated time between failures, then the highest mean
return), and on
export ``onnx/<name>.onnx`` with ``onnx/csn.json``, the manifest that
``gaitnet simulate --policy`` plays (frozen networks of a cascade included);
``--quantize int8`` writes the policy with int8 weights (``quantize``).

Experiment config (JSON): ``seed``, ``num_envs``, ``steps_per_env`` (control
steps per environment and iteration), ``segment_iterations`` (iterations
per rollout segment: environments are reset at a segment's start and
episodes continue across its iterations; checkpoints at segment ends),
``iterations``, ``env`` (the
``VecEnv`` config), ``ppo`` (``ppo.PPOConfig`` fields), ``policy``
(``widths``, ``log_std``, ``zero_output``: start with a zero output layer,
so that a cascade child's first action is its parents' alone), ``torch_threads``, ``muscle_net`` (``null`` or
``every_qp``, ``epochs``, ``lr``, ``capacity``, ``mirror``: also fit the
mirror image of every recorded problem, default false), ``network`` (``name``,
``children`` and ``muscles`` for the manifest), ``init_from`` (``null`` or
the path of another run's checkpoint, relative to the working directory: a
fresh run starts from its policy, observation statistics and value network,
and its muscle network where both runs have one, e.g. a muscle-mode run
from the torque-mode policy; the optimisers start anew; ignored on
``--resume``), ``init_muscle_from`` (``null`` or a checkpoint with a
muscle network, e.g. of ``muscle_dagger``: the muscle network starts from
it instead), ``value_warmup_iterations`` (the first
iterations of the run update only the value network, e.g. after
``init_from`` where the reward scale changes: muscle mode adds the energy
term).

``muscle_net.coordinator`` (``"qp"``, default, or ``"network"``) says who
coordinates the muscles in the rollouts: the exact QP, or the muscle network
being trained, as the policy will run with it (the original trains its
policy with the muscle network in the loop). With ``"network"`` the
environments solve the exact QP only for the recorded problems, as their
labels (DAgger: the states the network leads to, labelled by the QP); after
each fit the network is exported to ``coordinator.muscle.onnx`` and installed
in the environments (a cascade child's after the frozen networks', composed
with them by the confidences, as the runtime does). The muscle network's buffer is kept in
``muscle_buffer.npz`` beside the checkpoint (large, not committed):
``--resume`` is bit for bit with it, and without it the buffer starts empty.

With ``muscle_net`` the export also writes ``onnx/<name>.muscle.onnx``, the
muscle regression network, listed as the network's ``muscle`` in the
manifest when every frozen network of the cascade has one too (what
``gaitnet simulate --coordinator network`` needs).
"""
import argparse
import copy
import json
import math
import resource
import sys
import time
from pathlib import Path

import numpy as np
import torch
from tqdm import tqdm

import gaitnet

from . import checkpoint, export
from . import quantize as quantization
from .logs import RunLog
from .muscle_net import CoordinationMirror, MuscleTrainer
from .networks import Policy, Value
from .ppo import PPO, PPOConfig, gae
from .rollout import REWARD_TERMS, LocalSampler, RaySampler

DEFAULTS = {
    "seed": 0,
    "num_envs": 16,
    "steps_per_env": 128,
    "segment_iterations": 1,
    "iterations": 100,
    "env": {},
    "ppo": {},
    "policy": {"widths": [512, 512, 512], "log_std": 0.0},
    "torch_threads": 1,
    "muscle_net": None,
    "network": {"name": "base", "children": [], "muscles": []},
    "init_muscle_from": None,
    "init_from": None,
    "value_warmup_iterations": 0,
}

COLUMNS = ["iteration", "samples", "wall_s", "samples_per_s", "env_steps_per_s", "episodes", "episode_return_mean", "episode_length_mean",
           "reward_mean", *[f"{k}_mean" for k in REWARD_TERMS], "terminations_fall", "terminations_tilt", "terminations_instability",
           "terminations_horizon", "sim_seconds_per_failure", "core_hours", "lr",
           "alpha_mean", "policy_loss", "value_loss", "entropy", "approx_kl", "kl_coef", "loss_before", "loss_after", "action_std",
           "muscle_loss", "muscle_activation_error_mean", "muscle_activation_error_max", "muscle_torque_residual_rms_net", "muscle_torque_residual_rms_qp"]


def load_config(path):
    """The experiment config of ``path`` with defaults filled in; unknown keys are an error."""
    return load_config_dict(json.loads(Path(path).read_text()), str(path))


def load_config_dict(cfg, source="experiment config"):
    """``cfg`` with defaults filled in; unknown keys are an error naming ``source``."""
    unknown = set(cfg) - set(DEFAULTS)
    if unknown:
        raise ValueError(f"{source}: unknown keys {sorted(unknown)} (known: {sorted(DEFAULTS)})")
    out = copy.deepcopy(DEFAULTS)
    out.update(copy.deepcopy(cfg))
    return out


class Trainer:
    """The state of a run: networks, optimiser, muscle network, counters."""

    def __init__(self, config, out, ray_address=None, ray_workers=1, ray_num_cpus=None):
        self.cfg, self.out = config, Path(out)
        torch.set_num_threads(config["torch_threads"])
        env_cfg = dict(config["env"])
        m = config["muscle_net"]
        self.muscle = None
        if m:
            env_cfg["record_coordination"] = m["every_qp"]
            probe = gaitnet.VecEnv(1, dict(env_cfg, threads=1))
            # A cascade child's muscle network adds to the frozen networks' (paper §5).
            residual = bool(env_cfg.get("cascade"))
            self.muscle = MuscleTrainer(probe.coordination_pattern, probe.n_actuated, len(probe.muscle_names), lr=m.get("lr", 1e-4), capacity=m.get("capacity", 20000),
                                        mirror=CoordinationMirror.of(probe) if m.get("mirror", False) else None, residual=residual)
            if m.get("coordinator", "qp") not in ("qp", "network"):
                raise ValueError(f"config field `muscle_net.coordinator`: expected \"qp\" or \"network\", got {m['coordinator']!r}")
        self.network_coordinator = bool(m) and m.get("coordinator", "qp") == "network"
        if self.network_coordinator:
            env_cfg["muscle_network"] = str(export.export_muscle_net(self.muscle.net, self.out / "coordinator.muscle.onnx"))
        if ray_address:
            self.sampler = RaySampler(ray_address, ray_workers, config["num_envs"], env_cfg, num_cpus=ray_num_cpus)
        else:
            self.sampler = LocalSampler(config["num_envs"], env_cfg)
        obs_dim, action_dim = self.sampler.spaces()
        torch.manual_seed(config["seed"])
        pc = config["policy"]
        self.policy_args = (obs_dim, action_dim, tuple(pc["widths"]), pc["log_std"])
        self.value_args = (obs_dim, tuple(pc["widths"]))
        self.policy, self.value = Policy(*self.policy_args), Value(*self.value_args)
        if pc.get("zero_output", False):
            # A cascade child that starts as "no correction": its action adds nothing to its parents' until it learns one.
            out_layer = self.policy.mean[-1]
            torch.nn.init.zeros_(out_layer.weight)
            torch.nn.init.zeros_(out_layer.bias)
        if ray_address:
            self.sampler.start(self.policy_args, self.value_args)
        self.ppo = PPO(self.policy, self.value, PPOConfig.from_dict(config["ppo"]))
        self.iteration, self.samples, self.wall, self.core_seconds = 0, 0, 0.0, 0.0
        self.best = (-math.inf, -math.inf)

    # --- checkpoints -------------------------------------------------------
    def state(self):
        return {
            "config": self.cfg, "iteration": self.iteration, "samples": self.samples, "wall": self.wall, "core_seconds": self.core_seconds, "best": self.best,
            "policy": self.policy.state_dict(), "value": self.value.state_dict(), "ppo": self.ppo.state_dict(),
            "muscle": self.muscle.state_dict() if self.muscle is not None else None,
        }

    def load_state(self, s):
        self.iteration, self.samples, self.wall, self.best = s["iteration"], s["samples"], s["wall"], tuple(s["best"])
        self.core_seconds = s.get("core_seconds", 0.0)
        self.policy.load_state_dict(s["policy"])
        self.value.load_state_dict(s["value"])
        self.ppo.load_state_dict(s["ppo"])
        if self.muscle is not None and s["muscle"]:
            self.muscle.load_state_dict(s["muscle"])
            buffer = self.out / "muscle_buffer.npz"
            if buffer.exists():
                with np.load(buffer) as f:
                    self.muscle.buffer = {k: f[k] for k in f.files}
            else:
                print(f"{buffer} is missing: the muscle network's buffer starts empty (the run does not continue bit for bit)")
        self.refresh_coordinator()

    def init_from(self, path):
        """The policy (with its observation statistics and log std), the
        value network and, where both runs have one, the muscle network of
        the checkpoint at ``path`` (``None``: none), then the muscle network
        of ``init_muscle_from``; shapes must match."""
        s = checkpoint.load(path) if path else {}
        nets = [("policy", self.policy), ("value", self.value)] if path else []
        if self.muscle is not None and s.get("muscle"):
            nets.append(("muscle network", self.muscle.net))
        for name, net in nets:
            try:
                net.load_state_dict(s["muscle"]["net"] if name == "muscle network" else s[name])
            except RuntimeError as e:
                raise ValueError(f"init_from {path}: its {name} does not fit this run's ({e})") from None
        muscle_path = self.cfg["init_muscle_from"]
        if muscle_path:
            m = checkpoint.load(muscle_path).get("muscle")
            if self.muscle is None or not m:
                raise ValueError(f"init_muscle_from {muscle_path}: needs a run with muscle_net and a checkpoint with a muscle network")
            try:
                self.muscle.net.load_state_dict(m["net"])
            except RuntimeError as e:
                raise ValueError(f"init_muscle_from {muscle_path}: its muscle network does not fit this run's ({e})") from None
        self.refresh_coordinator()

    def refresh_coordinator(self):
        """With the network coordinator: the current muscle network exported and installed in the environments."""
        if self.network_coordinator:
            self.sampler.set_muscle_network(export.export_muscle_net(self.muscle.net, self.out / "coordinator.muscle.onnx"))

    def save(self):
        if self.muscle is not None and len(self.muscle):
            buffer = self.out / "muscle_buffer.npz"
            tmp = buffer.with_name("muscle_buffer.tmp.npz")
            np.savez(tmp, **self.muscle.buffer)
            tmp.replace(buffer)
        checkpoint.save_atomic(self.state(), self.out / "checkpoint.pt")

    # --- one iteration -----------------------------------------------------
    def step(self):
        """Rollouts, the PPO update, the observation statistics, the muscle
        network; returns the iteration's log row."""
        cfg, ppo_cfg = self.cfg, self.ppo.cfg
        t0 = time.perf_counter()
        cpu0 = process_cpu_seconds()
        rollouts = self.sampler.sample(self.policy, self.value, cfg["steps_per_env"], ppo_cfg.gamma, cfg["seed"], self.iteration, cfg["segment_iterations"])
        t_env = max(r["env_seconds"] for r in rollouts)
        batch = {k: [] for k in ("obs", "actions", "logp", "adv", "returns")}
        for r in rollouts:
            adv, ret = gae(r["rewards"], r["values"], r["dones"], r["last_value"], ppo_cfg.gamma, ppo_cfg.lam)
            for k, v in (("obs", r["obs"]), ("actions", r["actions"]), ("logp", r["logp"]), ("adv", adv), ("returns", ret)):
                batch[k].append(v.reshape(-1, *v.shape[2:]))
        batch = {k: np.concatenate(v).astype(np.float32) for k, v in batch.items()}
        rng = np.random.default_rng([cfg["seed"], self.iteration, 1])
        stats = self.ppo.update(batch, rng, value_only=self.iteration < cfg["value_warmup_iterations"])
        # Statistics change only after the update: the rollout's log-probabilities stay valid for it.
        self.policy.normalizer.update(batch["obs"])
        n = batch["obs"].shape[0]
        row = {"iteration": self.iteration + 1, **stats, "action_std": float(self.policy.log_std.detach().exp().mean())}
        returns = [x for r in rollouts for x in r["episode_returns"]]
        lengths = [x for r in rollouts for x in r["episode_lengths"]]
        row["episodes"] = len(lengths)
        row["episode_return_mean"] = float(np.mean(returns)) if returns else float("nan")
        row["episode_length_mean"] = float(np.mean(lengths)) if lengths else float(cfg["steps_per_env"])
        row["reward_mean"] = float(batch_reward_mean(rollouts))
        for k in REWARD_TERMS:
            row[f"{k}_mean"] = float(np.mean([r["terms"][k] for r in rollouts]))
        for why in ("fall", "tilt", "instability", "horizon"):
            row[f"terminations_{why}"] = sum(r["terminations"].get(why, 0) for r in rollouts)
        failures = row["terminations_fall"] + row["terminations_tilt"] + row["terminations_instability"]
        # Mean simulated time between failures (at least the rollout's time when none failed).
        row["sim_seconds_per_failure"] = n / cfg["env"].get("control_hz", 30.0) / max(failures, 1)
        alphas = [r["alpha"] for r in rollouts if r["alpha"] is not None]
        row["alpha_mean"] = float(np.mean(alphas)) if alphas else ""
        if self.muscle is not None:
            samples = [r["coordination"] for r in rollouts if r["coordination"] is not None]
            if samples:
                merged = {k: np.concatenate([s[k] for s in samples]) for k in samples[0]}
                # Held out before training on them: accuracy on problems the network has not seen.
                if self.muscle.fits:
                    row.update({f"muscle_{k}": v for k, v in self.muscle.accuracy(merged).items()})
                self.muscle.add(merged)
                row["muscle_loss"] = self.muscle.fit(cfg["muscle_net"].get("epochs", 2), rng)
                self.refresh_coordinator()
        self.iteration += 1
        self.samples += n
        dt = time.perf_counter() - t0
        self.wall += dt
        self.core_seconds += process_cpu_seconds() - cpu0
        row.update(samples=self.samples, wall_s=round(self.wall, 2), samples_per_s=n / dt, env_steps_per_s=n / t_env, core_hours=self.core_seconds / 3600)
        score = (row["sim_seconds_per_failure"], row["episode_return_mean"] if returns else -math.inf)
        if score > self.best:
            self.best = score
            checkpoint.save_atomic(self.state(), self.out / "best.pt")
        return row

    # --- export ------------------------------------------------------------
    def export(self, which="best.pt", quantize=None):
        """ONNX of the policy in ``which`` (float32, or with ``quantize``
        weights, see ``export.export_policy``) and the manifest: the frozen
        networks of the env's cascade (copied) followed by this network."""
        state = checkpoint.load(self.out / which)
        policy = Policy(*self.policy_args)
        policy.load_state_dict(state["policy"])
        onnx_dir = self.out / "onnx"
        onnx_dir.mkdir(parents=True, exist_ok=True)
        net = self.cfg["network"]
        cascade = self.cfg["env"].get("cascade")
        networks = export.gather_networks([cascade["manifest"]], onnx_dir) if cascade else []
        export.export_policy(policy, onnx_dir / f"{net['name']}.onnx", quantize)
        entry = {"name": net["name"], "policy": f"{net['name']}.onnx", "children": list(net.get("children", [])), "muscles": list(self.cfg["env"].get("domain", {}).get("muscles", []))}
        if self.muscle is not None and state["muscle"]:
            # The muscle network of the same checkpoint as the policy.
            muscle = copy.deepcopy(self.muscle.net)
            muscle.load_state_dict(state["muscle"]["net"])
            export.export_muscle_net(muscle, onnx_dir / f"{net['name']}.muscle.onnx")
            if all("muscle" in n for n in networks):
                entry["muscle"] = f"{net['name']}.muscle.onnx"
            else:
                print(f"{net['name']}.muscle.onnx written but not listed: the frozen networks have no muscle networks")
        networks.append(entry)
        export.write_manifest(onnx_dir / "csn.json", networks)
        return onnx_dir / "csn.json"


def process_cpu_seconds():
    """CPU time of this process and its threads (the environments' Rust workers included), s."""
    u = resource.getrusage(resource.RUSAGE_SELF)
    return u.ru_utime + u.ru_stime


def batch_reward_mean(rollouts):
    return np.mean([r["rewards"].mean() for r in rollouts])


def run(config, out, resume=False, minutes=None, ray_address=None, ray_workers=1, ray_num_cpus=None, progress=True):
    """Trains until ``config["iterations"]`` or ``minutes`` of wall time; returns the trainer."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    trainer = Trainer(config, out, ray_address, ray_workers, ray_num_cpus)
    resume_iteration = None
    if resume and (out / "checkpoint.pt").exists():
        trainer.load_state(checkpoint.load(out / "checkpoint.pt"))
        resume_iteration = trainer.iteration
    elif config["init_from"] or config["init_muscle_from"]:
        trainer.init_from(config["init_from"])
    (out / "config.json").write_text(json.dumps(config, indent=2) + "\n")
    log = RunLog(out, COLUMNS, resume_iteration)
    deadline = time.monotonic() + 60 * minutes if minutes else math.inf
    bar = tqdm(total=config["iterations"], initial=trainer.iteration, disable=not progress, unit="it", dynamic_ncols=True)
    segment = config["segment_iterations"]
    if trainer.iteration % segment:
        raise ValueError(f"{out / 'checkpoint.pt'}: iteration {trainer.iteration} is not at a segment boundary (segment_iterations = {segment})")
    # The deadline is checked at segment boundaries only: a stop loses no finished iteration.
    while trainer.iteration < config["iterations"] and (trainer.iteration % segment or time.monotonic() < deadline):
        row = trainer.step()
        log.write(row)
        if trainer.iteration % segment == 0:
            trainer.save()
        bar.update(1)
        bar.set_postfix(len=f"{row['episode_length_mean']:.1f}", ret=f"{row['episode_return_mean']:.2f}", sps=f"{row['samples_per_s']:.0f}")
    bar.close()
    log.close()
    return trainer


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--config", required=True, help="experiment config (JSON)")
    ap.add_argument("--out", required=True, help="run folder")
    ap.add_argument("--resume", action="store_true", help="continue from the run folder's checkpoint.pt")
    ap.add_argument("--minutes", type=float, help="stop after this much wall time (the iteration in progress finishes)")
    ap.add_argument("--ray-address", help="Ray cluster address (auto, host:port) or 'local'; rollouts run in Ray actors")
    ap.add_argument("--ray-workers", type=int, default=1, help="rollout workers (Ray actors), each with a VecEnv of num_envs")
    ap.add_argument("--ray-num-cpus", type=int, help="CPUs of a 'local' Ray instance")
    ap.add_argument("--export-only", action="store_true", help="export a checkpoint of an existing run (--checkpoint) and stop")
    ap.add_argument("--checkpoint", default="best.pt", help="with --export-only: which checkpoint of the run folder (best.pt, checkpoint.pt)")
    ap.add_argument("--no-export", action="store_true", help="do not export at the end")
    ap.add_argument("--quantize", choices=quantization.SCHEMES, help="export the policy with weights in this format (dynamic quantisation; the muscle network stays float32)")
    a = ap.parse_args(argv)
    config = load_config(a.config)
    if a.export_only:
        # Exporting needs no rollouts: leave a live run's coordinator file alone.
        if config["muscle_net"]:
            config["muscle_net"] = dict(config["muscle_net"], coordinator="qp")
        trainer = Trainer(config, a.out)
        print(f"wrote {trainer.export(a.checkpoint, quantize=a.quantize)}")
        return 0
    trainer = run(config, a.out, a.resume, a.minutes, a.ray_address, a.ray_workers, a.ray_num_cpus)
    if not a.no_export and (Path(a.out) / "best.pt").exists():
        print(f"wrote {trainer.export(quantize=a.quantize)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
