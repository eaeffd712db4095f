"""Int8 policy export (python_train/gaitnet_train/quantize.py): the int8
network's action against the float32 one on random normalised states, the
Rust runtime's output on the int8 file against onnxruntime's, the contract
kept, and unsupported graphs refused."""

import numpy as np
import onnx
import onnxruntime
import pytest
from onnx import TensorProto, helper, numpy_helper
from onnxruntime.quantization import QuantType, quantize_dynamic

import gaitnet

from gaitnet_train import export, quantize

TORQUE = {"actuation": "torques", "horizon": 0.5, "pose_optimization": False, "threads": 2}
# Measured on a 3 x 512 policy (517 -> 51, 300 states, per-tensor 7-bit weights) on an AMD
# EPYC with AVX2 and no VNNI: the largest error 2.1 % and the RMS error 0.51 % of each action
# dimension's range over the states; the bounds leave 2x margin. A weight step alone is
# max|W| / 64 ~ 1.6 % of max|W|, and the activations add a uint8 step per layer. (Full-range
# int8 weights measured 20 % / 3.8 % on that CPU: its int16 pair sums saturate.)
MAX_ERROR_OF_RANGE = 0.05
RMS_ERROR_OF_RANGE = 0.01


def batch_one(path, states):
    """onnxruntime (Python, one thread) on each row alone, as the runtime runs a
    cascade: dynamic quantisation takes each activation's range from the batch."""
    options = onnxruntime.SessionOptions()
    options.intra_op_num_threads = 1
    session = onnxruntime.InferenceSession(str(path), options, providers=["CPUExecutionProvider"])
    return np.concatenate([session.run(["action"], {"obs": row[None, :]})[0] for row in states.astype(np.float32)])


@pytest.fixture(scope="module")
def exported(tmp_path_factory, policy_on_env_states):
    """(env, states, float32 path, int8 path) for a 3 x 512 policy whose
    normaliser has seen real states; the states are random in the normalised
    space (N(0, 1) per entry) mapped back to raw observations."""
    tmp = tmp_path_factory.mktemp("quantize")
    env = gaitnet.VecEnv(2, TORQUE)
    policy, _ = policy_on_env_states(env, 4, 5, 4)
    mean, std = policy.normalizer.mean.numpy(), np.sqrt(policy.normalizer.var.numpy() + policy.normalizer.eps)
    z = np.random.default_rng(6).normal(0.0, 1.0, (300, env.obs_dim))
    states = (mean + z * std).astype(np.float32)
    f32 = export.export_policy(policy, tmp / "f32" / "base.onnx")
    int8 = export.export_policy(policy, tmp / "int8" / "base.onnx", quantize="int8")
    return env, states, f32, int8


def test_int8_action_is_close_to_float(exported):
    _, states, f32, int8 = exported
    ref, q = batch_one(f32, states), batch_one(int8, states)
    span = ref.max(0) - ref.min(0)
    assert (span > 0).all()
    rel = np.abs(q - ref) / span
    max_rel, rms_rel = rel.max(), np.sqrt(np.mean(rel**2))
    print(f"\nint8 vs float32 action, of each dimension's range: max {max_rel:.4f}, RMS {rms_rel:.5f}")
    assert max_rel <= MAX_ERROR_OF_RANGE and rms_rel <= RMS_ERROR_OF_RANGE, (max_rel, rms_rel)
    # Not float arithmetic in disguise: the quantisation error is there.
    assert rms_rel > 1e-4, rms_rel


def test_int8_graph_quantises_only_the_weights(exported):
    _, _, f32, int8 = exported
    model = onnx.load(str(int8))
    ops = [n.op_type for n in model.graph.node]
    assert ops.count("MatMulInteger") == 4 and "Gemm" not in ops and "MatMul" not in ops, ops
    # The observation normalisation stays float32, ahead of the first quantisation.
    assert ops[:3] == ["Sub", "Div", "Clip"], ops
    int8_weights = [i for i in model.graph.initializer if i.data_type == TensorProto.INT8 and i.dims]
    assert sorted(tuple(i.dims) for i in int8_weights) == sorted([(517, 512), (512, 512), (512, 512), (512, 51)])
    assert int8.stat().st_size < 0.3 * f32.stat().st_size


def test_rust_runtime_runs_the_int8_file_as_onnxruntime(exported):
    env, states, _, int8 = exported
    rust = gaitnet.OnnxPolicy(str(int8), env.obs_dim, env.action_dim).forward(states.astype(np.float64))
    assert np.abs(rust - batch_one(int8, states)).max() <= 1e-5
    # The same contract checks as for float32 files.
    with pytest.raises(ValueError, match="base.onnx.*output `action` dims"):
        gaitnet.OnnxPolicy(str(int8), env.obs_dim, env.action_dim + 1)


def test_int8_weights_stay_in_the_range_every_x86_cpu_computes_exactly(exported):
    _, _, _, int8 = exported
    weights = [numpy_helper.to_array(i) for i in onnx.load(str(int8)).graph.initializer if i.data_type == TensorProto.INT8 and i.dims]
    assert len(weights) == 4 and all(np.abs(w).max() == 64 for w in weights), [np.abs(w).max() for w in weights]


def test_full_range_int8_is_refused_where_kernels_saturate(exported, tmp_path):
    env, states, f32, _ = exported
    model = onnx.load(str(f32))
    quantize.gemm_to_matmul(model, f32)
    full = tmp_path / "full_range.onnx"
    quantize_dynamic(model, str(full), per_channel=False, reduce_range=False, weight_type=QuantType.QInt8)
    if gaitnet.INT8_KERNELS == "saturating_pairs":
        with pytest.raises(ValueError, match=r"full_range.onnx: int8 weight `.*` spans \[-127, 127\], beyond the 7-bit range"):
            gaitnet.OnnxPolicy(str(full), env.obs_dim, env.action_dim)
    else:
        assert gaitnet.INT8_KERNELS in ("vnni", "other"), gaitnet.INT8_KERNELS
        rust = gaitnet.OnnxPolicy(str(full), env.obs_dim, env.action_dim).forward(states[:20].astype(np.float64))
        assert np.abs(rust - batch_one(full, states[:20])).max() <= 1e-5


def test_unsupported_gemm_is_refused(tmp_path):
    w = numpy_helper.from_array(np.ones((3, 2), np.float32), "w")
    node = helper.make_node("Gemm", ["obs", "w"], ["action"], name="scaled", alpha=2.0)
    graph = helper.make_graph([node], "policy", [helper.make_tensor_value_info("obs", TensorProto.FLOAT, ["batch", 3])],
                              [helper.make_tensor_value_info("action", TensorProto.FLOAT, ["batch", 2])], [w])
    path = tmp_path / "scaled.onnx"
    onnx.save(helper.make_model(graph, opset_imports=[helper.make_opsetid("", 17)]), str(path))
    with pytest.raises(ValueError, match=r"scaled.onnx: Gemm node 'scaled': attribute alpha = 2.0"):
        quantize.quantize(path, "int8")
    with pytest.raises(ValueError, match=r"quantisation 'int4' is not one of \['int8'\]"):
        quantize.quantize(path, "int4")
