"""tamp: hierarchical task-and-motion planning for assistive human-robot interaction."""

import logging

logging.getLogger(__name__).addHandler(logging.NullHandler())

__version__ = "0.1.0"
