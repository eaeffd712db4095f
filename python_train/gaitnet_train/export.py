"""ONNX export to the runtime's contract (crates/csn_runtime/src/onnx.rs,
version 1): one float32 input ``obs`` [batch, n_in], one float32 output
``action`` [batch, n_out], the observation normalisation inside the graph;
muscle networks (crates/csn_runtime/src/muscle_net.rs): one float32 input
``coordination`` [batch, n_packed + 2 n_actuated], the packed
``(vec(J^c), F^p, tau_des)``, one float32 output ``pre_activation``
[batch, n_units], the activations before the sigmoid, the input
normalisation inside the graph; and the CSN manifest
(crates/csn_runtime/src/manifest.rs) listing the networks children first,
contract version 2 when they carry muscle networks (field ``muscle``).
Policies can be written with int8 weights (``quantize="int8"``,
``gaitnet_train.quantize``) under the same contract."""
import json
import logging
import shutil
from pathlib import Path

import torch

from . import quantize as quantization

# The exporter warns about torchvision operators it cannot register; policies use none.
logging.getLogger("torch.onnx._internal.exporter._registration").setLevel(logging.ERROR)

CONTRACT_VERSION = 1
# Manifest version with the optional per-network ``muscle`` field.
MUSCLE_MANIFEST_VERSION = 2


class _Deterministic(torch.nn.Module):
    """The policy's mean action as a float32 graph."""

    def __init__(self, policy):
        super().__init__()
        self.policy = policy

    def forward(self, obs):
        return self.policy(obs)


def export_policy(policy, path, quantize=None):
    """Writes ``policy`` (a ``networks.Policy``) to ``path`` as ONNX, float32,
    or with ``quantize`` (one of ``quantize.SCHEMES``) weights."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    n_in = policy.normalizer.mean.numel()
    module = _Deterministic(policy).eval()
    example = torch.zeros(2, n_in)
    batch = torch.export.Dim("batch", min=1)
    torch.onnx.export(module, (example,), str(path), input_names=["obs"], output_names=["action"],
                      dynamic_shapes={"obs": {0: batch}}, dynamo=True, external_data=False, verbose=False)
    if quantize:
        quantization.quantize(path, quantize)
    return path


class _PreActivation(torch.nn.Module):
    """A ``muscle_net.MuscleNet`` on its packed input, before the sigmoid."""

    def __init__(self, net):
        super().__init__()
        self.net = net

    def forward(self, coordination):
        return self.net.net(self.net.normalizer(coordination))


def export_muscle_net(net, path):
    """Writes ``net`` (a ``muscle_net.MuscleNet``) to ``path`` as ONNX, the
    runtime's muscle-network contract."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    module = _PreActivation(net).eval()
    example = torch.zeros(2, net.normalizer.mean.numel())
    batch = torch.export.Dim("batch", min=1)
    torch.onnx.export(module, (example,), str(path), input_names=["coordination"], output_names=["pre_activation"],
                      dynamic_shapes={"coordination": {0: batch}}, dynamo=True, external_data=False, verbose=False)
    return path


def write_manifest(path, networks):
    """Writes a CSN manifest; ``networks``: dicts with ``name``, ``policy``
    (file relative to the manifest), ``children`` (names listed before it),
    ``muscles`` (unit names of its domain) and optionally ``muscle`` (its
    muscle network's file), given for every network or for none."""
    names = set()
    for net in networks:
        missing = [c for c in net.get("children", []) if c not in names]
        if missing:
            raise ValueError(f"manifest {path}: network '{net['name']}': children {missing} are not listed before it")
        names.add(net["name"])
    with_muscle = [n["name"] for n in networks if "muscle" in n]
    if with_muscle and len(with_muscle) != len(networks):
        raise ValueError(f"manifest {path}: networks {with_muscle} have a muscle network, the others not (every network or none)")
    version = MUSCLE_MANIFEST_VERSION if with_muscle else CONTRACT_VERSION
    doc = {"format": "gaitnet-csn", "contract_version": version, "networks": networks}
    Path(path).write_text(json.dumps(doc, indent=2) + "\n")


def gather_networks(sources, folder):
    """The networks of the manifests ``sources`` (each once, in their order: a
    network several of them share, e.g. the base, must be the same files),
    their files copied into ``folder``: manifest entries relative to it."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    networks, origin = [], {}
    for src in map(Path, sources):
        for net in read_manifest(src):
            files = {k: src.parent / net[k] for k in ("policy", "muscle") if k in net}
            if net["name"] in origin:
                first = origin[net["name"]]
                if set(files) != set(first) or any(f.read_bytes() != first[k].read_bytes() for k, f in files.items()):
                    raise ValueError(f"{src}: network '{net['name']}' differs from the one of the same name in an earlier manifest")
                continue
            origin[net["name"]] = files
            for f in files.values():
                shutil.copyfile(f, folder / f.name)
            networks.append(dict(net, **{k: f.name for k, f in files.items()}))
    return networks


def merge_manifests(sources, path):
    """Writes at ``path`` one manifest holding every network of the manifests
    ``sources`` (``gather_networks``), its files beside it; returns ``path``.
    Siblings trained apart over the same base become one cascade this way."""
    path = Path(path)
    write_manifest(path, gather_networks(sources, path.parent))
    return path


def read_manifest(path):
    """The ``networks`` list of a CSN manifest."""
    doc = json.loads(Path(path).read_text())
    if doc.get("format") != "gaitnet-csn" or doc.get("contract_version") not in (CONTRACT_VERSION, MUSCLE_MANIFEST_VERSION):
        raise ValueError(f"{path}: not a gaitnet-csn manifest of contract version {CONTRACT_VERSION} or {MUSCLE_MANIFEST_VERSION}")
    return doc["networks"]
