"""The edge's trust state machine: which source the pose comes from (docs/runtime.md).

    TRUSTED     fog replies verify: output = head(fog branches)
    ALARM       this frame's verified branch differed from the fog's: output = fallback/hover
    RECOVERING  verified frames since the last alarm, fewer than ``recovery_frames``
    LINK_LOST   no reply within the deadline, or no connection: output = fallback/hover

Transitions per frame (link_ok, match):
    link lost                     -> LINK_LOST (an earlier alarm stays pending)
    mismatch                      -> ALARM (alarm pending, streak reset)
    match, no alarm pending       -> TRUSTED
    match, alarm pending          -> streak + 1; TRUSTED once streak >= recovery_frames
                                     (alarm cleared), else RECOVERING
    nothing checked (match None,  -> TRUSTED if no alarm is pending (the fog is trusted
      verify = 0)                    blindly), else RECOVERING with the streak unchanged: an
                                     unverified frame is no evidence that the fog is honest
"""

from __future__ import annotations

import enum


class TrustState(enum.Enum):
    TRUSTED = "TRUSTED"
    ALARM = "ALARM"
    RECOVERING = "RECOVERING"
    LINK_LOST = "LINK_LOST"


class TrustMonitor:
    def __init__(self, recovery_frames: int = 30):
        if recovery_frames < 1:
            raise ValueError(f"recovery_frames must be at least 1, got {recovery_frames}")
        self.recovery_frames = recovery_frames
        self.state = TrustState.LINK_LOST
        self.alarm_pending = False
        self.streak = 0

    def update(self, link_ok: bool, match: bool | None) -> TrustState:
        if not link_ok:
            self.state = TrustState.LINK_LOST
        elif match is False:
            self.state, self.alarm_pending, self.streak = TrustState.ALARM, True, 0
        elif not self.alarm_pending:
            self.state = TrustState.TRUSTED
        elif match is None:  # nothing checked: no evidence, the alarm stays pending
            self.state = TrustState.RECOVERING
        else:
            self.streak += 1
            if self.streak >= self.recovery_frames:
                self.state, self.alarm_pending = TrustState.TRUSTED, False
            else:
                self.state = TrustState.RECOVERING
        return self.state
