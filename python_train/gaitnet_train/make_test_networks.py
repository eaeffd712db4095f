"""Writes small ONNX networks for the runtime's contract tests.

Usage: gaitnet-make-test-networks OUT_DIR [--csn N_STATE N_ACTUATED]
       gaitnet-make-test-networks OUT_DIR --paper-csn N_STATE N_ACTUATED [--quantize int8]
       gaitnet-make-test-networks OUT_DIR --muscle N_STATE N_ACTUATED N_COORDINATION N_UNITS
       gaitnet-make-test-networks OUT_DIR --nan-policy N_STATE N_ACTUATED PHASE_INDEX

Files written (seeded, deterministic):
- mlp.onnx: obs [batch, 7] -> Gemm -> tanh -> Gemm -> action [batch, 4], and
  mlp.expected.json with inputs and the outputs numpy computes for them;
- wrong_input_name.onnx (input named `x`), wrong_input_dim.onnx (obs [batch, 6]),
  wrong_output_dim.onnx (action [batch, 5]);
- with --csn: base.onnx (N_STATE -> N_ACTUATED + 1), child.onnx (N_STATE ->
  N_ACTUATED + 2, with β) and csn.json, a two-network cascade manifest;
- with --paper-csn: the paper's Figure 3 cascade shape (base; hip and
  knee–ankle children; lower body; full body), policies 3 × 512 as in the
  paper's Table 1, random weights, for timing (paper_csn.json); with
  --quantize int8 the same networks with int8 weights
  (gaitnet_train/quantize.py);
- with --muscle: the muscle-network contract (crates/csn_runtime/src/muscle_net.rs:
  input `coordination` [batch, N_COORDINATION], output `pre_activation`
  [batch, N_UNITS]): muscle_base.onnx and muscle_child.onnx, zero weights
  and seeded biases, so their pre-sigmoid outputs are known for any input
  (muscle.expected.json: `base`, `child`); muscle_wrong_dim.onnx (input
  [batch, N_COORDINATION + 1]); muscle_wrong_width.onnx (output [batch, N_UNITS - 1]); muscle_csn.json, a two-network cascade
  manifest of contract version 2 with a `muscle` network per node; and
  muscle_timing.onnx with muscle_timing_csn.json, one base policy with a
  3 x 256 muscle network of random weights (the trainer's shape), for timing;
- with --nan-policy: nan_policy.onnx, zero actions while the phase the
  policy sees (state entry PHASE_INDEX) is at least 0.2 and NaN below it (a
  policy that fails mid-run: started at phase 0.3, it turns NaN when the
  mirrored half of the cycle starts, its phase seen from 0), and
  nan_csn.json, its one-network manifest.
"""
import argparse
import json
from pathlib import Path

import numpy as np
import onnx
from onnx import TensorProto, helper, numpy_helper

from gaitnet_train import quantize as quantization


def deep_mlp(n_in, widths, n_out, rng):
    """obs -> (Gemm -> ReLU) per hidden width -> Gemm -> action."""
    inits, nodes, prev, n_prev = [], [], "obs", n_in
    for k, w in enumerate(list(widths) + [n_out]):
        wk = rng.normal(0, 1 / np.sqrt(n_prev), (n_prev, w)).astype(np.float32)
        inits += [numpy_helper.from_array(wk, f"w{k}"), numpy_helper.from_array(np.zeros(w, np.float32), f"b{k}")]
        last = k == len(widths)
        out = "action" if last else f"h{k}"
        nodes.append(helper.make_node("Gemm", [prev, f"w{k}", f"b{k}"], [out if last else f"g{k}"]))
        if not last:
            nodes.append(helper.make_node("Relu", [f"g{k}"], [out]))
        prev, n_prev = out, w
    graph = helper.make_graph(
        nodes,
        "policy",
        [helper.make_tensor_value_info("obs", TensorProto.FLOAT, ["batch", n_in])],
        [helper.make_tensor_value_info("action", TensorProto.FLOAT, ["batch", n_out])],
        inits,
    )
    model = helper.make_model(graph, opset_imports=[helper.make_opsetid("", 17)])
    model.ir_version = 8
    onnx.checker.check_model(model)
    return model


def paper_cascade(out, n_state, n_act, quantize=None):
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    rng = np.random.default_rng(5)
    spec = [("base", []), ("hip", ["base"]), ("knee_ankle", ["base"]), ("lower_body", ["hip", "knee_ankle"])]
    nets = []
    for name, children in spec:
        n_out = n_act + 1 + (1 if children else 0)
        onnx.save(deep_mlp(n_state, [512, 512, 512], n_out, rng), out / f"{name}.onnx")
        if quantize:
            quantization.quantize(out / f"{name}.onnx", quantize)
        nets.append({"name": name, "policy": f"{name}.onnx", "children": children, "muscles": []})
    (out / "paper_csn.json").write_text(json.dumps({"format": "gaitnet-csn", "contract_version": 1, "networks": nets}, indent=2))


def constant(n_in, bias, input_name="coordination", output_name="pre_activation"):
    """input [batch, n_in] -> Gemm with zero weights -> output = bias for every row."""
    inits = [numpy_helper.from_array(np.zeros((n_in, bias.size), np.float32), "w"), numpy_helper.from_array(bias.astype(np.float32), "b")]
    graph = helper.make_graph(
        [helper.make_node("Gemm", [input_name, "w", "b"], [output_name])],
        "muscle",
        [helper.make_tensor_value_info(input_name, TensorProto.FLOAT, ["batch", n_in])],
        [helper.make_tensor_value_info(output_name, TensorProto.FLOAT, ["batch", bias.size])],
        inits,
    )
    model = helper.make_model(graph, opset_imports=[helper.make_opsetid("", 17)])
    model.ir_version = 8
    onnx.checker.check_model(model)
    return model


def muscle_networks(out, n_state, n_act, n_in, n_units):
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    rng = np.random.default_rng(13)
    base = rng.uniform(-3.0, 0.0, n_units).astype(np.float32)
    child = rng.uniform(-1.0, 1.0, n_units).astype(np.float32)
    onnx.save(constant(n_in, base), out / "muscle_base.onnx")
    onnx.save(constant(n_in, child), out / "muscle_child.onnx")
    onnx.save(constant(n_in + 1, base), out / "muscle_wrong_dim.onnx")
    onnx.save(constant(n_in, base[:-1]), out / "muscle_wrong_width.onnx")
    (out / "muscle.expected.json").write_text(json.dumps({"base": base.astype(float).tolist(), "child": child.astype(float).tolist()}))
    onnx.save(mlp(n_state, 32, n_act + 1, rng)[0], out / "policy_base.onnx")
    onnx.save(mlp(n_state, 32, n_act + 2, rng)[0], out / "policy_child.onnx")
    networks = [
        {"name": "base", "policy": "policy_base.onnx", "children": [], "muscle": "muscle_base.onnx"},
        {"name": "child", "policy": "policy_child.onnx", "children": ["base"], "muscles": [], "muscle": "muscle_child.onnx"},
    ]
    (out / "muscle_csn.json").write_text(json.dumps({"format": "gaitnet-csn", "contract_version": 2, "networks": networks}, indent=2))
    timing = deep_mlp(n_in, [256, 256, 256], n_units, rng)
    timing.graph.input[0].name = "coordination"
    timing.graph.node[0].input[0] = "coordination"
    timing.graph.output[0].name = "pre_activation"
    timing.graph.node[-1].output[0] = "pre_activation"
    onnx.checker.check_model(timing)
    onnx.save(timing, out / "muscle_timing.onnx")
    timing_nets = [{"name": "base", "policy": "policy_base.onnx", "children": [], "muscle": "muscle_timing.onnx"}]
    (out / "muscle_timing_csn.json").write_text(json.dumps({"format": "gaitnet-csn", "contract_version": 2, "networks": timing_nets}, indent=2))


def nan_policy(out, n_state, n_act, phase_index):
    """obs -> zeros + 0 * log(obs[:, phase_index] - 0.2): zeros for a phase of at least 0.2, NaN below."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    inits = [
        numpy_helper.from_array(np.zeros((n_state, n_act + 1), np.float32), "w"),
        numpy_helper.from_array(np.zeros(n_act + 1, np.float32), "b"),
        numpy_helper.from_array(np.array([phase_index], np.int64), "phase_index"),
        numpy_helper.from_array(np.array(0.2, np.float32), "threshold"),
        numpy_helper.from_array(np.array(0.0, np.float32), "zero"),
    ]
    nodes = [
        helper.make_node("Gemm", ["obs", "w", "b"], ["actions"]),
        helper.make_node("Gather", ["obs", "phase_index"], ["phase"], axis=1),
        helper.make_node("Sub", ["phase", "threshold"], ["margin"]),
        helper.make_node("Log", ["margin"], ["log_margin"]),
        helper.make_node("Mul", ["log_margin", "zero"], ["poison"]),
        helper.make_node("Add", ["actions", "poison"], ["action"]),
    ]
    graph = helper.make_graph(
        nodes,
        "nan_policy",
        [helper.make_tensor_value_info("obs", TensorProto.FLOAT, ["batch", n_state])],
        [helper.make_tensor_value_info("action", TensorProto.FLOAT, ["batch", n_act + 1])],
        inits,
    )
    model = helper.make_model(graph, opset_imports=[helper.make_opsetid("", 17)])
    model.ir_version = 8
    onnx.checker.check_model(model)
    onnx.save(model, out / "nan_policy.onnx")
    manifest = {"format": "gaitnet-csn", "contract_version": 1, "networks": [{"name": "base", "policy": "nan_policy.onnx", "children": []}]}
    (out / "nan_csn.json").write_text(json.dumps(manifest, indent=2))


def mlp(n_in, n_hidden, n_out, rng, input_name="obs", output_name="action"):
    w1 = rng.normal(0, 0.5 / np.sqrt(n_in), (n_in, n_hidden)).astype(np.float32)
    b1 = rng.normal(0, 0.1, n_hidden).astype(np.float32)
    w2 = rng.normal(0, 0.5, (n_hidden, n_out)).astype(np.float32)
    b2 = rng.normal(0, 0.1, n_out).astype(np.float32)
    inits = [numpy_helper.from_array(a, name) for a, name in [(w1, "w1"), (b1, "b1"), (w2, "w2"), (b2, "b2")]]
    nodes = [
        helper.make_node("Gemm", [input_name, "w1", "b1"], ["h"]),
        helper.make_node("Tanh", ["h"], ["t"]),
        helper.make_node("Gemm", ["t", "w2", "b2"], [output_name]),
    ]
    graph = helper.make_graph(
        nodes,
        "policy",
        [helper.make_tensor_value_info(input_name, TensorProto.FLOAT, ["batch", n_in])],
        [helper.make_tensor_value_info(output_name, TensorProto.FLOAT, ["batch", n_out])],
        inits,
    )
    model = helper.make_model(graph, opset_imports=[helper.make_opsetid("", 17)])
    model.ir_version = 8
    onnx.checker.check_model(model)
    return model, (w1, b1, w2, b2)


def contract_networks(out):
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    rng = np.random.default_rng(7)
    model, (w1, b1, w2, b2) = mlp(7, 16, 4, rng)
    onnx.save(model, out / "mlp.onnx")
    x = rng.normal(0, 1, (5, 7)).astype(np.float32)
    y = np.tanh(x @ w1 + b1) @ w2 + b2
    (out / "mlp.expected.json").write_text(json.dumps({"inputs": x.astype(float).tolist(), "outputs": y.astype(float).tolist()}))
    onnx.save(mlp(7, 8, 4, rng, input_name="x")[0], out / "wrong_input_name.onnx")
    onnx.save(mlp(6, 8, 4, rng)[0], out / "wrong_input_dim.onnx")
    onnx.save(mlp(7, 8, 5, rng)[0], out / "wrong_output_dim.onnx")


def cascade(out, n_state, n_act):
    out = Path(out)
    rng = np.random.default_rng(11)
    # Small weights keep the untrained policies' displacements small.
    onnx.save(mlp(n_state, 32, n_act + 1, rng)[0], out / "base.onnx")
    onnx.save(mlp(n_state, 32, n_act + 2, rng)[0], out / "child.onnx")
    manifest = {
        "format": "gaitnet-csn",
        "contract_version": 1,
        "networks": [
            {"name": "base", "policy": "base.onnx", "children": []},
            {"name": "child", "policy": "child.onnx", "children": ["base"], "muscles": []},
        ],
    }
    (out / "csn.json").write_text(json.dumps(manifest, indent=2))


def main():
    ap = argparse.ArgumentParser(description="Writes small ONNX networks for the runtime's contract tests.")
    ap.add_argument("out_dir")
    shape = ap.add_mutually_exclusive_group()
    shape.add_argument("--csn", nargs=2, type=int, metavar=("N_STATE", "N_ACTUATED"), help="also a two-network cascade")
    shape.add_argument("--paper-csn", nargs=2, type=int, metavar=("N_STATE", "N_ACTUATED"), help="only the paper's Figure 3 cascade (3 x 512 policies)")
    shape.add_argument("--muscle", nargs=4, type=int, metavar=("N_STATE", "N_ACTUATED", "N_COORDINATION", "N_UNITS"), help="only the muscle-network contract files")
    shape.add_argument("--nan-policy", nargs=3, type=int, metavar=("N_STATE", "N_ACTUATED", "PHASE_INDEX"), help="only a policy that turns NaN below phase 0.2")
    ap.add_argument("--quantize", choices=quantization.SCHEMES, help="with --paper-csn: weights in this format (dynamic quantisation)")
    args = ap.parse_args()
    if args.quantize and not args.paper_csn:
        ap.error("--quantize applies to --paper-csn only")
    if args.paper_csn:
        paper_cascade(args.out_dir, *args.paper_csn, args.quantize)
    elif args.muscle:
        muscle_networks(args.out_dir, *args.muscle)
    elif args.nan_policy:
        nan_policy(args.out_dir, *args.nan_policy)
    else:
        contract_networks(args.out_dir)
        if args.csn:
            cascade(args.out_dir, *args.csn)


if __name__ == "__main__":
    main()
