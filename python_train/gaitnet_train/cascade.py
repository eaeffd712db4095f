"""Training a cascade (paper §5) level by level from a cascade config.

    python -m gaitnet_train.cascade --config configs/cascade_figure3.json --out runs/cascade [--only NAME]

The config lists the networks children first. Each has a ``name``,
``children`` (names listed before it), ``muscles`` (shell patterns over the
model's unit names: its domain's varying units) and ``experiment`` (an
experiment config for ``gaitnet_train.train``, relative to the cascade
config) with optional ``overrides`` merged into it; or, instead of
``experiment``, ``manifest``: the CSN manifest (relative to the cascade config)
of networks trained before, e.g. the shipped base, which the next network
freezes as it is. The base network (no children) trains alone; every other network trains with the networks
before it frozen in the environment (their exported manifest), its action
overlaid per Eq. 13 with its own β; its export appends it to the manifest
it froze. A network whose children come from different exports (siblings
trained apart, e.g. at the same time) freezes their merged manifest
(``<out>/<name>/frozen/csn.json``, written before it trains). ``--assemble
DEST`` merges the exports of every network trained so far into one manifest:
the cascade.

``--torque-pretrain`` trains a network in torque mode first (its frozen
networks drive stable PD whose torques are clipped to the muscles'
capacity under the drawn conditions), several times faster than muscle
mode; the muscle-mode run of the same network then starts from it."""
import argparse
import copy
import fnmatch
import json
import sys
from pathlib import Path

import gaitnet

from . import export, train


def expand_muscles(patterns, names):
    """Unit names matching any of ``patterns`` (in model order); a pattern matching nothing is an error."""
    out = []
    for p in patterns:
        hits = fnmatch.filter(names, p)
        if not hits:
            raise ValueError(f"cascade config: muscle pattern '{p}' matches no unit of the model")
        out += [h for h in hits if h not in out]
    return [n for n in names if n in out]


def merge(base, overrides):
    """``base`` with ``overrides`` merged in, dicts recursively."""
    out = copy.deepcopy(base)
    for k, v in overrides.items():
        out[k] = merge(out[k], v) if isinstance(v, dict) and isinstance(out.get(k), dict) else copy.deepcopy(v)
    return out


def level_configs(cascade_path, out):
    """The experiment config of each network of the cascade, in order, with
    its run folder and the manifests to merge into its frozen one before it
    trains (empty where one manifest holds all its children)."""
    cascade_path = Path(cascade_path)
    doc = json.loads(cascade_path.read_text())
    names = gaitnet.load_musculoskeletal(doc.get("model"))[1].names
    seen, levels = [], []
    home = {}  # network name -> the manifest that holds it
    for i, net in enumerate(doc["networks"]):
        name = net["name"]
        children = net.get("children", [])
        missing = [c for c in children if c not in seen]
        if missing:
            raise ValueError(f"{cascade_path}: networks[{i}] '{name}': children {missing} are not listed before it")
        if (not children) != (i == 0):
            raise ValueError(f"{cascade_path}: networks[{i}] '{name}': the first network, and only it, is the base (no children)")
        if "manifest" in net:
            if "experiment" in net:
                raise ValueError(f"{cascade_path}: networks[{i}] '{name}': give `experiment` (to train it) or `manifest` (trained before), not both")
            manifest = cascade_path.parent / net["manifest"]
            if not manifest.exists():
                raise ValueError(f"{cascade_path}: networks[{i}] '{name}': manifest {manifest} does not exist")
            home[name] = manifest
            seen.append(name)
            continue
        cfg = merge(train.load_config(cascade_path.parent / net["experiment"]), net.get("overrides", {}))
        env = cfg["env"]
        env.setdefault("domain", {})["muscles"] = expand_muscles(net.get("muscles", []), names)
        if doc.get("model"):
            env["model"] = doc["model"]
        run_dir = Path(out) / name
        sources = list(dict.fromkeys(home[c] for c in children))
        merged = len(sources) > 1
        if children:
            frozen = run_dir / "frozen" / "csn.json" if merged else sources[0]
            env["cascade"] = {"manifest": str(frozen), "children": children}
        cfg["network"] = {"name": name, "children": children, "muscles": env["domain"]["muscles"]}
        levels.append((name, cfg, run_dir, sources if merged else []))
        home[name] = run_dir / "onnx" / "csn.json"
        seen.append(name)
    return levels


def assemble(cascade_path, out, dest):
    """Merges the exports of every network of the cascade trained so far
    (``<out>/<name>/onnx/csn.json``, in config order) into ``dest``."""
    exports = [run_dir / "onnx" / "csn.json" for _, _, run_dir, _ in level_configs(cascade_path, out)]
    exports = [e for e in exports if e.exists()]
    if not exports:
        raise ValueError(f"{out}: no network of {cascade_path} has been exported yet")
    return export.merge_manifests(exports, dest)


def with_pretraining(cfg, run_dir, torque_pretrain):
    """The config and run folder of a network's run: with ``torque_pretrain`` its
    torque-mode pretraining (``<name>_torque``, no muscle network); otherwise the
    muscle-mode run, which starts from the pretraining's checkpoint where one
    exists and the config names no other start."""
    pretrain_dir = run_dir.with_name(run_dir.name + "_torque")
    if torque_pretrain:
        cfg = merge(cfg, {"env": {"actuation": "torques"}})
        cfg["muscle_net"] = None
        return cfg, pretrain_dir
    start = pretrain_dir / "checkpoint.pt"
    if start.exists() and not cfg.get("init_from"):
        cfg = dict(cfg, init_from=str(start))
    return cfg, run_dir


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--config", required=True, help="cascade config (JSON)")
    ap.add_argument("--out", required=True, help="folder of the runs, one per network")
    ap.add_argument("--only", help="train only this network (the ones before it must have been exported)")
    ap.add_argument("--resume", action="store_true", help="continue each run from its checkpoint")
    ap.add_argument("--minutes", type=float, help="wall-time limit per network")
    ap.add_argument("--torque-pretrain", action="store_true",
                    help="train in torque mode (stable PD clipped to the muscles' capacity, several times faster) into <out>/<name>_torque")
    ap.add_argument("--assemble", metavar="DEST", help="merge the exports trained so far into the cascade manifest DEST, and stop")
    a = ap.parse_args(argv)
    if a.assemble:
        print(f"wrote {assemble(a.config, a.out, a.assemble)}")
        return 0
    for name, cfg, run_dir, sources in level_configs(a.config, a.out):
        if a.only and name != a.only:
            continue
        if sources:
            export.merge_manifests(sources, cfg["env"]["cascade"]["manifest"])
        cfg, run_dir = with_pretraining(cfg, run_dir, a.torque_pretrain)
        trainer = train.run(cfg, run_dir, resume=a.resume, minutes=a.minutes)
        print(f"{name}: wrote {trainer.export()}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
