"""One store for every learned artefact (fitted primitives, request policies, ...).

An artefact is a payload file (an ``.npz`` of plain arrays, read with ``allow_pickle=False``) and a
JSON sidecar ``<payload>.meta.json`` beside it::

    {"store": 1, "what": "primitive insert_shoe", "version": "tp-hsmm 1", "key": "<16 hex>",
     "sha256": "<hex of the payload bytes>", "bytes": 12345, "meta": {...}}

``key`` is :func:`input_key` of the input data files, the settings that produced the artefact and
the artefact's format ``version``: any change makes the cache stale. ``sha256`` detects a
truncated or edited payload. Both files are written atomically (a temporary file in the same
folder, then ``os.replace``), payload first, so a crash leaves either the old artefact, or a
payload whose checksum does not match its sidecar: detected on the next load and refitted.

Loading never raises for a bad cache: :func:`load` logs a warning naming the reason (missing,
stale, truncated or tampered, unreadable, wrong arrays) and returns ``None`` so the caller refits.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import logging
import os
import tempfile
import zipfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Iterable, Iterator, Mapping, TypeVar

log = logging.getLogger(__name__)

STORE_FORMAT = 1  # the sidecar layout; bump when it changes
T = TypeVar("T")


class ArtifactError(ValueError):
    """A payload that a reader cannot use (wrong or missing arrays, bad values): the cache is refitted."""


@dataclass(frozen=True)
class Artifact:
    """Where an artefact lives and what it must match to be current."""

    path: Path  # the payload
    what: str  # human name, e.g. "primitive insert_shoe" (used in progress lines and warnings)
    key: str  # input_key(...) of the inputs that produce it
    version: str  # the payload's format version (the reader's)

    @property
    def sidecar(self) -> Path:
        return self.path.with_name(self.path.name + ".meta.json")


# ---------------------------------------------------------------------------------- hashing
def input_key(files: Iterable[Path], settings: Any, version: str) -> str:
    """Content hash of the input data ``files`` (names and bytes, in the order given), the
    JSON-able ``settings`` and the format ``version``."""
    h = hashlib.sha256(f"tamp artefact {STORE_FORMAT}/{version}\n".encode())
    for f in files:
        f = Path(f)
        h.update(f.name.encode() + b"\0")
        h.update(hashlib.sha256(f.read_bytes()).digest())
    h.update(json.dumps(_plain(settings), sort_keys=True).encode())
    return h.hexdigest()[:16]


def _plain(v: Any) -> Any:
    if isinstance(v, Mapping):
        return {str(k): _plain(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_plain(x) for x in v]
    return v if isinstance(v, (int, float, bool, str)) or v is None else str(v)


def file_sha256(path: Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for chunk in iter(lambda: f.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


# ---------------------------------------------------------------------------------- atomic writes
@contextlib.contextmanager
def atomic_path(path: Path) -> Iterator[Path]:
    """A temporary path in ``path``'s folder (same suffix) to write to; moved onto ``path`` with
    ``os.replace`` when the block ends without an exception, removed otherwise."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp" + path.suffix)
    os.close(fd)
    try:
        yield Path(tmp)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)  # mkstemp makes 0600; the result is an ordinary file
        os.replace(tmp, path)
    finally:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)


def write_text_atomic(path: Path, text: str) -> Path:
    """Write ``text`` to ``path`` so a reader sees the old file or the whole new one, never a part."""
    with atomic_path(path) as tmp:
        tmp.write_text(text, encoding="utf-8")
    return Path(path)


# ---------------------------------------------------------------------------------- the store
def save(art: Artifact, write: Callable[[Path], Any], meta: Mapping[str, Any] | None = None) -> Path:
    """Write the payload with ``write(tmp_path)`` and its sidecar, both atomically; returns the path."""
    with atomic_path(art.path) as tmp:
        write(tmp)
        side = {"store": STORE_FORMAT, "what": art.what, "version": art.version, "key": art.key,
                "sha256": file_sha256(tmp), "bytes": tmp.stat().st_size, "meta": _plain(dict(meta or {}))}
    write_text_atomic(art.sidecar, json.dumps(side, indent=1) + "\n")
    log.info("cached %s -> %s", art.what, art.path)
    return art.path


def read_sidecar(art: Artifact) -> dict | None:
    try:
        side = json.loads(art.sidecar.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    return side if isinstance(side, dict) else None


def problem(art: Artifact) -> str | None:
    """Why the cached artefact cannot be used (``None``: it is current). Checks the files only:
    a payload the reader rejects is reported by :func:`load`."""
    if not art.path.is_file():
        return "no cache"
    side = read_sidecar(art)
    if side is None:
        return "no readable metadata beside the cache"
    if side.get("store") != STORE_FORMAT or side.get("version") != art.version:
        return f"cache format {side.get('version')!r} is not the current {art.version!r}"
    if side.get("key") != art.key:
        return "stale: its inputs or settings changed"
    try:
        if art.path.stat().st_size != side.get("bytes") or file_sha256(art.path) != side.get("sha256"):
            return "truncated or modified: its checksum does not match"
    except OSError as exc:
        return f"unreadable ({exc})"
    return None


def load(art: Artifact, read: Callable[[Path], T], say: Callable[[str], None] | None = None) -> T | None:
    """The artefact read by ``read(path)`` when it is current and readable, else ``None`` after a
    warning (and ``say(line)``) saying why: the caller then refits and calls :func:`save`."""
    why = problem(art)
    if why is None:
        try:
            return read(art.path)
        except (ArtifactError, OSError, ValueError, KeyError, IndexError, TypeError, EOFError,
                zipfile.BadZipFile) as exc:
            why = f"unreadable ({type(exc).__name__}: {exc})"
    line = f"{art.what}: {why} ({art.path.name}); refitting"
    if art.path.exists() or art.sidecar.exists():
        log.warning(line)
    else:
        log.info(line)
    if say is not None:
        say(line)
    return None


def remove(art: Artifact) -> None:
    for p in (art.path, art.sidecar):
        with contextlib.suppress(FileNotFoundError):
            p.unlink()


# ---------------------------------------------------------------------------------- npz payloads
def write_npz(arrays: Mapping[str, Any]) -> Callable[[Path], None]:
    """A ``write`` for :func:`save`: the arrays, compressed, no pickles (object arrays are refused)."""
    import numpy as np

    def write(tmp: Path) -> None:
        plain = {k: np.asarray(v) for k, v in arrays.items()}
        bad = [k for k, v in plain.items() if v.dtype == object]
        if bad:
            raise TypeError(f"array {bad[0]!r} would need a pickle")
        with open(tmp, "wb") as f:
            np.savez_compressed(f, **plain)

    return write


def read_npz(keys: Iterable[str] = ()) -> Callable[[Path], dict]:
    """A ``read`` for :func:`load`: every array of the file through :func:`safeio.read_npz` (no pickles,
    headers, dtypes and finiteness checked); the ``keys`` must all be there, else :class:`ArtifactError`."""
    from safeio import ArraySpec, InputProblem
    from safeio import read_npz as safe_read_npz

    need = tuple(keys)

    def read(path: Path) -> dict:
        try:
            arrays = safe_read_npz(path, "cache", default=ArraySpec(text=True))
        except InputProblem as exc:
            raise ArtifactError(exc.message) from None
        missing = [k for k in need if k not in arrays]
        if missing:
            raise ArtifactError(f"the cache has no array {missing[0]!r}")
        return arrays

    return read
