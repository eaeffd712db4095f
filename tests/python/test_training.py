"""python_train: PPO reduces its loss, the muscle network fits QP targets,
ONNX export equals torch through the Rust runtime, a cascade child runs on a
frozen parent, checkpoints resume to the same next update (and a truncated
one is a named error), the Ray path
with two local workers, and the mirror of a coordination problem is the
problem of the mirrored state."""
import copy
import csv
import json
from pathlib import Path

import numpy as np
import pytest
import torch

import gaitnet

from gaitnet_train import cascade as cascade_configs
from gaitnet_train import checkpoint, export, train
from gaitnet_train.muscle_net import CoordinationMirror, MuscleTrainer
from gaitnet_train.networks import Policy, Value
from gaitnet_train.ppo import PPO, PPOConfig, gae
from gaitnet_train.rollout import collect

TORQUE = {"actuation": "torques", "horizon": 0.5, "pose_optimization": False, "threads": 2}


def tiny_config(**over):
    cfg = train.load_config_dict({
        "seed": 3, "num_envs": 2, "steps_per_env": 8, "iterations": 2, "env": TORQUE,
        "ppo": {"minibatch": 8, "epochs": 2, "lr": 1e-3}, "policy": {"widths": [32, 32], "log_std": -0.5},
    })
    cfg.update(over)
    return cfg


def test_gae_matches_the_recursion_by_hand():
    r = np.array([[1.0], [2.0], [3.0]], np.float32)
    v = np.array([[0.5], [0.2], [0.1]], np.float32)
    d = np.array([[0.0], [1.0], [0.0]], np.float32)
    adv, ret = gae(r, v, d, np.array([0.4], np.float32), gamma=0.9, lam=0.8)
    a2 = 3 + 0.9 * 0.4 - 0.1
    a1 = 2 - 0.2  # episode ends: no bootstrap
    a0 = 1 + 0.9 * 0.2 - 0.5 + 0.9 * 0.8 * a1
    assert np.allclose(adv[:, 0], [a0, a1, a2]) and np.allclose(ret, adv + v)


def test_ppo_update_reduces_its_loss():
    torch.manual_seed(0)
    env = gaitnet.VecEnv(4, TORQUE)
    policy, value = Policy(env.obs_dim, env.action_dim, (64, 64)), Value(env.obs_dim, (64, 64))
    r = collect(env, policy, value, steps=16, gamma=0.99, seed=1)
    assert r["obs"].shape == (16, 4, env.obs_dim) and np.isfinite(r["rewards"]).all()
    adv, ret = gae(r["rewards"], r["values"], r["dones"], r["last_value"], 0.99, 0.95)
    batch = {"obs": r["obs"].reshape(64, -1), "actions": r["actions"].reshape(64, -1), "logp": r["logp"].reshape(-1), "adv": adv.reshape(-1), "returns": ret.reshape(-1)}
    stats = PPO(policy, value, PPOConfig(lr=1e-3, minibatch=16, epochs=4)).update(batch, np.random.default_rng(0))
    assert stats["loss_after"] < stats["loss_before"], stats


def test_muscle_network_fits_qp_targets():
    env = gaitnet.VecEnv(2, {"actuation": "muscles", "pose_optimization": False, "record_coordination": 1, "threads": 2})
    env.reset(0)
    for _ in range(3):
        env.step(np.zeros((2, env.action_dim), np.float32))
    samples = env.coordination_samples()
    n = samples["activations"].shape[0]
    assert n == 2 * 3 * 8, "every QP of 3 control steps (8 per step) in 2 environments"
    torch.manual_seed(0)
    m = MuscleTrainer(env.coordination_pattern, env.n_actuated, len(env.muscle_names), lr=1e-3, minibatch=16)
    m.add(samples)
    before = m.accuracy(samples)
    # The QP's own residual, from its activations, is what the network is compared with.
    assert before["torque_residual_rms_qp"] < before["torque_residual_rms_net"]
    m.fit(150, np.random.default_rng(0))
    after = m.accuracy(samples)
    assert after["activation_error_mean"] < 0.3 * before["activation_error_mean"], (before, after)
    assert after["torque_residual_rms_net"] < 0.5 * before["torque_residual_rms_net"], (before, after)


def test_the_mirror_of_a_coordination_problem_is_the_mirrored_states_problem():
    """At asymmetric states of the shipped model, ``CoordinationMirror``
    applied to (J^c, F^p, tau_des, the QP's activations) gives the problem
    computed at the mirrored state with the mirrored torque and that
    problem's QP solution (float32 rounding apart); mirroring twice is the identity."""
    model, muscles = gaitnet.load_musculoskeletal()
    env = gaitnet.VecEnv(1, {"actuation": "muscles", "pose_optimization": False})
    mirror = CoordinationMirror.of(env)
    root, rng = muscles.root_dofs, np.random.default_rng(4)
    for seed in range(3):
        q, v = model.random_configuration(seed, 0.3), rng.normal(0.0, 0.5, model.nv)
        tau = rng.normal(0.0, 20.0, model.nv)
        c = muscles.coordination(q, v)
        a, _ = muscles.solve(q, v, tau, warm_start=False)
        qm, vm, tau_m = model.mirror(q, "q"), model.mirror(v, "v"), model.mirror(tau, "v")
        cm = muscles.coordination(qm, vm)
        am, _ = muscles.solve(qm, vm, tau_m, warm_start=False)
        sample = {"jc_packed": c["Jc_packed"][None], "passive": c["Fp"][None], "tau_des": tau[root:][None], "activations": a[None]}
        m = mirror(sample)
        scale = np.abs(cm["Jc_packed"]).max()
        assert np.abs(m["jc_packed"][0] - cm["Jc_packed"]).max() < 1e-6 * scale
        assert np.abs(m["passive"][0] - cm["Fp"]).max() < 1e-5 * max(1.0, np.abs(cm["Fp"]).max())
        assert np.abs(m["tau_des"][0] - tau_m[root:]).max() < 1e-5
        assert np.abs(m["activations"][0] - am).max() < 1e-5
        twice = mirror(m)
        assert all(np.array_equal(twice[k], np.asarray(sample[k], np.float32)) for k in sample)
    augmented = mirror.augment(sample)
    assert augmented["activations"].shape == (2, len(muscles.names))


MUSCLES_SHORT = {"actuation": "muscles", "horizon": 0.5, "pose_optimization": False, "threads": 2}


def base_with_muscle_network(tmp_path, seed):
    """A random muscle-mode base policy and muscle network, exported as the manifest
    ``tmp_path/csn.json``: the env config, a one-environment VecEnv on it and the muscle network."""
    base_env = gaitnet.VecEnv(1, MUSCLES_SHORT)
    torch.manual_seed(seed)
    export.export_policy(Policy(base_env.obs_dim, base_env.action_dim, (32,)), tmp_path / "base.onnx")
    base_muscle = MuscleTrainer(base_env.coordination_pattern, base_env.n_actuated, len(base_env.muscle_names)).net
    export.export_muscle_net(base_muscle, tmp_path / "base.muscle.onnx")
    export.write_manifest(tmp_path / "csn.json", [{"name": "base", "policy": "base.onnx", "muscle": "base.muscle.onnx", "children": [], "muscles": []}])
    return dict(MUSCLES_SHORT), base_env, base_muscle


def test_a_cascade_child_muscle_network_adds_to_the_frozen_ones(tmp_path):
    """Under a cascade with muscle networks, recorded problems carry the child's alpha and the frozen
    networks' summed logits, as the runtime composes them; the child's network fits on top of them."""
    muscle_cfg, base_env, base_muscle = base_with_muscle_network(tmp_path, 4)
    muscles = [f"{s}_{m}" for s in "LR" for m in ("soleus_1", "soleus_2", "soleus_3", "gastrocnemius_medial_1", "gastrocnemius_lateral_1")]
    fixed = {"weakness": {m: 0.2 for m in muscles}}
    cfg = dict(muscle_cfg, domain={"muscles": muscles}, sampling={"fixed": fixed}, record_coordination=4,
               cascade={"manifest": str(tmp_path / "csn.json"), "children": ["base"]})
    env = gaitnet.VecEnv(2, cfg)
    env.reset(0)
    alphas = []
    for _ in range(2):
        *_, info = env.step(np.zeros((2, env.action_dim), np.float32))
        alphas.append(info["alpha"])
    samples = env.coordination_samples()
    assert samples["frozen_logits"].shape == samples["activations"].shape and samples["alpha"].shape == (samples["activations"].shape[0], 1)
    assert set(np.round(samples["alpha"].ravel(), 9)) <= set(np.round(np.concatenate(alphas), 9))
    t = {k: torch.as_tensor(np.asarray(samples[k], np.float32)) for k in ("jc_packed", "passive", "tau_des")}
    with torch.no_grad():
        want = base_muscle.logits(t["jc_packed"], t["passive"], t["tau_des"]).numpy()
    assert np.abs(samples["frozen_logits"] - want).max() < 1e-3 * max(1.0, np.abs(want).max())
    child = MuscleTrainer(env.coordination_pattern, env.n_actuated, len(env.muscle_names), lr=1e-3, minibatch=16, residual=True)
    child.add(samples)
    before = child.accuracy(samples)["activation_error_mean"]
    child.fit(60, np.random.default_rng(0))
    assert child.accuracy(samples)["activation_error_mean"] < before
    with pytest.raises(ValueError, match="frozen networks"):
        MuscleTrainer(env.coordination_pattern, env.n_actuated, len(env.muscle_names), residual=True).add(
            {k: v for k, v in samples.items() if k != "frozen_logits"})


def child_muscle_net(env, bias):
    """A muscle network whose pre-sigmoid output is ``bias`` for every unit, whatever the problem."""
    net = MuscleTrainer(env.coordination_pattern, env.n_actuated, len(env.muscle_names)).net
    with torch.no_grad():
        out = net.net[-1]
        out.weight.zero_()
        out.bias.fill_(bias)
    return net


def test_a_cascade_child_muscle_network_coordinates_with_the_frozen_ones(tmp_path):
    """With `muscle_network` under a cascade the environments compose the frozen networks' logits
    with the child's by the decision's confidences: the child's network moves the body where its
    confidence is 1 (weak domain muscles) and leaves it bit for bit where it is 0 (healthy ones)."""
    muscle_cfg, base_env, _ = base_with_muscle_network(tmp_path, 5)
    for bias in (0.0, 3.0):
        export.export_muscle_net(child_muscle_net(base_env, bias), tmp_path / f"child_{bias}.muscle.onnx")
    muscles = [f"{s}_{m}" for s in "LR" for m in ("soleus_1", "soleus_2", "soleus_3", "gastrocnemius_medial_1", "gastrocnemius_lateral_1")]
    cascade = {"manifest": str(tmp_path / "csn.json"), "children": ["base"]}

    def trajectory(weakness, bias):
        cfg = dict(muscle_cfg, domain={"muscles": muscles}, sampling={"fixed": {"weakness": {m: weakness for m in muscles}}},
                   cascade=cascade, muscle_network=str(tmp_path / f"child_{bias}.muscle.onnx"))
        env = gaitnet.VecEnv(1, cfg)
        env.reset(0)
        states, alphas = [], []
        for _ in range(3):
            obs, _, _, _, info = env.step(np.zeros((1, env.action_dim), np.float32))
            states.append(obs.copy())
            alphas.append(info["alpha"])
        return np.concatenate(states), np.concatenate(alphas)

    healthy = [trajectory(1.0, b) for b in (0.0, 3.0)]
    assert (healthy[0][1] == 0).all() and np.array_equal(healthy[0][0], healthy[1][0])
    weak = [trajectory(0.2, b) for b in (0.0, 3.0)]
    assert (weak[0][1] > 0.9).all() and np.abs(weak[0][0] - weak[1][0]).max() > 1e-3
    export.write_manifest(tmp_path / "bare.json", [{"name": "base", "policy": "base.onnx", "children": [], "muscles": []}])
    with pytest.raises(ValueError, match="lists no muscle networks"):
        gaitnet.VecEnv(1, dict(muscle_cfg, domain={"muscles": muscles}, muscle_network=str(tmp_path / "child_0.0.muscle.onnx"),
                               cascade={"manifest": str(tmp_path / "bare.json"), "children": ["base"]}))


def test_dagger_refits_a_cascade_child_muscle_network_on_top_of_the_frozen_ones(tmp_path):
    """A DAgger round over a cascade child's checkpoint rolls the cascade out with the composed
    networks, keeps each problem's frozen logits and confidence, and writes the child's network."""
    from gaitnet_train import muscle_dagger
    muscle_cfg, base_env, _ = base_with_muscle_network(tmp_path, 6)
    muscles = [f"{s}_{m}" for s in "LR" for m in ("soleus_1", "soleus_2", "soleus_3")]
    env_cfg = dict(muscle_cfg, domain={"muscles": muscles, "weakness": [0.2, 0.3]},
                   cascade={"manifest": str(tmp_path / "csn.json"), "children": ["base"]})
    probe = gaitnet.VecEnv(1, env_cfg)
    child = MuscleTrainer(probe.coordination_pattern, probe.n_actuated, len(probe.muscle_names), residual=True)
    policy = Policy(probe.obs_dim, probe.action_dim, (32,))
    checkpoint.save_atomic({"config": {"policy": {"widths": [32], "log_std": -1.0}}, "policy": policy.state_dict(),
                            "muscle": child.state_dict()}, tmp_path / "child.pt")
    config = {"seed": 1, "policy_checkpoint": str(tmp_path / "child.pt"), "num_envs": 2, "steps_per_env": 4, "every_qp": 2,
              "action_noise": 0.0, "env": env_cfg, "rounds": 2, "dataset": 64, "fit": {"steps": 3, "minibatch": 4},
              "torch_threads": 1, "checkpoint_rounds": 1, "network": "ankle"}
    run = muscle_dagger.run(config, tmp_path / "dagger")
    assert run.round == 2 and (tmp_path / "dagger" / "ankle.muscle.onnx").exists()
    data = run.dataset.data
    assert data["frozen_logits"].shape == data["activations"].shape
    assert ((data["alpha"] >= 0) & (data["alpha"] <= 1)).all() and data["alpha"].max() > 0.5, "the weak soleus hands the child control"
    rows = list(csv.DictReader(open(tmp_path / "dagger" / "progress.csv")))
    assert len(rows) == 2 and all(np.isfinite(float(r["torque_residual_rms_net"])) for r in rows)


def test_export_runs_in_the_rust_runtime_equal_to_torch(tmp_path, policy_on_env_states):
    env = gaitnet.VecEnv(3, TORQUE)
    policy, states = policy_on_env_states(env, 1, 2, 3)
    path = export.export_policy(policy, tmp_path / "base.onnx")
    rust = gaitnet.OnnxPolicy(str(path), env.obs_dim, env.action_dim).forward(states.astype(np.float64))
    with torch.no_grad():
        ours = policy(torch.from_numpy(states)).numpy()
    assert np.abs(rust - ours).max() <= 1e-5
    with pytest.raises(ValueError, match="base.onnx.*input `obs` dims"):
        gaitnet.OnnxPolicy(str(path), env.obs_dim + 1, env.action_dim)


def test_cascade_child_trains_over_a_frozen_parent(tmp_path):
    base_env = gaitnet.VecEnv(1, TORQUE)
    torch.manual_seed(2)
    base = Policy(base_env.obs_dim, base_env.action_dim, (32,))
    export.export_policy(base, tmp_path / "base.onnx")
    export.write_manifest(tmp_path / "csn.json", [{"name": "base", "policy": "base.onnx", "children": [], "muscles": []}])
    # The ankle plantarflexors, every line of them: weakening them all changes the ankle capacity far beyond β.
    heads = ("soleus_1", "soleus_2", "soleus_3", "gastrocnemius_medial_1", "gastrocnemius_medial_2", "gastrocnemius_lateral_1", "gastrocnemius_lateral_2")
    muscles = [f"{s}_{m}" for s in "LR" for m in heads]
    cascade = {"manifest": str(tmp_path / "csn.json"), "children": ["base"]}
    cfg = dict(TORQUE, domain={"muscles": muscles}, cascade=cascade)
    env = gaitnet.VecEnv(2, cfg)
    assert env.action_dim == base_env.action_dim + 1 and env.domain_muscles == muscles
    assert env.obs_dim == base_env.obs_dim + 2 * len(muscles)
    # Algorithm 1: healthy domain muscles leave the child no capacity change to act on (alpha ~ 0);
    # weak ones change the joints' capacity (scaled s_joint, as in the state) far beyond beta, and
    # the child takes over (alpha ~ 1).
    for weakness, check in ((1.0, lambda a: a < 1e-6), (0.2, lambda a: a > 0.99)):
        fixed = {"weakness": {m: weakness for m in muscles}}
        env = gaitnet.VecEnv(2, dict(cfg, sampling={"fixed": fixed}))
        env.reset(0)
        _, _, _, _, info = env.step(np.zeros((2, env.action_dim), np.float32))
        assert check(info["alpha"]).all(), (weakness, info["alpha"])
    with pytest.raises(ValueError, match="'knee' is not a network of"):
        gaitnet.VecEnv(1, dict(cfg, cascade={"manifest": str(tmp_path / "csn.json"), "children": ["knee"]}))


def test_a_child_inside_its_childs_domain_is_refused():
    """A network over muscles its child already varies would have no capacity distance to it, so
    no confidence, in any state (Algorithm 1): the environment refuses it and names the child."""
    shipped = Path(__file__).resolve().parents[2] / "assets" / "policies" / "gaitnet" / "csn.json"
    abductors = [f"{s}_gluteus_medius_{i}" for s in "LR" for i in (1, 2, 3)]
    cfg = {"domain": {"muscles": abductors}, "cascade": {"manifest": str(shipped), "children": ["hip"]}}
    with pytest.raises(ValueError, match="cascade.children.*beyond its child 'hip'"):
        gaitnet.VecEnv(1, cfg)
    env = gaitnet.VecEnv(1, dict(cfg, cascade=dict(cfg["cascade"], children=["base"])))
    assert env.domain_muscles == abductors


def test_the_shipped_cascade_config_trains_its_children_over_the_shipped_base():
    """configs/cascade_figure3.json: the base is the shipped policy (a manifest, not trained again),
    each child a zero-output start over it, its domain drawn per functional group, sparsely; the
    siblings freeze the base alone and the lower-body network their merged exports."""
    path = Path(__file__).resolve().parents[2] / "python_train" / "configs" / "cascade_figure3.json"
    levels = cascade_configs.level_configs(path, "/tmp/unused")
    assert [name for name, _, _, _ in levels] == ["knee_ankle", "hip", "lower_body"]
    base = (path.parents[2] / "assets" / "policies" / "gaitnet" / "base.json").resolve()
    for _, cfg, _, sources in levels[:2]:
        assert Path(cfg["env"]["cascade"]["manifest"]).resolve() == base and sources == []
    _, lower, _, sources = levels[2]
    assert lower["network"]["children"] == ["hip", "knee_ankle"]
    assert lower["env"]["cascade"]["manifest"] == str(Path("/tmp/unused/lower_body/frozen/csn.json"))
    assert sources == [Path("/tmp/unused/hip/onnx/csn.json"), Path("/tmp/unused/knee_ankle/onnx/csn.json")]
    anatomical = {u.split("_", 1)[1].rsplit("_", 1)[0] for u in levels[2][1]["env"]["domain"]["muscles"]}
    assert not any(m.startswith("semispinalis") for m in anatomical), "no neck muscle in a lower-body domain"
    for _, cfg, _, _ in levels:
        d = cfg["env"]["domain"]
        assert d["per_muscle"] and 0.0 < d["affected"] < 1.0 and cfg["policy"]["zero_output"]
        assert any(m.startswith("L_") for m in d["muscles"]) and any(m.startswith("R_") for m in d["muscles"])
        assert d["groups"] and abs(sum(d["impairment"].values()) - 1.0) < 1e-12
        # The domain resolves against the shipped model: every group's muscles are among its units.
        gaitnet.VecEnv(1, {k: v for k, v in cfg["env"].items() if k != "cascade"})


def test_sibling_exports_merge_into_one_cascade(tmp_path):
    env = gaitnet.VecEnv(1, TORQUE)
    torch.manual_seed(3)
    export.export_policy(Policy(env.obs_dim, env.action_dim, (8,)), tmp_path / "base.onnx")
    base = {"name": "base", "policy": "base.onnx", "children": [], "muscles": []}
    export.write_manifest(tmp_path / "base.json", [base])
    for child in ("hip", "knee"):
        d = tmp_path / child
        d.mkdir()
        (d / "base.onnx").write_bytes((tmp_path / "base.onnx").read_bytes())
        (d / f"{child}.onnx").write_bytes(child.encode())
        export.write_manifest(d / "csn.json", [base, {"name": child, "policy": f"{child}.onnx", "children": ["base"], "muscles": []}])
    merged = export.merge_manifests([tmp_path / "hip" / "csn.json", tmp_path / "knee" / "csn.json"], tmp_path / "all" / "csn.json")
    assert [n["name"] for n in export.read_manifest(merged)] == ["base", "hip", "knee"]
    assert (tmp_path / "all" / "knee.onnx").read_bytes() == b"knee"
    (tmp_path / "knee" / "base.onnx").write_bytes(b"another base")
    with pytest.raises(ValueError, match="'base' differs"):
        export.merge_manifests([tmp_path / "hip" / "csn.json", tmp_path / "knee" / "csn.json"], tmp_path / "bad" / "csn.json")


def test_torque_pretraining_runs_beside_and_starts_the_muscle_run(tmp_path):
    cfg = train.load_config_dict({"env": {"actuation": "muscles"}, "muscle_net": {"every_qp": 4}})
    pre, pre_dir = cascade_configs.with_pretraining(cfg, tmp_path / "knee_ankle", True)
    assert pre_dir == tmp_path / "knee_ankle_torque"
    assert pre["env"]["actuation"] == "torques" and pre["muscle_net"] is None and cfg["env"]["actuation"] == "muscles"
    muscle, muscle_dir = cascade_configs.with_pretraining(cfg, tmp_path / "knee_ankle", False)
    assert muscle_dir == tmp_path / "knee_ankle" and muscle["init_from"] is None
    pre_dir.mkdir()
    (pre_dir / "checkpoint.pt").write_bytes(b"")
    muscle, _ = cascade_configs.with_pretraining(cfg, tmp_path / "knee_ankle", False)
    assert muscle["init_from"] == str(pre_dir / "checkpoint.pt")


def test_a_zero_output_child_starts_as_its_parents(tmp_path):
    cfg = tiny_config(policy={"widths": [16], "log_std": 0.0, "zero_output": True})
    trainer = train.Trainer(train.load_config_dict(cfg), tmp_path)
    obs = torch.randn(4, trainer.policy_args[0])
    assert torch.count_nonzero(trainer.policy(obs)) == 0


def test_checkpoint_resume_gives_the_same_next_update(tmp_path):
    cfg = tiny_config()
    straight = train.run(cfg, tmp_path / "a", progress=False)
    rows_a = (tmp_path / "a" / "progress.csv").read_text().splitlines()
    first = train.run(dict(cfg, iterations=1), tmp_path / "b", progress=False)
    assert first.iteration == 1 and not list((tmp_path / "b").glob("*.tmp"))
    resumed = train.run(cfg, tmp_path / "b", resume=True, progress=False)
    rows_b = (tmp_path / "b" / "progress.csv").read_text().splitlines()
    assert resumed.iteration == 2 and len(rows_b) == 3
    # Same losses in the resumed iteration (wall-clock columns aside) and the same weights after it.
    cols = rows_a[0].split(",")
    keep = [i for i, c in enumerate(cols) if c in ("policy_loss", "value_loss", "loss_before", "loss_after", "episode_return_mean", "reward_mean")]
    pick = lambda row: [row.split(",")[i] for i in keep]
    assert pick(rows_a[2]) == pick(rows_b[2])
    for (k, x), y in zip(straight.policy.state_dict().items(), resumed.policy.state_dict().values()):
        assert torch.equal(x, y), k
    state = checkpoint.load(tmp_path / "b" / "checkpoint.pt")
    assert state["iteration"] == 2
    manifest = resumed.export("checkpoint.pt")
    assert json.loads(manifest.read_text())["networks"][0]["policy"] == "base.onnx"


def test_a_truncated_checkpoint_at_resume_is_a_named_error_and_a_torn_log_row_is_dropped(tmp_path):
    cfg = tiny_config()
    train.run(dict(cfg, iterations=1), tmp_path / "a", progress=False)
    path = tmp_path / "a" / "checkpoint.pt"
    whole = path.read_bytes()
    path.write_bytes(whole[: len(whole) // 2])
    with pytest.raises(checkpoint.CheckpointError, match=r"checkpoint\.pt: cannot read the checkpoint .* truncated or corrupt"):
        train.run(cfg, tmp_path / "a", resume=True, progress=False)
    # The good checkpoint back, and a log row torn by a kill during its append: the resume drops the torn row.
    path.write_bytes(whole)
    log = tmp_path / "a" / "progress.csv"
    log.write_text(log.read_text() + "1,0.5,")
    resumed = train.run(cfg, tmp_path / "a", resume=True, progress=False)
    rows = list(csv.DictReader(log.open()))
    assert resumed.iteration == 2 and [r["iteration"] for r in rows] == ["1", "2"], rows
    with pytest.raises(checkpoint.CheckpointError, match="no such checkpoint"):
        checkpoint.load(tmp_path / "absent.pt")


def test_ray_rollouts_with_two_local_workers(tmp_path):
    ray = pytest.importorskip("ray")
    try:
        trainer = train.Trainer(tiny_config(), tmp_path, ray_address="local", ray_workers=2, ray_num_cpus=2)
        row = trainer.step()
        assert row["samples"] == 2 * 2 * 8, "two workers, two environments each, eight steps"
        assert np.isfinite(row["loss_after"])
    finally:
        ray.shutdown()


def test_muscle_mode_run_trains_the_muscle_network(tmp_path):
    env = {"actuation": "muscles", "horizon": 0.5, "pose_optimization": False, "threads": 2}
    cfg = tiny_config(env=env, steps_per_env=3, muscle_net={"every_qp": 4, "epochs": 1, "capacity": 100})
    trainer = train.Trainer(cfg, tmp_path)
    first, second = trainer.step(), trainer.step()
    # 2 environments x 3 control steps x 8 QPs, one in 4 kept: 12 problems per iteration.
    assert len(trainer.muscle) == 24 and np.isfinite(first["muscle_loss"])
    # From the second iteration on, accuracy is measured on the new problems before fitting them.
    assert "muscle_activation_error_mean" not in first
    assert 0 <= second["muscle_activation_error_mean"] <= second["muscle_activation_error_max"] <= 1
    assert np.isfinite(second["muscle_torque_residual_rms_net"]) and np.isfinite(second["muscle_torque_residual_rms_qp"])
    # The export lists the muscle network (manifest version 2); the Rust coordinator, packing the
    # recorded problems as the environment does, gives torch's activations.
    manifest = trainer.export()
    doc = json.loads(manifest.read_text())
    assert doc["contract_version"] == 2 and doc["networks"][0]["muscle"] == "base.muscle.onnx"
    state = checkpoint.load(tmp_path / "best.pt")
    net = copy.deepcopy(trainer.muscle.net)
    net.load_state_dict(state["muscle"]["net"])
    buf = trainer.muscle.buffer
    n_packed, n_act, n_units = buf["jc_packed"].shape[1], buf["passive"].shape[1], buf["activations"].shape[1]
    rust_net = gaitnet.OnnxMuscleNetwork(str(manifest.parent / "base.muscle.onnx"), n_packed, n_act, n_units)
    rust = rust_net.activations(buf["jc_packed"], buf["passive"], buf["tau_des"])
    with torch.no_grad():
        ours = net(*(torch.from_numpy(buf[k]) for k in ("jc_packed", "passive", "tau_des"))).numpy()
    assert rust.shape == (24, n_units) and np.abs(rust - ours).max() <= 1e-5
    with pytest.raises(ValueError, match="base.muscle.onnx.*input `coordination` dims"):
        gaitnet.OnnxMuscleNetwork(str(manifest.parent / "base.muscle.onnx"), n_packed + 1, n_act, n_units)


def test_episodes_continue_across_a_segment_and_resume_at_its_boundary(tmp_path):
    # 0.3 s episodes (9 control steps) over iterations of 6 steps: only continued episodes reach the horizon.
    cfg = tiny_config(iterations=4, segment_iterations=2, steps_per_env=6, env=dict(TORQUE, horizon=0.3))
    straight = train.run(cfg, tmp_path / "a", progress=False)
    with open(tmp_path / "a" / "progress.csv") as f:
        rows = list(csv.DictReader(f))
    assert [int(r["terminations_horizon"]) for r in rows[::2]] == [0, 0], rows
    assert sum(int(r["terminations_horizon"]) for r in rows[1::2]) > 0, rows
    assert all(float(r["core_hours"]) > 0 and float(r["sim_seconds_per_failure"]) > 0 for r in rows)
    train.run(dict(cfg, iterations=2), tmp_path / "b", progress=False)
    assert checkpoint.load(tmp_path / "b" / "checkpoint.pt")["iteration"] == 2
    resumed = train.run(cfg, tmp_path / "b", resume=True, progress=False)
    for (k, x), y in zip(straight.policy.state_dict().items(), resumed.policy.state_dict().values()):
        assert torch.equal(x, y), k


def test_kl_adaptive_learning_rate_moves_toward_the_target():
    torch.manual_seed(0)
    env = gaitnet.VecEnv(4, TORQUE)
    policy, value = Policy(env.obs_dim, env.action_dim, (64, 64)), Value(env.obs_dim, (64, 64))
    r = collect(env, policy, value, steps=16, gamma=0.99, seed=1)
    adv, ret = gae(r["rewards"], r["values"], r["dones"], r["last_value"], 0.99, 0.95)
    batch = {"obs": r["obs"].reshape(64, -1), "actions": r["actions"].reshape(64, -1), "logp": r["logp"].reshape(-1), "adv": adv.reshape(-1), "returns": ret.reshape(-1)}
    # A huge step overshoots the KL target: the rate falls; a tiny one undershoots: it rises.
    big = PPO(copy.deepcopy(policy), copy.deepcopy(value), PPOConfig(lr=5e-3, minibatch=16, epochs=4, adaptive_lr=True, kl_target=1e-4))
    stats = big.update(batch, np.random.default_rng(0))
    assert stats["approx_kl"] > 2e-4 and stats["lr"] == pytest.approx(5e-3 / 1.5), stats
    small = PPO(copy.deepcopy(policy), copy.deepcopy(value), PPOConfig(lr=1e-7, minibatch=16, epochs=1, adaptive_lr=True, kl_target=0.01))
    stats = small.update(batch, np.random.default_rng(0))
    assert stats["approx_kl"] < 5e-3 and stats["lr"] == pytest.approx(1.5e-7), stats


def test_init_from_starts_a_muscle_mode_run_from_a_torque_mode_checkpoint(tmp_path):
    torque = train.run(tiny_config(iterations=1), tmp_path / "torque", progress=False)
    muscle_env = {"actuation": "muscles", "horizon": 0.5, "pose_optimization": False, "threads": 2}
    cfg = tiny_config(env=muscle_env, steps_per_env=2, iterations=0, init_from=str(tmp_path / "torque" / "checkpoint.pt"))
    fine = train.run(cfg, tmp_path / "muscle", progress=False)
    for (k, x), y in zip(torque.policy.state_dict().items(), fine.policy.state_dict().values()):
        assert torch.equal(x, y), k
    for (k, x), y in zip(torque.value.state_dict().items(), fine.value.state_dict().values()):
        assert torch.equal(x, y), k
    assert fine.iteration == 0 and json.loads((tmp_path / "muscle" / "config.json").read_text())["init_from"].endswith("checkpoint.pt")
    # A value warm-up iteration: the policy's weights stay, the value network learns.
    warm = train.run(dict(cfg, iterations=1, value_warmup_iterations=1), tmp_path / "warm", progress=False)
    for (k, x), y in zip(torque.policy.named_parameters(), warm.policy.parameters()):
        assert torch.equal(x, y), k
    assert any(not torch.equal(x, y) for x, y in zip(torque.value.parameters(), warm.value.parameters()))
    wider = tiny_config(policy={"widths": [16, 16], "log_std": -0.5}, iterations=0, init_from=str(tmp_path / "torque" / "checkpoint.pt"))
    with pytest.raises(ValueError, match="init_from .*checkpoint.pt: its policy does not fit"):
        train.run(wider, tmp_path / "wider", progress=False)


def test_network_coordinated_run_labels_its_own_states_and_resumes(tmp_path):
    """muscle_net.coordinator = "network": the muscle network being trained
    coordinates the rollouts, the recorded problems carry the exact QP's
    labels (not the network's activations), the environments take the new
    network after each fit, and a resume from the checkpoint and the buffer
    file gives the same next iteration."""
    env = {"actuation": "muscles", "horizon": 0.5, "pose_optimization": False, "threads": 2}
    cfg = tiny_config(env=env, steps_per_env=3, segment_iterations=1,
                      muscle_net={"every_qp": 4, "epochs": 1, "capacity": 100, "coordinator": "network"})
    trainer = train.Trainer(cfg, tmp_path / "a")
    assert (tmp_path / "a" / "coordinator.muscle.onnx").exists()
    trainer.step()
    trainer.save()
    assert (tmp_path / "a" / "muscle_buffer.npz").exists()
    buf = trainer.muscle.buffer
    with torch.no_grad():
        net = trainer.muscle.net(*(torch.from_numpy(buf[k]) for k in ("jc_packed", "passive", "tau_des"))).numpy()
    labels = buf["activations"]
    assert labels.shape[0] == 12 and labels.min() >= 0 and labels.max() <= 1
    assert np.abs(labels - net).max() > 1e-3, "the labels are the QP's"
    after = trainer.step()
    resumed = train.Trainer(cfg, tmp_path / "b")
    resumed.out = tmp_path / "a"
    resumed.load_state(checkpoint.load(tmp_path / "a" / "checkpoint.pt"))
    again = resumed.step()
    for k in ("policy_loss", "value_loss", "muscle_loss", "reward_mean"):
        assert after[k] == again[k], k
    # A batch built for the exact QP refuses a network.
    qp = gaitnet.VecEnv(1, env)
    with pytest.raises(ValueError, match="exact QP"):
        qp.set_muscle_network(str(tmp_path / "a" / "coordinator.muscle.onnx"))
