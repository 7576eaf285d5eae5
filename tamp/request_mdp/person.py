"""Simulated people for the backpack task: body kinematics and how each person answers a request.

The person stands with the back to the robot (facing +x), so the robot can pass the right strap up
the right arm (the person's right is -y). The hidden body state is the torso position on the floor,
the arm's elevation (abduction, 0 = hanging), its swing backward toward the robot and the elbow
flexion; the robot only sees the 9-D pose (right shoulder, elbow and hand positions) computed here.
Coordinates are metres in the robot base frame (the robot stands on a 0.92 m stand, so the floor is
at z = -0.92).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

SHOULDER_HEIGHT = 0.45  # above the robot base (1.37 m above the floor)
SHOULDER_OFFSET = 0.19  # torso centre to right shoulder, along -y
UPPER_ARM = 0.30
FOREARM = 0.28
MOVE_DIRECTIONS = {  # unit floor directions of each move request (the person faces +x)
    "move_forward": (1.0, 0.0),
    "move_backward": (-1.0, 0.0),
    "move_left": (0.0, 1.0),
    "move_right": (0.0, -1.0),
}
RAISE = "raise_right_arm"


@dataclass(frozen=True)
class Body:
    """The simulated person's hidden posture."""

    x: float
    y: float
    elevation: float  # radians, 0 = arm hanging down, pi/2 = horizontal to the side
    swing: float  # radians, arm plane turned backward (toward the robot)
    flexion: float  # radians, elbow bent forward

    def pose(self) -> tuple[float, ...]:
        """Right shoulder, elbow and hand positions (9 floats)."""
        return tuple(float(v) for v in body_pose(np.array([[self.x, self.y, self.elevation, self.swing, self.flexion]]))[0])


def body_pose(b: np.ndarray) -> np.ndarray:
    """Vectorised kinematics: rows (x, y, elevation, swing, flexion) -> rows of 9 pose coordinates."""
    x, y, el, sw, fl = (b[:, i] for i in range(5))
    n = len(b)
    shoulder = np.stack([x, y - SHOULDER_OFFSET, np.full(n, SHOULDER_HEIGHT)], axis=1)
    upper = np.stack([-np.sin(el) * np.sin(sw), -np.sin(el) * np.cos(sw), -np.cos(el)], axis=1)
    elbow = shoulder + UPPER_ARM * upper
    forward = np.array([1.0, 0.0, 0.0])
    perp = forward - upper * (upper @ forward)[:, None]  # the person's front, perpendicular to the upper arm
    perp /= np.linalg.norm(perp, axis=1, keepdims=True)
    fore = upper * np.cos(fl)[:, None] + perp * np.sin(fl)[:, None]
    hand = elbow + FOREARM * fore
    return np.concatenate([shoulder, elbow, hand], axis=1)


@dataclass(frozen=True)
class RequestResponse:
    """How a person answers one request."""

    compliance: float  # probability of doing anything at all
    step: float = 0.12  # metres for a move; target elevation (radians) for raising the arm
    noise: float = 0.03  # std of the step (metres) or of the reached elevation (radians)
    direction_noise: float = math.radians(10)  # std of the walking direction


@dataclass(frozen=True)
class StartDistribution:
    x: tuple[float, float] = (0.30, 0.85)
    y: tuple[float, float] = (-0.25, 0.35)
    raised: float = 0.3  # probability the arm starts raised


@dataclass(frozen=True)
class Person:
    """A simulated person: responses per request, sway, the arm they can reach, where they start."""

    name: str
    description: str
    responses: dict[str, RequestResponse] = field(default_factory=dict)
    sway: float = 0.01  # std of the drift of the torso per request (metres)
    max_elevation: float = math.radians(110)  # a broken arm cannot go higher than this
    start: StartDistribution = StartDistribution()
    # a declared limitation: requests that cost this person more (multiples of C), e.g. raising a broken arm
    costs: tuple[tuple[str, float], ...] = ()
    # Q weights refined online with this person on earlier visits (from their profile), else None
    refined_theta: tuple[tuple[float, ...], ...] | None = None
    # this person's own responses from earlier visits (request -> displacements), for the online model
    own_responses: tuple[tuple[str, tuple[tuple[float, ...], ...]], ...] = ()

    def random_body(self, rng: np.random.Generator) -> Body:
        s = self.start
        raised = rng.random() < s.raised
        el = rng.uniform(math.radians(70), math.radians(95)) if raised else rng.uniform(0.0, math.radians(20))
        return Body(float(rng.uniform(*s.x)), float(rng.uniform(*s.y)), min(el, self.max_elevation),
                    float(rng.uniform(0.0, math.radians(30))), float(rng.uniform(math.radians(5), math.radians(25))))

    def respond(self, body: Body, request: str, rng: np.random.Generator) -> tuple[Body, str]:
        """The body after ``request`` and a few words on what the person did."""
        r = self.responses[request]
        drift = rng.normal(0.0, self.sway, 2)
        x, y = body.x + drift[0], body.y + drift[1]
        el, sw = body.elevation, body.swing + rng.normal(0.0, math.radians(2))
        if rng.random() >= r.compliance:
            what = "did not respond"
        elif request == RAISE:
            el = min(max(el, r.step + rng.normal(0.0, r.noise)), self.max_elevation)
            what = "raised the right arm" if el > math.radians(45) else "could not raise the arm"
        else:
            dx, dy = MOVE_DIRECTIONS[request]
            turn = rng.normal(0.0, r.direction_noise)
            c, s_ = math.cos(turn), math.sin(turn)
            step = max(0.0, rng.normal(r.step, r.noise))
            x += step * (c * dx - s_ * dy)
            y += step * (s_ * dx + c * dy)
            what = f"stepped {step:.2f} m"
        el = float(np.clip(el + rng.normal(0.0, math.radians(1.5)), 0.0, self.max_elevation))
        sw = float(np.clip(sw, 0.0, math.radians(45)))
        return replace(body, x=float(x), y=float(y), elevation=el, swing=sw), what
