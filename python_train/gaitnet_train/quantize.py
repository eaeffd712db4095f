"""Int8 weights for exported networks: ONNX Runtime's dynamic quantisation
(``onnxruntime.quantization.quantize_dynamic``: weights int8 in the 7-bit
range -64..63 so that CPUs without VNNI compute them exactly, activations
quantised to uint8 per call from their own range, results back in float32).

ONNX Runtime's dynamic quantisation covers MatMul, not Gemm, so every Gemm
with a constant weight is first rewritten as MatMul + Add (same arithmetic).
Only the MatMuls are quantised: the observation normalisation (Sub, Div,
Clip), the biases and the activations stay float32, and the graph keeps its
input and output (names, float32, dims), so the runtime's contract
(crates/csn_runtime/src/onnx.rs) holds unchanged. On load, ONNX Runtime's
graph optimiser (level "extended" or above; its default, "all", is what the
Rust runtime uses) fuses each DynamicQuantizeLinear + MatMulInteger + Mul +
Add chain into one DynamicQuantizeMatMul kernel."""
from pathlib import Path

import numpy as np
import onnx
from onnx import helper, numpy_helper
from onnxruntime.quantization import QuantType, quantize_dynamic

# The quantisation schemes ``quantize`` accepts.
SCHEMES = ("int8",)


def gemm_to_matmul(model, file):
    """``model`` (an ``onnx.ModelProto``, changed in place) with every Gemm
    ``Y = A B' + C`` (B constant, alpha = beta = 1, transA = 0) as
    ``MatMul(A, B') -> Add(C)``; B is stored transposed where transB = 1.
    ``file`` names the model in errors."""
    inits = {i.name: i for i in model.graph.initializer}
    nodes = []
    for node in model.graph.node:
        if node.op_type != "Gemm":
            nodes.append(node)
            continue
        attrs = {a.name: helper.get_attribute_value(a) for a in node.attribute}
        for name, want in (("alpha", 1.0), ("beta", 1.0), ("transA", 0)):
            if attrs.get(name, want) != want:
                raise ValueError(f"{file}: Gemm node '{node.name}': attribute {name} = {attrs[name]}, quantisation supports only {name} = {want}")
        if node.input[1] not in inits:
            raise ValueError(f"{file}: Gemm node '{node.name}': weight '{node.input[1]}' is not a constant initializer")
        weight, label = node.input[1], node.name or node.output[0]
        if attrs.get("transB", 0):
            transposed = np.ascontiguousarray(numpy_helper.to_array(inits[weight]).T)
            weight = f"{weight}_transposed"
            model.graph.initializer.append(numpy_helper.from_array(transposed, weight))
        has_bias = len(node.input) > 2 and node.input[2] != ""
        product = f"{node.output[0]}_matmul" if has_bias else node.output[0]
        nodes.append(helper.make_node("MatMul", [node.input[0], weight], [product], name=f"{label}_matmul"))
        if has_bias:
            nodes.append(helper.make_node("Add", [product, node.input[2]], [node.output[0]], name=f"{label}_bias"))
    del model.graph.node[:]
    model.graph.node.extend(nodes)
    used = {name for n in model.graph.node for name in n.input}
    for init in [i for i in model.graph.initializer if i.name not in used]:
        model.graph.initializer.remove(init)
    for info in [v for v in model.graph.value_info if v.name in inits and v.name not in used]:
        model.graph.value_info.remove(info)
    return model


def _signature(model):
    return [(v.name, v.type.SerializeToString()) for v in list(model.graph.input) + list(model.graph.output)]


def quantize(path, scheme):
    """Rewrites the float32 ONNX network at ``path`` in place with ``scheme``
    (one of ``SCHEMES``) weights; checks that its inputs and outputs are
    unchanged. Returns ``path``."""
    path = Path(path)
    if scheme not in SCHEMES:
        raise ValueError(f"{path}: quantisation '{scheme}' is not one of {list(SCHEMES)}")
    model = onnx.load(str(path))
    before = _signature(model)
    gemm_to_matmul(model, path)
    # 7-bit weights (reduce_range): x86-64 CPUs without VNNI add u8 x s8 products in
    # saturating int16 pairs, exact only for |w| <= 64 (crates/csn_runtime/src/int8_weights.rs).
    # Per-tensor weight scales. Measured on a 3 x 512 policy on an AVX2 machine without VNNI
    # (largest / RMS action error, % of range): full-range int8 20 / 3.8, 7-bit 2.1 / 0.51,
    # 7-bit per-channel 2.3 / 0.51, uint8 weights 1.5 / 0.33 but about 1.4x slower.
    quantize_dynamic(model, str(path), per_channel=False, reduce_range=True, weight_type=QuantType.QInt8)
    after = onnx.load(str(path))
    if _signature(after) != before:
        raise ValueError(f"{path}: quantisation changed the graph's inputs or outputs")
    onnx.checker.check_model(after)
    return path
