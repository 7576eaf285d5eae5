"""Resource limits of every reader; the defaults hold far more than any shipped file needs.

Override one with an environment variable ``TAMP_LIMIT_<NAME>`` (e.g. ``TAMP_LIMIT_MAX_TEXT_BYTES=64000000``).
"""

from __future__ import annotations

import os
from dataclasses import dataclass, fields


@dataclass(frozen=True)
class Limits:
    max_text_bytes: int = 8 << 20  # a YAML, JSON or CSV file
    max_binary_bytes: int = 64 << 20  # an NPZ archive on disk
    max_array_bytes: int = 256 << 20  # all arrays of one NPZ, uncompressed
    max_yaml_nodes: int = 200_000  # values of a YAML document once its aliases are expanded
    max_yaml_depth: int = 64  # nested lists / mappings
    max_int_digits: int = 18  # any integer in a text file (|n| < 10**18)
    max_csv_rows: int = 1_000_000
    max_action_bindings: int = 10_000_000  # argument tuples of one symbolic action (objects per parameter, multiplied)

    @classmethod
    def from_environment(cls) -> "Limits":
        values = {}
        for f in fields(cls):
            text = os.environ.get(f"TAMP_LIMIT_{f.name.upper()}")
            if text is not None and text.strip().isdigit():
                values[f.name] = int(text)
        return cls(**values)


LIMITS = Limits.from_environment()
