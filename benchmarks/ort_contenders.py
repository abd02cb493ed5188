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


class _Graph:
    """An ONNX graph built node by node: each emit_* appends the nodes of one plan op and
    returns the name of its output."""

    def __init__(self):
        from onnx import helper, numpy_helper

        self.helper, self.numpy_helper = helper, numpy_helper
        self.nodes, self.inits, self.counter = [], [], 0

    def fresh(self, prefix: str) -> str:
        self.counter += 1
        return f"{prefix}{self.counter}"

    def const(self, arr: np.ndarray, prefix: str) -> str:
        n = self.fresh(prefix)
        self.inits.append(self.numpy_helper.from_array(np.asarray(arr, np.float32), n))
        return n

    def node(self, kind: str, inputs, prefix: str, **attrs) -> str:
        """A node named before its constant inputs (``inputs`` a callable that makes them):
        the names, and so the graph's bytes, follow the order of the first version."""
        y = self.fresh(prefix)
        names = inputs() if callable(inputs) else inputs
        self.nodes.append(self.helper.make_node(kind, names, [y], **attrs))
        return y

    def clip(self, x: str, lo: float, hi: float) -> str:
        return self.node("Clip", lambda: [x, self.const(np.float32(lo), "lo"),
                                          self.const(np.float32(hi), "hi")], "clip")

    def emit(self, p, x: str) -> str:
        from branchguard.engine.prepare import (
            ConvPlan,
            FlattenPlan,
            GapPlan,
            LinearPlan,
            MaxPoolPlan,
            ResidualPlan,
        )

        if isinstance(p, ConvPlan):
            return self.conv(p.op, x)
        if isinstance(p, ResidualPlan):
            return self.residual(p, x)
        if isinstance(p, MaxPoolPlan):
            return self.node("MaxPool", [x], "pool", kernel_shape=[p.op.kernel] * 2,
                             strides=[p.op.stride] * 2)
        if isinstance(p, GapPlan):
            return self.node("GlobalAveragePool", [x], "gap")
        if isinstance(p, FlattenPlan):
            return self.node("Flatten", [x], "flat", axis=1)
        if isinstance(p, LinearPlan):
            return self.linear(p.op, x)
        raise TypeError(type(p).__name__)

    def conv(self, op, x: str) -> str:
        """The integer convolution's float equivalent: weights and bias times M * 2^-S, then
        the clip to [lo, hi]."""
        f = np.ldexp(op.mult.astype(np.float64), -op.shift.astype(np.int64))
        w = op.weight.astype(np.float64) * f[:, None, None, None]
        b = op.bias.astype(np.float64) * f
        kh, kw = op.weight.shape[2:]
        y = self.node("Conv", lambda: [x, self.const(w, "w"), self.const(b, "b")], "conv",
                      group=op.groups, kernel_shape=[kh, kw], strides=[op.stride] * 2,
                      pads=[op.padding] * 4)
        return self.clip(y, op.lo, op.hi)

    def residual(self, p, x: str) -> str:
        """x * Mx * 2^-S + f(x) * Mb * 2^-S, clipped to [-128, 127]."""
        y = x
        for sub in p.body:
            y = self.emit(sub, y)
        s = np.ldexp(1.0, -p.shift.astype(np.int64))
        mx = self.const((p.mult_x * s).reshape(1, -1, 1, 1), "mx")
        mb = self.const((p.mult_body * s).reshape(1, -1, 1, 1), "mb")
        a, c, d = self.fresh("rx"), self.fresh("rb"), self.fresh("add")
        self.nodes.extend([self.helper.make_node("Mul", [x, mx], [a]),
                           self.helper.make_node("Mul", [y, mb], [c]),
                           self.helper.make_node("Add", [a, c], [d])])
        return self.clip(d, -128, 127)

    def linear(self, op, x: str) -> str:
        f = np.ldexp(op.mult.astype(np.float64), -op.shift.astype(np.int64)) \
            if op.requant else np.ones(op.weight.shape[0])
        y = self.node("Gemm", lambda: [x, self.const(op.weight.astype(np.float64) * f[:, None],
                                                     "w"),
                                       self.const(op.bias.astype(np.float64) * f, "b")], "fc",
                      transB=1)
        return self.clip(y, op.lo, op.hi) if op.requant else y


def _float_graph(plan, name: str):
    import onnx
    from onnx import TensorProto, helper

    g = _Graph()
    out = "x"
    for p in plan.ops:
        out = g.emit(p, out)
    inp = helper.make_tensor_value_info("x", TensorProto.FLOAT, ["B", *plan.in_shape])
    outp = helper.make_tensor_value_info(out, TensorProto.FLOAT, ["B", *plan.out_shape])
    graph = helper.make_graph(g.nodes, name, [inp], [outp], g.inits)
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
