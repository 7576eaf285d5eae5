"""The one safe way tamp, robots and primitives read a file: bounded, plain data, precise errors.

Every reader here refuses what a hostile or broken file could do to the process (a FIFO that
blocks, a device that never ends, an alias bomb, nesting deep enough to overflow the stack, a
number too large to convert, a pickle, an archive header that asks for terabytes) and raises
:class:`InputProblem` naming the file, the line and column (or the array / row) and a fix.

This package imports nothing of ``tamp``, ``robots`` or ``primitives`` so all three can use it;
each turns an :class:`InputProblem` into its own error type with the same fields.
"""

from .files import read_bytes, read_text
from .limits import LIMITS, Limits
from .paths import confined
from .problem import InputProblem
from .tabular import read_csv, read_json
from .npz import ArraySpec, read_npz
from .yamlcore import PlainLoader, load_yaml_text

__all__ = ["ArraySpec", "InputProblem", "LIMITS", "Limits", "PlainLoader", "confined", "load_yaml_text",
           "read_bytes", "read_csv", "read_json", "read_npz", "read_text"]
