"""Holding a part under a contact force, with pybullet's contact model and forces.

For a hold the arm goes on pybullet's joint motors (the rest of the session stays kinematic) and
the physics is stepped: the fingertips, given the compliance of a rubber pad (pybullet's per-link
contact stiffness and damping), are pressed onto the part, and the press depth is regulated by an
integral loop on the measured normal force (the sum of pybullet's contact-point normal forces
between the robot's links and the part) until it holds at the wanted force. Once the force has
settled the contact is sampled every few ticks (a held part and a still arm change nothing in
between), so a long hold costs little. What touched the person in the meantime is summed too.

A hold is a monitored motion like any other: every tick the person's clearance to the robot is measured
as :class:`robots.follow.Motion` does (the collision checker's declared contacts are the only segments
allowed closer), and the first breach of the safety monitor's distance is the hold's ``violation``: the
caller stops the hold there, as the monitor stops a motion. The arm pressing still does not make a
worker's hand sweeping through it safe.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .dynamics import MotorArm

PAD_STIFFNESS = 4000.0  # N/m of a fingertip pad (a few mm of rubber): 10 N at 2.5 mm
PAD_DAMPING = 60.0  # N s/m
PRESS_RANGE = 0.012  # m below the surface the press depth may go
LOOP_GAIN = 0.004  # press-depth fraction per N of force error per tick
SETTLED = 0.15  # relative force error below which the hold counts as settled ...
SETTLE_TICKS = 20  # ... for this many ticks in a row
SAMPLE_EVERY = 10  # ticks between contact samples once settled


@dataclass
class ContactStats:
    """The measured hold: normal forces (N) on the part and on the person, time in contact."""

    samples: list[float] = field(default_factory=list)
    seconds: float = 0.0
    in_contact_seconds: float = 0.0
    settle_seconds: float | None = None
    person_force: float = 0.0
    physics_steps: int = 0
    min_person_distance: float = float("inf")
    violations: list[str] = field(default_factory=list)

    def to_json(self, target: float) -> dict:
        held = self.samples[len(self.samples) // 4:] or [0.0]  # after the press has built up
        return {"target_force": target, "mean_force": round(float(np.mean(held)), 2),
                "min_force": round(float(np.min(held)), 2), "max_force": round(float(np.max(self.samples or [0.0])), 2),
                "hold_seconds": round(self.seconds, 2), "in_contact_seconds": round(self.in_contact_seconds, 2),
                "settle_seconds": None if self.settle_seconds is None else round(self.settle_seconds, 2),
                "person_contact_force": round(self.person_force, 2), "physics_steps": self.physics_steps,
                "min_person_distance": None if self.min_person_distance == float("inf") else round(self.min_person_distance, 4),
                "violations": list(self.violations)}


class ContactHold:
    """Press the fingertips down onto ``part`` at ``force`` newtons and hold; :meth:`update` once per tick."""

    def __init__(self, robot, part: str, force: float, q_surface: np.ndarray, q_pressed: np.ndarray):
        from .bullet import p

        s = self.session = robot.session
        self.robot = robot
        self.part, self.force = part, float(force)
        self.body = s.objects[part]
        self.q_surface, self.q_pressed = np.asarray(q_surface, float), np.asarray(q_pressed, float)
        if getattr(s, "hold_motors", None) is None:  # one motor set per episode, made by its first hold
            s.hold_motors = MotorArm(s)
            for link in s.robot.finger_links():
                p.changeDynamics(s.robot.body, link, contactStiffness=PAD_STIFFNESS, contactDamping=PAD_DAMPING,
                                 physicsClientId=s.client)
        self.motors: MotorArm = s.hold_motors
        self.motors.restore(s.robot.q(), np.zeros(len(s.robot.joints)))  # at rest where the kinematic arm is
        self.motors.reset_contacts()
        self.u = 0.0  # press depth as a fraction of q_surface -> q_pressed
        self.stats = ContactStats()
        self._settled_for, self._tick = 0, 0

    def normal_force(self) -> float:
        from .bullet import p

        s = self.session
        return float(sum(c[9] for c in p.getContactPoints(s.robot.body, self.body, physicsClientId=s.client)))

    @property
    def settled(self) -> bool:
        return self.stats.settle_seconds is not None

    def update(self, dt: float) -> float:
        """One control tick of the hold; returns the force last measured (N)."""
        s, st = self.session, self.stats
        st.seconds += dt
        self._tick += 1
        if self.settled and self._tick % SAMPLE_EVERY:
            f = st.samples[-1]
        else:
            q = self.q_surface + self.u * (self.q_pressed - self.q_surface)
            self.motors.command(q, np.zeros(len(q)))
            self.motors.step()
            st.physics_steps += 4
            f = self.normal_force()
            st.samples.append(f)
            st.person_force = max(st.person_force, self.motors.peak_contact_force)
            if not self.settled:
                self.u = float(np.clip(self.u + LOOP_GAIN * (self.force - f), 0.0, 1.0))
                self._settled_for = self._settled_for + 1 if abs(f - self.force) <= SETTLED * self.force else 0
                if self._settled_for >= SETTLE_TICKS:
                    st.settle_seconds = st.seconds
        if f > 0.2 * self.force:
            st.in_contact_seconds += dt
        s.sync()
        self._watch_person()
        return f

    @property
    def violation(self) -> str:
        """The first safety violation of the hold ("" while there is none)."""
        return self.stats.violations[0] if self.stats.violations else ""

    def _watch_person(self) -> None:
        """The monitor's person check of this tick: within 0.2 m exactly every tick, up to 1 m every 10th."""
        from .safety import Violation

        st = self.stats
        d = self.robot.checker.monitored_person_distance(self._tick)
        st.min_person_distance = min(st.min_person_distance, d)
        limit = self.robot.monitor.min_person_distance
        if d < limit and not st.violations:
            st.violations.append(Violation("person_distance", st.seconds, None, float(d), limit).describe())

    def in_contact(self) -> bool:
        return bool(self.stats.samples) and self.stats.samples[-1] > 0.2 * self.force

    def release(self) -> None:
        """Back to the kinematic arm where the motors left it (the next motion starts there)."""
        q, _ = self.motors.joint_state()
        self.motors.restore(q, np.zeros(len(q)))
        self.session.robot.set_q(q)
        self.session.sync()
