"""The lab world in flight (`--world lab`): a held-out subject walks the path in the
held-out room lab-c, and the drone sees it through the AI-deck camera model, motion blur
and rolling shutter from its own body rates and velocity and the subject's walk.

`--world lab:train` flies the same way in "lab-d", a hall of the training rooms'
materials with the training subjects, for on-policy training data (`dataset flights`).
`--world lab-mesh` and `lab-mesh:train` fly the same rooms and people (the same seed: the
same room, subject and camera) with synth-6's mesh people (data/meshpeople.py); `--world
lab-7` and `lab-7:train` fly them through synth-7's camera (profile version 2, the lens
blur refitted), the camera the synth-7 models learnt.
"""

from __future__ import annotations

import math

import numpy as np

from branchguard.data import people as ppl
from branchguard.data.camera import (
    PROFILE_V1,
    PROFILE_V2,
    AIDeckCamera,
    draw_exposure,
    load_profile,
)
from branchguard.data.lab import LabWorld, PersonState
from branchguard.data.synth5 import head_in_image, sample_room
from branchguard.data.world import DroneState, SubjectState

# world -> (room layout, subjects, people, camera profile); flight seeds take turns through
# the subjects
LAB_WORLDS = {"lab": ("lab-c", ppl.TEST_SUBJECTS, "capsule", PROFILE_V1),
              "lab:train": ("lab-d", ppl.TRAIN_SUBJECTS, "capsule", PROFILE_V1),
              "lab-mesh": ("lab-c", ppl.TEST_SUBJECTS, "mesh", PROFILE_V1),
              "lab-mesh:train": ("lab-d", ppl.TRAIN_SUBJECTS, "mesh", PROFILE_V1),
              "lab-7": ("lab-c", ppl.TEST_SUBJECTS, "mesh", PROFILE_V2),
              "lab-7:train": ("lab-d", ppl.TRAIN_SUBJECTS, "mesh", PROFILE_V2)}
LAB_TAG = 0x1AB


def lab_look(seed: int, world: str) -> dict:
    """The room, the subject and the camera unit of flight ``seed`` (its own stream,
    [LAB_TAG, seed]); subjects take turns by seed so eight seeds show all three."""
    layout, pool, _, profile = LAB_WORLDS[world]
    prof = load_profile(profile)
    rng = np.random.default_rng([LAB_TAG, seed])
    room = sample_room(rng, layout, prof)
    exposure = draw_exposure(rng, prof, augment=False)
    return {"room": room, "person": int(pool[seed % len(pool)]), "exposure": exposure,
            "clutter": [], "world": world}


class FlightLab:
    """The flight's world interface (set_subject, label, visible, capture, close) over a
    LabWorld and the camera model."""

    def __init__(self, look: dict):
        self.world = LabWorld(LAB_WORLDS[look["world"]][2])
        self.world.set_room(look["room"])
        self.person, self.exposure = look["person"], look["exposure"]
        self.camera = AIDeckCamera(load_profile(LAB_WORLDS[look["world"]][3]))
        self.subject = SubjectState()

    def _person(self, s: SubjectState) -> PersonState:
        return PersonState(self.person, s.x, s.y, s.yaw, s.phase,
                           "stand" if s.standing else "walk")

    def set_subject(self, s: SubjectState) -> None:
        self.subject = s
        self.world.set_people(self._person(s))

    def head_position(self) -> np.ndarray:
        return self.world.head_position()

    def label(self, d: DroneState) -> np.ndarray:
        return self.world.label(d)

    def visible(self, d: DroneState) -> bool:
        return head_in_image(self.camera, self.exposure, d, self.world.head_position())

    def capture(self, d: DroneState, frame: int, velocity, body_rates, subject_at) -> np.ndarray:
        """One frame from drone state ``d`` (at mid-readout), its world ``velocity`` and
        body rates (roll, pitch, yaw rates, rad/s), and ``subject_at(dt)`` the subject's
        SubjectState ``dt`` seconds from now; sub-frames about a pixel of motion apart."""
        from dataclasses import replace

        from branchguard.data.camera import subframe_count

        cam, span = self.camera, self.camera.readout_span_s()
        head = self.world.head_position()
        dist = max(0.5, math.hypot(head[0] - d.x, head[1] - d.y))
        wx, wy, wz = (float(v) for v in body_rates)
        ahead = subject_at(span / 2)
        walk = math.hypot(ahead.x - self.subject.x, ahead.y - self.subject.y) / (span / 2)
        moving = math.hypot(wx, wy, wz) + (walk + math.hypot(*velocity[:2])) / dist
        k = subframe_count(moving * span * cam.profile.focal_px)

        def render(t, x0, x1, y0, y1, width, height):
            dt = t - span / 2
            self.world.set_people(self._person(subject_at(dt)))
            at = DroneState(d.x + velocity[0] * dt, d.y + velocity[1] * dt,
                            d.z + velocity[2] * dt, d.yaw + wz * dt, d.pitch + wy * dt,
                            d.roll + wx * dt)
            return self.world.radiance(at, x0, x1, y0, y1, width, height)

        ex = replace(self.exposure, noise_seed=self.exposure.noise_seed + frame)
        image = cam.capture(render, ex, k)
        self.world.set_people(self._person(self.subject))
        return image

    def close(self) -> None:
        self.world.close()
