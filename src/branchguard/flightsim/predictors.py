"""Pose predictors for the closed-loop flight: one interface (``Predictor``), four plug-ins
(docs/flight.md).

``start(out)`` (the flight's output folder), then per captured image
``predict(image, truth, t, visible) -> Prediction`` (the pose or None, where it came from,
the trust state, its latency in simulated seconds), and ``set_attack(on)`` / ``close()``.
``needs_image`` says whether the flight must render the camera for it (mocap needs none).

- ``mocap``: the true relative pose at capture time plus Gaussian noise (the paper's
  perfect predictor), 100 Hz, 10 ms latency.
- ``frontnet``: the .bgm's integer fallback (PULP-Frontnet) through the engine, on the
  drone: latency = its time on the device profile.
- ``mbv2``: the split system for real: the EdgeRuntime (trunk, K verified branches, head,
  trust monitor, fallback or hover) and a fog server process on loopback; the fog can be
  malicious and the link attacked (an attack proxy in between), in plain or authenticated
  mode.
- ``synthetic``: not a network: the true pose at a chosen latency (also its period), with
  Gaussian noise of chosen spreads and correlation time, and no pose while the subject's
  head is outside the camera's view (``view=camera``); for asking what pose quality and
  rate a follow-me flight needs (benchmarks/control_sensitivity.py, docs/flight.md).
"""

from __future__ import annotations

import math
import os
import signal
import time
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from branchguard.errors import BranchguardError
from branchguard.runtime.options import EdgeOptions

PREDICTORS = ("mocap", "frontnet", "mbv2", "synthetic")
MOCAP_NOISE = (0.01, 0.01, 0.01, 0.02)     # sd of x, y, z (m) and phi (rad)
# With model timing a slow or busy host must not change the flight: the edge waits this long
# (wall clock) for a reply and the fog's budget is the same, so only a lost link or an attack
# makes a frame late. A delay attack acts in wall clock, so it keeps --deadline-ms.
HOST_WAIT_MS = 2000.0


@dataclass
class Prediction:
    pose: np.ndarray | None
    source: str                   # mocap, synthetic, fog, fallback (Frontnet), watch, hover
    trust: str                    # TRUSTED, ALARM, RECOVERING, LINK_LOST (mbv2); "" otherwise
    latency_s: float
    verified: list | None = None
    error: str = ""
    host_ms: float = 0.0          # wall-clock time this host took


class Predictor(Protocol):
    """What the flight loop asks of a pose predictor (Mocap, Frontnet, SplitMbv2,
    Synthetic)."""

    name: str
    needs_image: bool               # the flight renders the camera only for those that do

    def start(self, out: str) -> None:
        """Before the first frame; ``out`` is the flight's output folder."""

    def describe_timing(self) -> dict:
        """How its latency is made (for summary.json)."""

    def predict(self, image, truth, t: float, visible: bool = True) -> Prediction:
        """The pose of one captured image (``truth`` and ``visible``: for mocap, synthetic
        and the records; a network sees only the image)."""

    def set_attack(self, on: bool) -> None:
        """The attack window opens (True) or closes (between frames)."""

    def close(self) -> None:
        """Stop its processes (the fog, an attack proxy)."""


class Mocap:
    name, needs_image = "mocap", False

    def __init__(self, seed: int):
        from branchguard.flightsim.timing import MOCAP_PERIOD_S

        self.rng = np.random.default_rng([0x30CA9, seed])
        self.period = MOCAP_PERIOD_S

    def start(self, out: str) -> None:
        pass

    def describe_timing(self) -> dict:
        return {"period_ms": 1000 * self.period, "latency_ms": 1000 * self.period}

    def predict(self, image, truth, t, visible: bool = True) -> Prediction:
        pose = np.asarray(truth, dtype=np.float64) + self.rng.normal(0.0, MOCAP_NOISE)
        return Prediction(pose, "mocap", "", self.period)

    def set_attack(self, on: bool) -> None:
        raise BranchguardError("attacks act on the split system: use --predictor mbv2")

    def close(self) -> None:
        pass


class Frontnet:
    name, needs_image = "frontnet", True

    def __init__(self, model_path: str, timing: str, device: str):
        from branchguard.engine import Engine, fastest_cpu_backend, load_model
        from branchguard.flightsim.timing import frontnet_seconds

        self.model = load_model(model_path)
        if self.model.fallback is None:
            raise BranchguardError(f"{model_path}: the model file has no fallback (Frontnet)")
        self.engine = Engine(self.model, fastest_cpu_backend(self.model), threads=1)
        self.engine.warm_up()
        self.timing = timing
        self.onboard_s = frontnet_seconds(self.model, device)
        self.device = device

    def start(self, out: str) -> None:
        pass

    def describe_timing(self) -> dict:
        return {"device": self.device, "frontnet_ms": round(1000 * self.onboard_s, 3)}

    def predict(self, image, truth, t, visible: bool = True) -> Prediction:
        t0 = time.perf_counter()
        pose, _ = self.model.read(self.engine.fallback(image[None])[0], fallback=True)
        host = time.perf_counter() - t0
        latency = host if self.timing == "host" else self.onboard_s
        return Prediction(None if pose is None else np.asarray(pose, dtype=np.float64),
                          "fallback", "", latency,
                          host_ms=1000 * host)

    def set_attack(self, on: bool) -> None:
        raise BranchguardError("attacks act on the split system: use --predictor mbv2")

    def close(self) -> None:
        pass


@dataclass
class SplitOptions(EdgeOptions):
    """The edge's options (EdgeOptions) and the rest of a simulated split system."""

    key_file: str | None = None
    attack: str | None = None        # attack mode, switched on and off by the flight
    attack_via: str = "fog"          # fog (a compromised fog) or proxy (a man in the middle)
    attack_settings: tuple = ()
    device: str = "gap8"
    link: str = "aideck-wifi"
    fog_backend: str | None = None   # the fog's --backend (None: its default, the fastest)


class SplitMbv2:
    """The edge runtime in this process; the fog (and the attack proxy) as processes."""

    name, needs_image = "mbv2", True

    def __init__(self, model_path: str, timing: str, opts: SplitOptions):
        from branchguard.engine import load_model
        from branchguard.flightsim.timing import split_timing

        self.model_path, self.timing, self.opts = model_path, timing, opts
        self.model = load_model(model_path)
        self.split = split_timing(self.model, opts.verify, opts.device, opts.link)
        self.fog = self.proxy = self.edge = None
        self.problems: list[str] = []
        self._switches = 0
        self._sim_now = 0.0

    def describe_timing(self) -> dict:
        return self.split.as_dict()

    def start(self, out: str) -> None:
        """Start the fog (and the attack proxy) with their logs in the flight's folder."""
        from branchguard.protocol.crypto import load_key
        from branchguard.runtime.edge import EdgeConfig, EdgeRuntime
        from branchguard.sim.launch import ServerProcess, fog_process

        o = self.opts
        work = out
        key_args = ["--key-file", o.key_file] if o.key_file else []
        wait_ms = self._host_wait_ms()
        fog_args = [*key_args, "--threads", "1", "--budget-ms", f"{wait_ms:g}"]
        if o.fog_backend:
            fog_args += ["--backend", o.fog_backend]
        if o.attack and o.attack_via == "fog":
            fog_args += ["--malicious", o.attack, "--attack-switch"]
            for s in o.attack_settings:
                fog_args += ["--set", s]
        self.fog = fog_process(self.model_path, work, *fog_args)
        port = self.fog.port
        if o.attack and o.attack_via == "proxy":
            args = ["attack", "proxy", "--listen", "127.0.0.1:0", "--upstream",
                    f"127.0.0.1:{self.fog.port}", "--mode", o.attack, "--model",
                    self.model_path, "--attack-switch"]
            for s in o.attack_settings:
                args += ["--set", s]
            self.proxy = ServerProcess(args, work, "proxy")
            port = self.proxy.port
        cfg = EdgeConfig(port=port, verify=o.verify, deadline_ms=wait_ms,
                         on_alarm=o.on_alarm, recovery_frames=o.recovery_frames,
                         key=load_key(o.key_file) if o.key_file else None,
                         backend=_edge_backend(self.model), name="flight")
        # with model timing the edge's reconnect backoff and a DECLINE's wait count in
        # simulated time, as on the drone: a fast or slow host must not change the flight
        clock = (lambda: self._sim_now) if self.timing == "model" else None
        self.edge = EdgeRuntime(self.model, cfg, on_problem=self.problems.append, clock=clock)

    def _host_wait_ms(self) -> float:
        """The edge's wall-clock deadline and the fog's budget (see HOST_WAIT_MS)."""
        if self.timing == "host" or self.opts.attack == "delay":
            return self.opts.deadline_ms
        return max(self.opts.deadline_ms, HOST_WAIT_MS)

    def set_attack(self, on: bool) -> None:
        """Flip the attacker's switch and wait until it has seen it (no frame is in flight:
        the flight calls this between frames), so the attack window is exact in sim time."""
        target = self.proxy if self.proxy is not None else self.fog
        if not self.opts.attack:
            return
        self._switches += 1
        os.kill(target.proc.pid, signal.SIGUSR1 if on else signal.SIGUSR2)
        target.wait_count("attack", self._switches, timeout=15.0)

    def predict(self, image, truth, t, visible: bool = True) -> Prediction:
        self._sim_now = t
        rec = self.edge.step(image, truth)
        host = rec.ms.get("e2e", 0.0) / 1000
        if self.timing == "host":
            latency = host
        else:
            late = rec.error.startswith("late")
            sent = "tx" in rec.ms
            latency = self.split.latency(rec.source, rec.link or not late, sent,
                                         self.opts.deadline_ms / 1000)
        pose = None if rec.pose is None else np.asarray(rec.pose, dtype=np.float64)
        return Prediction(pose, rec.source, rec.state, latency, rec.verified, rec.error,
                          1000 * host)

    def report(self) -> dict:
        e = self.edge
        if e is None:
            return {}
        s = e.stats
        return {"frames": e.frames, "timely": s.timely, "declined": s.declined, "late": s.late,
                "reconnects": s.reconnects, "auth_failures": s.auth_failures,
                "refusals": dict(s.refusals), "problems": self.problems}

    def close(self) -> None:
        if self.edge is not None:
            self.edge.close()
        for server in (self.proxy, self.fog):
            if server is not None:
                server.stop()


SYNTHETIC_VIEWS = ("camera", "all")


@dataclass(frozen=True)
class SyntheticSpec:
    """What the synthetic predictor delivers. ``latency_ms``: capture to pose, and so also its
    period (the pipeline captures when it is free, as every predictor here); ``sd``: the
    noise's standard deviation of x, y, z (m) and phi (rad); ``corr_s``: its correlation
    time (each axis an AR(1) process in capture time, e' = a e + sqrt(1 - a^2) sd n with
    a = exp(-dt / corr_s); 0: white); ``view``: camera (no pose while the head is outside
    the camera's image, as a network that cannot see it) or all (always a pose, as mocap)."""

    latency_ms: float = 158.2
    sd: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 0.0)
    corr_s: float = 0.0
    view: str = "camera"

    def check(self) -> None:
        if not (math.isfinite(self.latency_ms) and 2.0 <= self.latency_ms <= 2000.0):
            raise BranchguardError(f"--synthetic latency_ms must be in [2, 2000], got "
                                   f"{self.latency_ms}")
        if len(self.sd) != 4 or not all(math.isfinite(v) and 0 <= v <= 10 for v in self.sd):
            raise BranchguardError(f"--synthetic sd must be four spreads in [0, 10] (x, y, z "
                                   f"in m, phi in rad), got {self.sd}")
        if not (math.isfinite(self.corr_s) and 0 <= self.corr_s <= 60):
            raise BranchguardError(f"--synthetic corr_s must be in [0, 60] s, got "
                                   f"{self.corr_s}")
        if self.view not in SYNTHETIC_VIEWS:
            raise BranchguardError(f"--synthetic view must be one of "
                                   f"{', '.join(SYNTHETIC_VIEWS)}, got {self.view!r}")

    def text(self) -> str:
        return (f"latency_ms={self.latency_ms:g} sd={','.join(f'{v:g}' for v in self.sd)} "
                f"corr_s={self.corr_s:g} view={self.view}")


def parse_synthetic(text: str) -> SyntheticSpec:
    """``"latency_ms=18.3 sd=0.1,0.05,0.05,0.2 corr_s=0.3 view=camera"`` (any subset; the
    rest as SyntheticSpec's defaults) -> a checked spec; one line naming what is wrong."""
    fields: dict = {}
    for item in text.split():
        key, eq, value = item.partition("=")
        if not eq or key not in ("latency_ms", "sd", "corr_s", "view"):
            raise BranchguardError(f"--synthetic: {item!r} is not one of latency_ms=, sd=, "
                                   f"corr_s=, view=")
        if key in fields:
            raise BranchguardError(f"--synthetic: {key} given twice")
        try:
            if key == "view":
                fields[key] = value
            elif key == "sd":
                fields[key] = tuple(float(v) for v in value.split(","))
            else:
                fields[key] = float(value)
        except ValueError:
            raise BranchguardError(f"--synthetic: {key}={value!r} is not a number"
                                   + (" list" if key == "sd" else "")) from None
    spec = SyntheticSpec(**fields)
    spec.check()
    return spec


class Synthetic:
    """SyntheticSpec's predictor: no image, no network; seeded noise."""

    name, needs_image = "synthetic", False

    def __init__(self, spec: SyntheticSpec, seed: int):
        spec.check()
        self.spec = spec
        self.rng = np.random.default_rng([0x5E7, seed])
        self.noise = np.zeros(4)
        self.t_last: float | None = None

    def start(self, out: str) -> None:
        pass

    def describe_timing(self) -> dict:
        return {"period_ms": self.spec.latency_ms, "latency_ms": self.spec.latency_ms,
                "synthetic": self.spec.text()}

    def predict(self, image, truth, t, visible: bool = True) -> Prediction:
        sd = np.asarray(self.spec.sd, dtype=np.float64)
        fresh = self.rng.normal(0.0, 1.0, 4) * sd
        if self.t_last is None or self.spec.corr_s == 0:
            self.noise = fresh
        else:
            a = math.exp(-(t - self.t_last) / self.spec.corr_s)
            self.noise = a * self.noise + math.sqrt(1.0 - a * a) * fresh
        self.t_last = t
        latency = self.spec.latency_ms / 1000
        if self.spec.view == "camera" and not visible:
            return Prediction(None, "synthetic", "", latency)
        pose = np.asarray(truth, dtype=np.float64) + self.noise
        return Prediction(pose, "synthetic", "", latency)

    def set_attack(self, on: bool) -> None:
        raise BranchguardError("attacks act on the split system: use --predictor mbv2")

    def close(self) -> None:
        pass


def _edge_backend(model) -> str:
    from branchguard.engine import fastest_cpu_backend

    return fastest_cpu_backend(model)


def make_predictor(name: str, model_path: str, seed: int, timing: str,
                   opts: SplitOptions, synthetic: SyntheticSpec | None = None
                   ) -> Predictor:
    if name == "mocap":
        return Mocap(seed)
    if name == "synthetic":
        return Synthetic(synthetic or SyntheticSpec(), seed)
    if name == "frontnet":
        return Frontnet(model_path, timing, opts.device)
    if name == "mbv2":
        return SplitMbv2(model_path, timing, opts)
    raise BranchguardError(f"--predictor must be one of {', '.join(PREDICTORS)}, got {name!r}")
