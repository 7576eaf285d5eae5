"""Embodiment for tamp: robot and scene descriptions, a capsule person, the pybullet session,
IK, collision checking, OMPL transit, toppra timing, ruckig tracking and the safety monitor.

Imports neither ``tamp`` nor ``primitives``; heavy modules (pybullet, ompl, toppra, ruckig)
are imported inside the functions that use them.
"""

import logging

logging.getLogger(__name__).addHandler(logging.NullHandler())
