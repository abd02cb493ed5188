"""Device and link profiles: small TOML files, validated with errors that name the field."""

from __future__ import annotations

import os
from dataclasses import dataclass

from branchguard.errors import BranchguardError
from branchguard.kinds import LAYER_KINDS

try:
    import tomllib
except ImportError:  # Python 3.10
    import tomli as tomllib

_DIR = os.path.join(os.path.dirname(__file__), "profiles")
DEVICES = ("gap8", "gap8-spike", "host")
LINKS = ("aideck-wifi", "loopback")


@dataclass(frozen=True)
class DeviceProfile:
    name: str
    frequency_hz: float
    rate: dict[str, float]          # per layer kind: MAC/cycle (elements/cycle for pool, add)
    layer_overhead_cycles: float = 0.0

    def layer_seconds(self, kind: str, work: int) -> float:
        return (work / self.rate[kind] + self.layer_overhead_cycles) / self.frequency_hz


@dataclass(frozen=True)
class LinkProfile:
    name: str
    up_bits_per_s: float
    down_bits_per_s: float
    latency_s: float
    mtu_bytes: int
    packet_overhead_bytes: int = 0

    def seconds(self, nbytes: int, up: bool) -> float:
        packets = max(1, -(-nbytes // self.mtu_bytes))
        wire = nbytes + packets * self.packet_overhead_bytes
        return self.latency_s + 8 * wire / (self.up_bits_per_s if up else self.down_bits_per_s)


def _read(path: str) -> dict:
    try:
        with open(path, "rb") as f:
            return tomllib.load(f)
    except OSError as exc:
        raise BranchguardError(f"{path}: cannot read profile ({exc.strerror})") from None
    except tomllib.TOMLDecodeError as exc:
        raise BranchguardError(f"{path}: not valid TOML ({exc})") from None


def _positive(d: dict, key: str, path: str, allow_zero: bool = False) -> float:
    if key not in d:
        raise BranchguardError(f"{path}: missing '{key}'")
    v = d[key]
    if not isinstance(v, (int, float)) or isinstance(v, bool) or v < 0 or (v == 0 and
                                                                          not allow_zero):
        raise BranchguardError(f"{path}: '{key}' must be a positive number, got {v!r}")
    return float(v)


def device_from_dict(d: dict, path: str = "<device>") -> DeviceProfile:
    rate = d.get("rate")
    if not isinstance(rate, dict):
        raise BranchguardError(f"{path}: missing [rate] table")
    unknown = set(rate) - set(LAYER_KINDS)
    if unknown:
        raise BranchguardError(f"{path}: unknown layer kind(s) {sorted(unknown)} in [rate]; "
                               f"known: {', '.join(LAYER_KINDS)}")
    missing = set(LAYER_KINDS) - set(rate)
    if missing:
        raise BranchguardError(f"{path}: [rate] lacks layer kind(s) {sorted(missing)}")
    return DeviceProfile(str(d.get("name", os.path.basename(path))),
                         _positive(d, "frequency_hz", path),
                         {k: _positive(rate, k, f"{path} [rate]") for k in LAYER_KINDS},
                         _positive(d, "layer_overhead_cycles", path, True) if
                         "layer_overhead_cycles" in d else 0.0)


def link_from_dict(d: dict, path: str = "<link>") -> LinkProfile:
    mtu = _positive(d, "mtu_bytes", path)
    return LinkProfile(str(d.get("name", os.path.basename(path))),
                       _positive(d, "up_bits_per_s", path), _positive(d, "down_bits_per_s", path),
                       _positive(d, "latency_s", path, True), int(mtu),
                       int(_positive(d, "packet_overhead_bytes", path, True))
                       if "packet_overhead_bytes" in d else 0)


def _load(kind: str, known: tuple, from_dict, name: str | None, path: str | None):
    """A shipped profile by ``name`` (profiles/NAME.toml), or the file at ``path``."""
    if not path:
        if name not in known:
            raise BranchguardError(f"unknown {kind} {name!r}: choose {', '.join(known)} or "
                                   f"pass --{kind}-file")
        path = os.path.join(_DIR, f"{name}.toml")
    return from_dict(_read(path), path)


def load_device(name: str | None = None, path: str | None = None) -> DeviceProfile:
    return _load("device", DEVICES, device_from_dict, name, path)


def load_link(name: str | None = None, path: str | None = None) -> LinkProfile:
    return _load("link", LINKS, link_from_dict, name, path)
