"""8 writers and 8 readers, 400 rounds, on one cache, one model file and one trace: readers never see a
torn file, writers never collide on a temporary name (each write has a unique one in the target folder)."""

from __future__ import annotations

import multiprocessing as mp
from pathlib import Path

import numpy as np
import pytest

WRITERS, READERS, ROUNDS = 8, 8, 400


def _write(kind: str, path: str, who: int, rounds: int, errors) -> None:
    from primitives.promp import ProMP
    from primitives.persistence import save_model
    from tamp import artifacts

    try:
        for r in range(rounds):
            value = float(who * rounds + r)
            if kind == "model":
                save_model(ProMP(np.full(4, value), np.eye(4), 2, 2, 1e-4, 1.0, 10, ("a", "b")), path)
            elif kind == "cache":
                art = artifacts.Artifact(Path(path), "test cache", "k", "v1")
                artifacts.save(art, artifacts.write_npz({"x": np.full(64, value), "y": np.full(64, value)}))
            else:
                artifacts.write_text_atomic(Path(path), f"{value}\n" * 200)
    except Exception as exc:  # noqa: BLE001 - reported to the parent
        errors.put(f"writer {who}: {type(exc).__name__}: {exc}")


def _read(kind: str, path: str, rounds: int, errors) -> None:
    from primitives.persistence import load_model
    from tamp import artifacts

    seen = 0
    for _ in range(rounds):
        try:
            if kind == "model":
                w = load_model(path).mean_w
                ok = np.all(w == w[0])
            elif kind == "cache":
                a = artifacts.read_npz(("x", "y"))(Path(path))
                ok = np.all(a["x"] == a["x"][0]) and np.all(a["y"] == a["x"][0])
            else:
                lines = Path(path).read_text().splitlines()
                ok = len(lines) == 200 and len(set(lines)) == 1
        except FileNotFoundError:
            continue  # before the first write
        except Exception as exc:  # noqa: BLE001
            errors.put(f"reader: {type(exc).__name__}: {exc}")
            continue
        seen += 1
        if not ok:
            errors.put("reader: a torn file (values of two writes)")


# the default suite: 25 rounds on the model file (save_model once shared one temporary name); -m slow: all, 400 rounds
CASES = [pytest.param(kind, rounds, id=f"{kind}-{rounds}-rounds",
                      marks=() if (kind, rounds) == ("model", 25) else pytest.mark.slow)
         for kind in ("model", "cache", "trace") for rounds in (25, ROUNDS)]


@pytest.mark.parametrize("kind,rounds", CASES)
def test_concurrent_writers_and_readers_see_whole_files(kind, rounds, tmp_path):
    path = str(tmp_path / {"model": "m.npz", "cache": "c.npz", "trace": "t.jsonl"}[kind])
    ctx = mp.get_context("fork")
    errors = ctx.Queue()
    procs = [ctx.Process(target=_write, args=(kind, path, w, rounds, errors)) for w in range(WRITERS)]
    procs += [ctx.Process(target=_read, args=(kind, path, rounds, errors)) for _ in range(READERS)]
    for p in procs:
        p.start()
    for p in procs:
        p.join(120)
    found = []
    while not errors.empty():
        found.append(errors.get())
    assert not found, found[:5]
    assert all(p.exitcode == 0 for p in procs)
    leftovers = [p.name for p in tmp_path.iterdir() if p.name.startswith(".")]
    assert not leftovers, leftovers  # every temporary file was renamed or removed
