"""ONNX export to the runtime's contract (crates/csn_runtime/src/onnx.rs,
version 1): one float32 input ``obs`` [batch, n_in], one float32 output
``action`` [batch, n_out], the observation normalisation inside the graph;
and the CSN manifest (crates/csn_runtime/src/manifest.rs) listing the
networks children first."""
import json
import logging
from pathlib import Path

import torch

# The exporter warns about torchvision operators it cannot register; policies use none.
logging.getLogger("torch.onnx._internal.exporter._registration").setLevel(logging.ERROR)

CONTRACT_VERSION = 1


class _Deterministic(torch.nn.Module):
    """The policy's mean action as a float32 graph."""

    def __init__(self, policy):
        super().__init__()
        self.policy = policy

    def forward(self, obs):
        return self.policy(obs)


def export_policy(policy, path):
    """Writes ``policy`` (a ``networks.Policy``) to ``path`` as ONNX."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    n_in = policy.normalizer.mean.numel()
    module = _Deterministic(policy).eval()
    example = torch.zeros(2, n_in)
    batch = torch.export.Dim("batch", min=1)
    torch.onnx.export(module, (example,), str(path), input_names=["obs"], output_names=["action"],
                      dynamic_shapes={"obs": {0: batch}}, dynamo=True, external_data=False, verbose=False)
    return path


def write_manifest(path, networks):
    """Writes a CSN manifest; ``networks``: dicts with ``name``, ``policy``
    (file relative to the manifest), ``children`` (names listed before it) and
    ``muscles`` (unit names of its domain)."""
    names = set()
    for net in networks:
        missing = [c for c in net.get("children", []) if c not in names]
        if missing:
            raise ValueError(f"manifest {path}: network '{net['name']}': children {missing} are not listed before it")
        names.add(net["name"])
    doc = {"format": "gaitnet-csn", "contract_version": CONTRACT_VERSION, "networks": networks}
    Path(path).write_text(json.dumps(doc, indent=2) + "\n")


def read_manifest(path):
    """The ``networks`` list of a CSN manifest."""
    doc = json.loads(Path(path).read_text())
    if doc.get("format") != "gaitnet-csn" or doc.get("contract_version") != CONTRACT_VERSION:
        raise ValueError(f"{path}: not a gaitnet-csn manifest of contract version {CONTRACT_VERSION}")
    return doc["networks"]
