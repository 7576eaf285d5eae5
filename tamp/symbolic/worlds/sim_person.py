"""The person side of the sim world: acting out declared reactions (a mixin of :class:`SimWorld`).

Nothing here names a reaction: what a reaction does comes from the scene's vocabulary
(:mod:`robots.reactions`). The body motion is driven by :class:`PersonSim`; object effects
(``slide_off``, ``take_object``) move the scene's objects here. ``act_out`` and
``let_time_pass`` are the public entry points (scripted scenario events use them).
"""

from __future__ import annotations

import logging

import numpy as np

from ..events import PERSON_REACTS

log = logging.getLogger(__name__)


class PersonActs:
    """Needs ``self.session`` (a robots SimSession), ``self.person`` (a PersonSim or None),
    ``self.reactions`` (a robots.reactions.Vocabulary or None), ``_idle`` and ``_fitted_on``."""

    def _tool_near_body(self, radius: float) -> bool:
        s = self.session
        if s.person is None:
            return False
        tool = s.robot.tool_pose()[:3, 3]
        return min(float(np.linalg.norm(f[:3, 3] - tool)) for f in s.person.frames.values()) < radius

    def _reaction_due(self, name: str) -> bool:
        """A reflex (a scare) needs the moving tool near the body; other reactions just happen."""
        reaction = self.reactions.get(name)
        effect = reaction.effect
        if effect is not None and effect.kind == "take_object" and self._offered(effect)[1] > effect.reach:
            return False  # the person takes the object once it is held out within reach (else at the step's end)
        return reaction.reflex is None or self._tool_near_body(reaction.reflex)

    def _offered(self, effect) -> tuple[str | None, float]:
        """The held object nearest the taking body point, and its distance (inf when nothing is held)."""
        s = self.session
        point = s.person.frames[effect.point][:3, 3]
        gaps = {o: float(np.linalg.norm(s.object_pose(o)[:3, 3] - point)) for o in s.held}
        if not gaps:
            return None, float("inf")
        obj = min(gaps, key=gaps.get)
        return obj, gaps[obj]

    def act_out(self, name: str, events: list[str], objects: list[str] | None = None) -> None:
        """The person carries out reaction ``name`` now: its body motion starts, its object effect happens.

        ``objects``: what a ``slide_off`` effect acts on (default: every object on the body).
        """
        if self.person is None or self.reactions is None:
            log.warning("reaction '%s' ignored: the scene has no person", name)
            return
        events.append(f"{PERSON_REACTS}{name}")
        reaction = self.reactions.get(name)
        if reaction.motion is not None:
            self.person.perform(name)
        effect = reaction.effect
        if effect is not None and effect.kind == "slide_off":
            for obj in list(self.session.carried_by_person) if objects is None else objects:
                self._slide_off(obj, effect, events)
        elif effect is not None and effect.kind == "take_object":
            self._take_object(effect, events)

    def let_time_pass(self, seconds: float) -> None:
        """Simulated time passes with the robot still (the person goes on moving)."""
        self._idle(seconds)

    def fitted_on(self, obj: str, slack: float = 0.0) -> str | None:
        """The body point ``obj`` sits on (within a fitting test's tolerance plus ``slack``), if any."""
        return self._fitted_on(obj, slack)

    def _react_to_release(self, name: str, obj: str, events: list[str]) -> bool:
        """At a release, a ``slide_off`` reaction acts on the released object; True when it did."""
        effect = self.reactions.get(name).effect
        if effect is None or effect.kind != "slide_off":
            return False
        self._slide_off(obj, effect, events)
        return True

    def _slide_off(self, obj: str, effect, events: list[str]) -> None:
        """The person pushes the object part way off the body point; it then hangs there."""
        s = self.session
        frame_name = effect.point or s.carried_by_person.get(obj, (None,))[0] or self._nearest_body_point(obj)
        frame = s.person.frames[frame_name]
        pose = s.object_pose(obj)
        pose[:3, 3] = frame[:3, 3] + frame[:3, :3] @ np.asarray(effect.offset)
        s.set_object_pose(obj, pose)
        s.carried_by_person[obj] = (frame_name, np.linalg.inv(frame) @ pose)
        events.append(f"person pulls {obj} off {frame_name}")

    def _take_object(self, effect, events: list[str]) -> None:
        """The person takes hold of the object the robot holds out; the gripper lets go of it."""
        s = self.session
        frame = s.person.frames[effect.point]
        obj, gap = self._offered(effect)
        if obj is None:
            events.append(f"person reaches with {effect.point}, but the robot offers nothing")
            return
        if gap > effect.reach:
            events.append(f"person cannot reach {obj}: {gap:.3f} m from {effect.point}")
            return
        pose = s.object_pose(obj)
        s.detach(obj)
        s.carried_by_person[obj] = (effect.point, np.linalg.inv(frame) @ pose)
        s.sync()
        events.append(f"person takes {obj} with {effect.point}")

    def _nearest_body_point(self, obj: str) -> str:
        pos = self.session.object_pose(obj)[:3, 3]
        return min(self.session.person.frames, key=lambda n: np.linalg.norm(self.session.person.frames[n][:3, 3] - pos))
