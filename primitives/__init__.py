"""Learned motion primitives: TP-HSMM + LQT (seed 002) and cooperative ProMPs (seed 000).

numpy / scipy only; imports neither ``tamp`` nor ``robots``.
"""

import logging

from .checks import PrimitiveError
from .demos import DemoFileError, DemoSet, Demonstration, Frame, load_demos, pose_frame, save_demos, yaw_frame
from .persistence import FORMAT_VERSION, ModelFormatError, load_model, save_model
from .promp import InteractionProMP, ProMP
from .tphsmm import TPHSMM, Layout, Trajectory

logging.getLogger(__name__).addHandler(logging.NullHandler())

__all__ = [
    "PrimitiveError",
    "DemoFileError", "DemoSet", "Demonstration", "Frame", "load_demos", "pose_frame", "save_demos", "yaw_frame",
    "FORMAT_VERSION", "ModelFormatError", "load_model", "save_model",
    "InteractionProMP", "ProMP", "TPHSMM", "Layout", "Trajectory",
]
