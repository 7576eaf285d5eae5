"""NPZ archives: no pickles, every array's name, dtype, shape and finiteness checked before use.

The archive is read into memory (within ``max_binary_bytes``); each member's header is read first,
so an array that declares more data than the archive holds (a header bomb) is refused before any
allocation, and a truncated or corrupt archive is an :class:`InputProblem`, never a zip traceback.
"""

from __future__ import annotations

import io
import math
import tokenize
import zipfile
import zlib
from dataclasses import dataclass
from pathlib import Path
from typing import Mapping

import numpy as np

from .files import read_bytes
from .limits import LIMITS, Limits
from .problem import InputProblem

_NUMERIC = "biuf"


@dataclass(frozen=True)
class ArraySpec:
    """What one array must be: ``ndim`` (None: any), ``shape`` entries (None: any), text or numbers, finite."""

    ndim: int | None = None
    shape: tuple[int | None, ...] | None = None
    text: bool = False
    finite: bool = True


def read_npz(path: str | Path, what: str, specs: Mapping[str, ArraySpec] | None = None,
             default: ArraySpec = ArraySpec(), limits: Limits = LIMITS) -> dict[str, np.ndarray]:
    """Every array of the archive, checked against ``specs`` (by name; the others against ``default``).

    A name in ``specs`` that the archive lacks is an error."""
    data = read_bytes(path, what, limits.max_binary_bytes)
    specs = dict(specs or {})
    try:
        archive = zipfile.ZipFile(io.BytesIO(data))
        members = archive.infolist()
    except (zipfile.BadZipFile, zipfile.LargeZipFile, ValueError, EOFError, OSError) as exc:
        raise InputProblem(path, None, None, f"the {what} is not a readable NPZ archive ({exc})",
                           "regenerate the file (it is truncated or not an .npz)") from None
    declared = sum(m.file_size for m in members)
    if declared > limits.max_array_bytes:
        raise InputProblem(path, None, None, f"the {what} unpacks to {declared:,} bytes; the limit is {limits.max_array_bytes:,}",
                           "use a smaller archive, or raise TAMP_LIMIT_MAX_ARRAY_BYTES")
    arrays = {}
    with archive:
        for member in members:
            name = member.filename[:-4] if member.filename.endswith(".npy") else member.filename
            arrays[name] = _read_member(path, what, archive, member, name, specs.get(name, default))
    missing = [n for n in specs if n not in arrays]
    if missing:
        raise InputProblem(path, None, None, f"the {what} has no array '{missing[0]}' (it holds {', '.join(sorted(arrays)) or 'none'})",
                           "regenerate the file")
    return arrays


def _read_member(path, what, archive, member, name, spec: ArraySpec) -> np.ndarray:
    def bad(message: str, fix: str = "regenerate the file") -> InputProblem:
        return InputProblem(path, None, None, f"array '{name}' of the {what}: {message}", fix)

    try:
        with archive.open(member) as f:
            version = np.lib.format.read_magic(f)
            shape, fortran, dtype = (np.lib.format.read_array_header_1_0(f) if version == (1, 0)
                                     else np.lib.format.read_array_header_2_0(f))
            if dtype.hasobject:
                raise bad("it holds Python objects (it would need a pickle, which tamp never loads)",
                          "store plain numeric arrays")
            if dtype.kind not in _NUMERIC and not (spec.text and dtype.kind in "US"):
                raise bad(f"dtype {dtype} is not {'text' if spec.text else 'a real number type'}",
                          "store float or integer arrays")
            if math.prod(shape) * dtype.itemsize > member.file_size:
                raise bad(f"its header declares shape {shape} ({math.prod(shape) * dtype.itemsize:,} bytes), "
                          f"more than the {member.file_size:,} bytes stored")
        with archive.open(member) as f:
            array = np.lib.format.read_array(f, allow_pickle=False)
    except InputProblem:
        raise
    except (ValueError, SyntaxError, tokenize.TokenError, OSError, EOFError, zipfile.BadZipFile, zlib.error, RuntimeError,
            NotImplementedError) as exc:  # a mangled header fails numpy's literal parsing in these ways
        raise bad(f"cannot be read ({type(exc).__name__}: {exc})", "regenerate the file (it is truncated or corrupt)") from None
    if spec.ndim is not None and array.ndim != spec.ndim:
        raise bad(f"has {array.ndim} dimensions {array.shape}, expected {spec.ndim}")
    if spec.shape is not None and (len(spec.shape) != array.ndim or
                                   any(s is not None and s != a for s, a in zip(spec.shape, array.shape))):
        want = "(" + ", ".join("*" if s is None else str(s) for s in spec.shape) + ")"
        raise bad(f"has shape {array.shape}, expected {want}")
    if spec.finite and array.dtype.kind == "f" and not np.all(np.isfinite(array)):
        at = tuple(int(i) for i in np.argwhere(~np.isfinite(array))[0])
        raise bad(f"holds NaN or infinite values (first at index {at})", "re-record or drop the bad samples")
    return array
