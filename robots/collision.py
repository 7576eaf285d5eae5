"""Collision and clearance queries of the robot against itself, the scene and the person.

One :class:`CollisionChecker` answers "is configuration q valid" (self-collision
outside allowed and parent-child pairs, a margin to scene objects, a larger
margin to the person) and "how far is the robot from the person". Declared
contacts (``contacts``: person segments and objects the task must touch, like the
shoe on the foot) are checked for penetration only.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .sim import SimSession


@dataclass
class CollisionChecker:
    session: SimSession
    scene_margin: float = 0.01
    person_margin: float = 0.05
    contacts: set[str] = field(default_factory=set)  # person segments / objects the gripper may touch
    held_contacts: set[str] = field(default_factory=set)  # ... and that a held object may touch (shoe on foot and ankle)
    ignore: set[str] = field(default_factory=set)  # objects not checked at all (e.g. the one being grasped)

    def __post_init__(self) -> None:
        from .bullet import p

        s = self.session
        r = s.robot
        self._name_of = {v: k for k, v in r.link_names.items()}
        parents = {}
        for j in range(p.getNumJoints(r.body, physicsClientId=s.client)):
            parents[j] = p.getJointInfo(r.body, j, physicsClientId=s.client)[16]
        skip = set()
        for child, parent in parents.items():
            skip.add((min(child, parent), max(child, parent)))
        for a, b in r.desc.allowed_collisions:
            ia, ib = self._name_of[a], self._name_of[b]
            skip.add((min(ia, ib), max(ia, ib)))
        # links rigidly fixed to each other (fixed joints) never move relative to each other
        fixed_group = self._fixed_groups(parents)
        self._skip_self = skip
        self._fixed_group = fixed_group
        links = sorted(r.link_names)
        # pairs worth checking: not the same rigid group, not parent-child, not declared allowed
        self._self_pairs = [(a, b) for i, a in enumerate(links) for b in links[i + 1:]
                            if fixed_group.get(a) != fixed_group.get(b) and (min(a, b), max(a, b)) not in skip
                            and not self._adjacent_groups(a, b, parents)]
        self.queries = 0
        last_arm = max(r.joints)
        self.arm_links = [l for l in links if l <= last_arm]  # links before the gripper

    def _adjacent_groups(self, a: int, b: int, parents: dict[int, int]) -> bool:
        """Links whose rigid groups are joined by a single joint (they touch at that joint)."""
        ga, gb = self._fixed_groups_cache(parents)[a], self._fixed_groups_cache(parents)[b]
        pa = parents.get(ga, None)
        pb = parents.get(gb, None)
        groups = self._fixed_groups_cache(parents)
        return (pa is not None and groups.get(pa) == gb) or (pb is not None and groups.get(pb) == ga)

    def _fixed_groups_cache(self, parents: dict[int, int]) -> dict[int, int]:
        if not hasattr(self, "_groups"):
            self._groups = self._fixed_groups(parents)
        return self._groups

    def _fixed_groups(self, parents: dict[int, int]) -> dict[int, int]:
        from .bullet import p

        s = self.session
        group = {-1: -1}
        for j in sorted(parents):
            info = p.getJointInfo(s.robot.body, j, physicsClientId=s.client)
            group[j] = group[parents[j]] if info[2] == p.JOINT_FIXED else j
        return group

    # ------------------------------------------------------------------ bodies
    def _obstacles(self) -> list[tuple[str, int, bool]]:
        """(name, body id, is person) of everything the robot must not hit."""
        s = self.session
        out = [(n, b, False) for n, b in s.objects.items() if n not in s.held and n not in self.ignore]
        if s.person is not None:
            out += [(n, b, True) for n, b in s.person.bodies.items()]
        return out

    def self_collision(self) -> bool:
        from .bullet import p

        s = self.session
        r = s.robot
        for a, b in self._self_pairs:
            if p.getClosestPoints(r.body, r.body, 0.0, linkIndexA=a, linkIndexB=b, physicsClientId=s.client):
                return True
        return False

    def _clear(self, body: int, name: str, is_person: bool, margin_scale: float = 1.0) -> bool:
        from .bullet import p

        s = self.session
        if name in self.contacts:
            # a declared contact: the gripper (and what it holds) may touch it, the arm may not
            return not any(p.getClosestPoints(s.robot.body, body, 0.0, linkIndexA=l, physicsClientId=s.client)
                           for l in self.arm_links)
        margin = (self.person_margin if is_person else self.scene_margin) * margin_scale
        if p.getClosestPoints(s.robot.body, body, margin, physicsClientId=s.client):
            return False
        for held in s.held:
            if name in self.contacts or name in self.held_contacts:
                continue
            if is_person:
                if p.getClosestPoints(s.objects[held], body, margin * 0.5, physicsClientId=s.client):
                    return False
            # a held object may rest on or slide along a surface; only a real penetration counts
            elif any(pt[8] < -0.005 for pt in p.getClosestPoints(s.objects[held], body, 0.0, physicsClientId=s.client)):
                return False
        return True

    def valid(self, q: np.ndarray | None = None) -> bool:
        """Whether q (or the current configuration) is free of collisions with the margins."""
        self.queries += 1
        s = self.session
        if q is not None:
            s.robot.set_q(q)
            s.sync()
        if self.self_collision():
            return False
        return all(self._clear(b, n, person) for n, b, person in self._obstacles())

    def blocking(self) -> str:
        """What makes the current configuration invalid (for messages)."""
        if self.self_collision():
            return "the robot itself"
        for name, body, person in self._obstacles():
            if not self._clear(body, name, person):
                return ("the person's " if person else "") + name
        return "nothing"

    def person_segment_distance(self, name: str, horizon: float = 0.2) -> float:
        """Distance from the robot (and what it holds) to one person segment, capped at ``horizon``."""
        from .bullet import p

        s = self.session
        body = s.person.bodies[name]
        best = horizon
        for m in [s.robot.body] + [s.objects[h] for h in s.held]:
            for pt in p.getClosestPoints(m, body, best, physicsClientId=s.client):
                best = min(best, pt[8])
        return best

    def person_distance(self, include_contacts: bool = False, horizon: float = 1.0) -> float:
        """Smallest distance between the robot (and what it holds) and the person, capped at ``horizon``.

        A small horizon is much cheaper (the broad phase drops far segments), so the monitor
        asks with a short one every tick and with a long one now and then.
        """
        from .bullet import p

        s = self.session
        if s.person is None:
            return float("inf")
        best = horizon
        for name, body in s.person.bodies.items():
            movers = []
            if include_contacts or name not in self.contacts:
                movers.append(s.robot.body)
            if include_contacts or (name not in self.contacts and name not in self.held_contacts):
                movers += [s.objects[h] for h in s.held]
            for m in movers:
                for pt in p.getClosestPoints(m, body, best, physicsClientId=s.client):
                    best = min(best, pt[8])
        return best

    def monitored_person_distance(self, tick: int) -> float:
        """The safety monitor's person check at tick ``tick``: anything within 0.2 m exactly every tick,
        the true clearance up to 1 m every 10th; inf when nothing is within the short horizon (unknown
        beyond it, not "at" it)."""
        horizon = 1.0 if tick % 10 == 0 else 0.2
        dist = self.person_distance(horizon=horizon)
        if dist >= horizon:
            dist = float("inf") if horizon < 1.0 else horizon
        return dist

    def penetration(self) -> tuple[float, str]:
        """Deepest penetration (negative distance) of the robot links into anything, with its name."""
        from .bullet import p

        s = self.session
        worst, what = 0.0, ""
        for name, body, _ in self._obstacles():
            for pt in p.getClosestPoints(s.robot.body, body, 0.0, physicsClientId=s.client):
                if pt[8] < worst:
                    worst, what = pt[8], name
        return worst, what
