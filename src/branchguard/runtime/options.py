"""The choices a user makes about an edge's verification (edge run, fly, the experiments,
the demo): the reactions to an alarm, the defaults and their one check. Standard library
only, so every command's options can name the defaults without loading the runtime."""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass

from branchguard.errors import BranchguardError


class OnAlarm(str, enum.Enum):
    """What the edge outputs when it cannot use the fog (alarm, recovery, link loss)."""

    FALLBACK = "fallback"           # the onboard PULP-Frontnet's pose
    HOVER = "hover"                 # no pose: the drone holds position
    WATCH = "watch"                 # the onboard Frontnet's pose, for a drone that holds its
                                    # position and only turns to keep the subject in view


@dataclass
class EdgeOptions:
    """The verification choices a user makes about an edge, wherever it runs (edge run,
    fly, the experiments, the demo): their defaults and their one check."""

    verify: int = 1                 # K branches recomputed per frame (0: no verification,
                                    # trusting the fog blindly: for experiments only)
    # watch: in the held-out lab's attack flights (docs/results/flight.md) it was the only
    # reaction with no crash and the lowest error after the attack, as often back on the
    # subject within 10 s as fallback (4 of 10) and more often than hover (3 of 10)
    on_alarm: str = OnAlarm.WATCH.value
    deadline_ms: float = 250.0      # reply later than this after sending T = link loss
    recovery_frames: int = 30       # verified frames since the last alarm before trust returns

    def reaction(self) -> OnAlarm:
        """``on_alarm`` parsed; one line naming the choices otherwise."""
        try:
            return OnAlarm(self.on_alarm)
        except ValueError:
            raise BranchguardError(f"--on-alarm must be one of "
                                   f"{', '.join(m.value for m in OnAlarm)}, got "
                                   f"{self.on_alarm!r}") from None

    def check(self, num_branches: int, has_fallback: bool) -> OnAlarm:
        """One line naming a bad option, for a model of ``num_branches`` branches; the
        reaction to an alarm, parsed."""
        if not 0 <= self.verify <= num_branches:
            raise BranchguardError(f"--verify must be in 1..{num_branches} (0 disables "
                                   f"verification), got {self.verify}")
        on_alarm = self.reaction()
        if on_alarm is not OnAlarm.HOVER and not has_fallback:
            raise BranchguardError(f"--on-alarm {on_alarm.value} needs a model file with a "
                                   "fallback")
        if not (math.isfinite(self.deadline_ms) and self.deadline_ms > 0):
            raise BranchguardError(f"--deadline-ms must be a positive number of milliseconds, "
                                   f"got {self.deadline_ms}")
        if self.recovery_frames < 1:
            raise BranchguardError(f"--recovery-frames must be at least 1, got "
                                   f"{self.recovery_frames}")
        return on_alarm
