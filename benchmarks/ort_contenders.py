"""ONNX Runtime contenders for benchmarks/engine.py: the shipped stages as ONNX graphs.

The float32 graph is the integer model's own float equivalent, built op by op from the .bgm:
each convolution's int8 weights times its requantization factor M * 2^-S per output
channel, the bias likewise, then a Clip to the layer's [lo, hi]; a residual add is
``x * Mx * 2^-S + f(x) * Mb * 2^-S`` clipped to [-128, 127]. BatchNorm is already folded
(the .bgm has none) and the N branches are one grouped graph (engine merge_branches), as an
ONNX Runtime user would deploy them. The int8 graph is ONNX Runtime's own static
quantization of that float graph (QDQ, u8 activations x s8 weights, per-channel weights,
calibrated on trunk tensors or images), which ONNX Runtime fuses into QLinearConv.

Needs the ``bench`` extra (onnx, onnxruntime); nothing in branchguard imports this.
"""

from __future__ import annotations

import numpy as np


def _float_graph(plan, name: str):
    import onnx
    from onnx import TensorProto, helper, numpy_helper

    from branchguard.engine.prepare import (
        ConvPlan,
        FlattenPlan,
        GapPlan,
        LinearPlan,
        MaxPoolPlan,
        ResidualPlan,
    )

    nodes, inits, counter = [], [], [0]

    def fresh(prefix: str) -> str:
        counter[0] += 1
        return f"{prefix}{counter[0]}"

    def const(arr: np.ndarray, prefix: str) -> str:
        n = fresh(prefix)
        inits.append(numpy_helper.from_array(np.asarray(arr, np.float32), n))
        return n

    def clip(x: str, lo: float, hi: float) -> str:
        y = fresh("clip")
        nodes.append(helper.make_node("Clip", [x, const(np.float32(lo), "lo"),
                                               const(np.float32(hi), "hi")], [y]))
        return y

    def emit(p, x: str) -> str:
        if isinstance(p, ConvPlan):
            op = p.op
            f = np.ldexp(op.mult.astype(np.float64), -op.shift.astype(np.int64))
            w = op.weight.astype(np.float64) * f[:, None, None, None]
            b = op.bias.astype(np.float64) * f
            y = fresh("conv")
            kh, kw = op.weight.shape[2:]
            nodes.append(helper.make_node(
                "Conv", [x, const(w, "w"), const(b, "b")], [y], group=op.groups,
                kernel_shape=[kh, kw], strides=[op.stride] * 2, pads=[op.padding] * 4))
            return clip(y, op.lo, op.hi)
        if isinstance(p, ResidualPlan):
            y = x
            for sub in p.body:
                y = emit(sub, y)
            s = np.ldexp(1.0, -p.shift.astype(np.int64))
            mx = const((p.mult_x * s).reshape(1, -1, 1, 1), "mx")
            mb = const((p.mult_body * s).reshape(1, -1, 1, 1), "mb")
            a, c, d = fresh("rx"), fresh("rb"), fresh("add")
            nodes.extend([helper.make_node("Mul", [x, mx], [a]),
                          helper.make_node("Mul", [y, mb], [c]),
                          helper.make_node("Add", [a, c], [d])])
            return clip(d, -128, 127)
        if isinstance(p, MaxPoolPlan):
            y = fresh("pool")
            nodes.append(helper.make_node("MaxPool", [x], [y], kernel_shape=[p.op.kernel] * 2,
                                          strides=[p.op.stride] * 2))
            return y
        if isinstance(p, GapPlan):
            y = fresh("gap")
            nodes.append(helper.make_node("GlobalAveragePool", [x], [y]))
            return y
        if isinstance(p, FlattenPlan):
            y = fresh("flat")
            nodes.append(helper.make_node("Flatten", [x], [y], axis=1))
            return y
        if isinstance(p, LinearPlan):
            op = p.op
            f = np.ldexp(op.mult.astype(np.float64), -op.shift.astype(np.int64)) \
                if op.requant else np.ones(op.weight.shape[0])
            y = fresh("fc")
            nodes.append(helper.make_node(
                "Gemm", [x, const(op.weight.astype(np.float64) * f[:, None], "w"),
                         const(op.bias.astype(np.float64) * f, "b")], [y], transB=1))
            return clip(y, op.lo, op.hi) if op.requant else y
        raise TypeError(type(p).__name__)

    out = "x"
    for p in plan.ops:
        out = emit(p, out)
    inp = helper.make_tensor_value_info("x", TensorProto.FLOAT, ["B", *plan.in_shape])
    outp = helper.make_tensor_value_info(out, TensorProto.FLOAT, ["B", *plan.out_shape])
    graph = helper.make_graph(nodes, name, [inp], [outp], inits)
    model = helper.make_model(graph, opset_imports=[helper.make_opsetid("", 17)])
    model.ir_version = 8
    onnx.checker.check_model(model)
    return model


def build(plan, name: str, calib: np.ndarray, workdir: str) -> dict:
    """Write ``{name}-fp32.onnx`` and ``{name}-int8.onnx`` under ``workdir``: the float graph
    of ``plan`` and ONNX Runtime's QDQ u8s8 per-channel quantization of it, calibrated on
    ``calib`` (float32 NCHW, the stage's integer inputs as floats)."""
    import os

    import onnx
    from onnxruntime.quantization import (
        CalibrationDataReader,
        QuantFormat,
        QuantType,
        quantize_static,
    )
    from onnxruntime.quantization.shape_inference import quant_pre_process

    f32 = os.path.join(workdir, f"{name}-fp32.onnx")
    pre = os.path.join(workdir, f"{name}-pre.onnx")
    q8 = os.path.join(workdir, f"{name}-int8.onnx")
    onnx.save(_float_graph(plan, name), f32)
    quant_pre_process(f32, pre)

    class Reader(CalibrationDataReader):
        def __init__(self):
            self.it = iter([{"x": calib[i:i + 1]} for i in range(len(calib))])

        def get_next(self):
            return next(self.it, None)

    quantize_static(pre, q8, Reader(), quant_format=QuantFormat.QDQ, per_channel=True,
                    activation_type=QuantType.QUInt8, weight_type=QuantType.QInt8)
    return {"fp32": f32, "int8": q8}


def session(path: str, threads: int, spin: bool = True):
    """An ONNX Runtime CPU session with exactly ``threads`` compute threads (intra-op; the
    inter-op pool is unused by a sequential graph); ``spin``: ONNX Runtime's default."""
    import onnxruntime as ort

    so = ort.SessionOptions()
    so.intra_op_num_threads = threads
    so.inter_op_num_threads = 1
    so.execution_mode = ort.ExecutionMode.ORT_SEQUENTIAL
    so.graph_optimization_level = ort.GraphOptimizationLevel.ORT_ENABLE_ALL
    so.add_session_config_entry("session.intra_op.allow_spinning", "1" if spin else "0")
    return ort.InferenceSession(path, so, providers=["CPUExecutionProvider"])
