"""Pictures of demonstrations, learned states and reproductions (matplotlib imported only here, lazily)."""

from __future__ import annotations

from pathlib import Path
from typing import Sequence

import numpy as np

from .demos import DemoSet, Frame
from .promp import InteractionProMP
from .tphsmm import TPHSMM

VIEWS = (((0, 1), "top view", "x [m]", "y [m]"), ((0, 2), "side view", "x [m]", "z [m]"))


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _save(plt, fig, path: Path) -> Path:
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def _ellipse(ax, mean: np.ndarray, cov: np.ndarray, color, n_std: float = 2.0) -> None:
    vals, vecs = np.linalg.eigh(cov)
    ang = np.linspace(0, 2 * np.pi, 60)
    pts = mean[:, None] + n_std * vecs @ (np.sqrt(np.maximum(vals, 0))[:, None] * np.vstack([np.cos(ang), np.sin(ang)]))
    ax.fill(pts[0], pts[1], color=color, alpha=0.25, lw=0)
    ax.plot(pts[0], pts[1], color=color, lw=1.2)


def _frame_marker(ax, f: Frame, dims, color, label=None, scale: float = 0.05) -> None:
    o = f.b[list(dims)]
    ax.plot(*o, marker="o", color=color, ms=5, label=label)
    axis = f.A[list(dims), 0][:2] * scale
    ax.arrow(o[0], o[1], axis[0], axis[1], color=color, width=0.0015, length_includes_head=True)


def _pos_dims(demos: DemoSet) -> int:
    blk = demos.block("position")
    return (blk.stop - blk.start) if blk is not None else demos.dim


def plot_demos(demos: DemoSet, path: Path, title: str) -> Path:
    plt = _plt()
    n = _pos_dims(demos)
    views = VIEWS if n >= 3 else VIEWS[:1]
    fig, axes = plt.subplots(1, len(views), figsize=(6 * len(views), 5), squeeze=False)
    colors = plt.cm.tab10(np.arange(len(demos)) % 10)
    for ax, (dims, name, xl, yl) in zip(axes[0], views):
        for i, d in enumerate(demos):
            ax.plot(d.x[:, dims[0]], d.x[:, dims[1]], color=colors[i], lw=1.2)
            ax.plot(d.x[0, dims[0]], d.x[0, dims[1]], "o", color=colors[i], ms=4)
            for j, f in enumerate(d.frames):
                _frame_marker(ax, Frame(f.A[:n, :n], f.b[:n]), dims, "k" if j else "grey")
        ax.set(title=f"{title}: demonstrations ({name})", xlabel=xl, ylabel=yl)
        ax.set_aspect("equal", adjustable="datalim")
        ax.grid(alpha=0.3)
    axes[0][0].plot([], [], "o", color="grey", label="start frame")
    axes[0][0].plot([], [], "o", color="k", label="target frame (arrow: x axis)")
    axes[0][0].legend(loc="best", fontsize=8)
    return _save(plt, fig, path)


def plot_states(model: TPHSMM, demos: DemoSet, path: Path, title: str) -> Path:
    """Demonstrations seen from each frame with the states' 2-sigma ellipses."""
    plt = _plt()
    n = model.layout.n_pos
    views = VIEWS if n >= 3 else VIEWS[:1]
    P = model.params.n_frames
    fig, axes = plt.subplots(len(views), P, figsize=(5.5 * P, 4.5 * len(views)), squeeze=False)
    colors = plt.cm.viridis(np.linspace(0, 0.9, model.n_states))
    names = demos.frame_names
    for j in range(P):
        for r, (dims, vname, xl, yl) in enumerate(views):
            ax = axes[r][j]
            for d in demos:
                loc = d.local()[j]
                ax.plot(loc[:, dims[0]], loc[:, dims[1]], color="0.6", lw=0.8)
            for k in range(model.n_states):
                dd = list(dims)
                _ellipse(ax, model.params.mu[k, j, dd], model.params.sigma[k, j][np.ix_(dd, dd)], colors[k])
                ax.text(*model.params.mu[k, j, dd], str(k), fontsize=8, ha="center", va="center")
            ax.set(title=f"{title}: states in frame '{names[j]}' ({vname})", xlabel=xl.replace("[m]", "(local) [m]"),
                   ylabel=yl.replace("[m]", "(local) [m]"))
            ax.set_aspect("equal", adjustable="datalim")
            ax.grid(alpha=0.3)
    return _save(plt, fig, path)


def new_frames(demos: DemoSet, rng: np.random.Generator, n: int) -> list[tuple[list[Frame], np.ndarray]]:
    """Task parameters not in the demonstrations: a demo's frames moved by up to 5 cm and 0.3 rad."""
    out = []
    npos = _pos_dims(demos)
    for _ in range(n):
        d = demos[int(rng.integers(len(demos)))]
        frames = []
        shift = np.zeros(d.dim)
        for j, f in enumerate(d.frames):
            yaw = rng.uniform(-0.3, 0.3) if j else 0.0  # the start frame keeps world-aligned axes
            c, s = np.cos(yaw), np.sin(yaw)
            Rz = np.eye(npos)
            Rz[:2, :2] = [[c, -s], [s, c]]
            R = np.kron(np.eye(d.dim // npos), Rz) if d.dim % npos == 0 else np.eye(d.dim)
            shift[:npos] = rng.uniform(-0.05, 0.05, npos)
            frames.append(Frame(R @ f.A, f.b + shift))
        out.append((frames, frames[0].b[:npos].copy()))
    return out


def plot_reproductions(model: TPHSMM, demos: DemoSet, path: Path, title: str, rng: np.random.Generator,
                       factors: Sequence[float] = (0.6, 1.0, 1.6)) -> Path:
    plt = _plt()
    n = model.layout.n_pos
    views = VIEWS if n >= 3 else VIEWS[:1]
    cases = new_frames(demos, rng, 4)
    fig, axes = plt.subplots(1, len(views) + 1, figsize=(5.5 * (len(views) + 1), 4.8), squeeze=False)
    colors = plt.cm.tab10(np.arange(len(cases)))
    for c, (frames, start) in enumerate(cases):
        tr = model.generate(frames, start)
        for ax, (dims, vname, xl, yl) in zip(axes[0], views):
            ax.plot(tr.x[:, dims[0]], tr.x[:, dims[1]], color=colors[c], lw=1.6)
            ax.plot(*tr.x[0, list(dims)], "o", color=colors[c], ms=4)
            _frame_marker(ax, Frame(frames[-1].A[:n, :n], frames[-1].b[:n]), dims, colors[c])
    for ax, (dims, vname, xl, yl) in zip(axes[0], views):
        ax.set(title=f"{title}: reproductions in new frames ({vname})", xlabel=xl, ylabel=yl)
        ax.set_aspect("equal", adjustable="datalim")
        ax.grid(alpha=0.3)
    ax = axes[0][-1]
    frames, start = cases[0]
    for f, ls in zip(factors, ("-", "--", ":")):
        tr = model.generate(frames, start, duration_scale=f)
        ax.plot(tr.t, np.linalg.norm(tr.dx, axis=1), ls, lw=1.6, label=f"duration x{f:g} ({tr.duration:.2f} s)")
    ax.set(title=f"{title}: speed levels (same path)", xlabel="time [s]", ylabel="speed [m/s]")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    return _save(plt, fig, path)


def plot_interaction(model: InteractionProMP, demos: DemoSet, path: Path, title: str) -> Path:
    """Robot paths of the demos, and the distribution conditioned on a few persons' poses."""
    plt = _plt()
    ctrl = list(model.controlled)
    obs = list(model.observed)
    fig, axes = plt.subplots(1, 3, figsize=(16, 4.8))
    for ax, (dims, vname, xl, yl) in zip(axes[:2], VIEWS):
        for d in demos:
            ax.plot(d.x[:, ctrl[dims[0]]], d.x[:, ctrl[dims[1]]], color="0.7", lw=0.8)
        for i, d in enumerate(list(demos)[:4]):
            cond = model.condition(None, d.x[0, obs], 0.0)
            m = cond.mean_trajectory(d.n_steps)
            col = plt.cm.tab10(i)
            ax.plot(m[:, dims[0]], m[:, dims[1]], color=col, lw=2, label=f"conditioned on person {i}")
            arm = d.x[0, obs].reshape(-1, 3)
            ax.plot(arm[:, dims[0]], arm[:, dims[1]], "o-", color=col, ms=5, lw=3, alpha=0.5)
        ax.set(title=f"{title}: robot path given the arm ({vname})", xlabel=xl, ylabel=yl)
        ax.set_aspect("equal", adjustable="datalim")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7, loc="best")
    ax = axes[2]
    d = demos[0]
    mean, cov = model.condition(None, d.x[0, obs], 0.0).robot_distribution(d.n_steps)
    ph = np.linspace(0, 1, d.n_steps)
    for a, name in enumerate("xyz"):
        sd = np.sqrt(np.maximum(cov[:, a, a], 0))
        ax.plot(ph, mean[:, a], label=f"{name} (mean, 2 sd band)")
        ax.fill_between(ph, mean[:, a] - 2 * sd, mean[:, a] + 2 * sd, alpha=0.25)
        ax.plot(ph, d.x[:, ctrl[a]], "k:", lw=1)
    ax.set(title=f"{title}: conditioned distribution (dotted: demo)", xlabel="phase", ylabel="position [m]")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    return _save(plt, fig, path)


def plot_primitive(model, demos: DemoSet, out_dir: Path, name: str, seed: int = 0) -> list[Path]:
    """All pictures of one primitive; returns the PNG paths."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    paths = []
    if isinstance(model, TPHSMM):
        paths.append(plot_demos(demos, out_dir / f"{name}_demos.png", name))
        paths.append(plot_states(model, demos, out_dir / f"{name}_states.png", name))
        paths.append(plot_reproductions(model, demos, out_dir / f"{name}_reproductions.png", name,
                                        np.random.default_rng(seed)))
    elif isinstance(model, InteractionProMP):
        paths.append(plot_interaction(model, demos, out_dir / f"{name}_promp.png", name))
    return paths
