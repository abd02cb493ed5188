"""A flight's configuration and every check of it, made before any work (docs/flight.md)."""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field

from branchguard.errors import BranchguardError
from branchguard.flightsim import followme, path
from branchguard.flightsim.predictors import PREDICTORS, SplitOptions, SyntheticSpec

# flat grey surfaces, patterns from the flight's own bank (textured:C, C in (0, 1]: the
# same patterns at contrast C, texture_bank), or the held-out lab through the camera model
# (lab; lab:train, a training-materials hall for on-policy data: flightsim/labworld.py)
WORLDS = ("plain", "textured", "lab", "lab:train", "lab-mesh", "lab-mesh:train", "lab-7",
          "lab-7:train")
CRASH_RADIUS_M = 0.06       # the drone's half span with propellers


def check_control(feedforward: str = "subject", lost: str = "hover",
                  pose_time: str = "arrival", geofence_m: float = 0.0) -> None:
    """The follow-me controller's options (--feedforward, --lost, --pose-time, --geofence):
    one line naming a bad one."""
    from branchguard.data.world import ROOM_HALF_SIZE_M

    if not (math.isfinite(geofence_m) and 0 <= geofence_m <= ROOM_HALF_SIZE_M - 1.0):
        raise BranchguardError(f"--geofence must be 0 (off) or a margin in (0, "
                               f"{ROOM_HALF_SIZE_M - 1.0:g}] m inside the walls, got "
                               f"{geofence_m}")
    for flag, value, allowed in (("--feedforward", feedforward, followme.FEEDFORWARDS),
                                 ("--lost", lost, followme.LOST_MODES),
                                 ("--pose-time", pose_time, followme.POSE_TIMES)):
        if value not in allowed:
            raise BranchguardError(f"{flag} must be one of {', '.join(allowed)}, got "
                                   f"{value!r}")


@dataclass
class FlightConfig:
    predictor: str = "mbv2"
    model: str = "models/mbv2-8.bgm"
    seed: int = 0
    duration_s: float | None = None          # default: the whole path
    timing: str = "model"                    # model (planner, target hardware) or host
    split: SplitOptions = field(default_factory=SplitOptions)
    attack_from_s: float | None = None
    attack_to_s: float | None = None
    out: str = "runs/flight"
    video: bool = True
    progress: bool = True
    path: str = "follow"                     # flightsim/path.py: follow (the path) or stand
    # data collection (branchguard dataset flights), off in every reported flight:
    perturb_every_s: float = 0.0             # redraw a target offset this often (0: never)
    expert_takeover_m: float = 0.0           # the truth steers while the drone is this far
                                             # off its target (0: never; DAgger's expert)
    record: str | None = None                # an MCAP recording for Foxglove (sim/record.py)
    feedforward: str = "subject"             # followme.FEEDFORWARDS: nanocockpit's, or the
                                             # target's own velocity
    lost: str = "hover"                      # followme.LOST_MODES: nanocockpit's hover, or
                                             # turn to search for the subject
    pose_time: str = "arrival"               # followme.POSE_TIMES: nanocockpit's, or the
                                             # image's capture time (latency compensated)
    geofence_m: float = 0.0                  # > 0: keep the drone this far inside the walls
                                             # (followme's fence; 0: none, as nanocockpit)
    synthetic: SyntheticSpec | None = None   # predictor "synthetic": what it delivers
                                             # (None: SyntheticSpec's defaults)
    world: str = "plain"                     # WORLDS: textured puts patterns from the
                                             # "flight" bank, one no training set shows

    def check(self) -> None:
        """Everything a user can get wrong, before any work."""
        from branchguard.flightsim.timing import TIMINGS

        if self.predictor not in PREDICTORS:
            raise BranchguardError(f"--predictor must be one of {', '.join(PREDICTORS)}, got "
                                   f"{self.predictor!r}")
        path.get(self.path)
        check_world(self.world)
        if self.timing not in TIMINGS:
            raise BranchguardError(f"--timing must be model or host, got {self.timing!r}")
        if self.duration_s is not None and not (math.isfinite(self.duration_s) and
                                                0 < self.duration_s <= 600):
            raise BranchguardError(f"--duration must be in (0, 600] seconds, got "
                                   f"{self.duration_s}")
        check_control(self.feedforward, self.lost, self.pose_time, self.geofence_m)
        if self.synthetic is not None:
            if self.predictor != "synthetic":
                raise BranchguardError("--synthetic describes the synthetic predictor: use "
                                       "--predictor synthetic")
            self.synthetic.check()
        if self.record is not None:
            from branchguard.sim.record import check_path

            check_path(self.record)
        if self.predictor not in ("mocap", "synthetic") and not os.path.exists(self.model):
            raise BranchguardError(f"{self.model}: model file not found (the shipped models "
                                   f"live in models/; see docs/models.md)")
        s = self.split
        if self.split.attack:
            # (the mode and its --set values are checked by the CLI with attacks/, which
            # flightsim/ does not import; the fog or proxy refuses them too)
            if self.predictor != "mbv2":
                raise BranchguardError("--attack acts on the split system: use --predictor "
                                       "mbv2")
            if s.attack_via not in ("fog", "proxy"):
                raise BranchguardError(f"--attack-via must be fog or proxy, got "
                                       f"{s.attack_via!r}")
            a, b = self.attack_from_s, self.attack_to_s
            if a is None or b is None or not 0 <= a < b:
                raise BranchguardError("--attack needs 0 <= --attack-from < --attack-to "
                                       "(seconds of flight)")
        if s.key_file and not os.path.exists(s.key_file):
            raise BranchguardError(f"{s.key_file}: key file not found")
        from branchguard.planner.profiles import load_device, load_link

        load_device(s.device)
        load_link(s.link)
        if self.predictor == "mbv2":       # the edge's options, against this model's N
            from branchguard.engine import load_model

            qm = load_model(self.model)
            qm.check_split()
            s.check(qm.num_branches, qm.fallback is not None)


def check_world(world: str) -> None:
    if not world.startswith("lab"):
        world_contrast(world)
    elif world not in WORLDS:
        raise BranchguardError(f"--world must be one of {', '.join(WORLDS)} or textured:C, "
                               f"got {world!r}")


def world_contrast(world: str) -> float:
    """The patterns' contrast of a --world value: 0 for plain, 1 for textured, C for
    textured:C (0 < C <= 1); BranchguardError naming a bad value."""
    if world == "plain":
        return 0.0
    if world == "textured":
        return 1.0
    name, _, value = world.partition(":")
    try:
        c = float(value) if name == "textured" else math.nan
    except ValueError:
        c = math.nan
    if not 0.0 < c <= 1.0:  # nan fails too
        raise BranchguardError(f"--world must be one of {', '.join(WORLDS)} or textured:C with "
                               f"a pattern contrast C in (0, 1], got {world!r}")
    return c
