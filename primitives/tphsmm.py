"""TP-HSMM motion primitive: TP-GMM states + HSMM timing + LQT synthesis (seed 002, sec. IV).

The generated :class:`Trajectory` is the executable reference: per sample ``t`` (s), position
``x`` and velocity ``dx`` in the world, and, for a model with an ``orientation`` block (demos with
``fields: {position: 3, velocity: 3, orientation: 4}``), ``q``: the tool's orientation per sample as
a unit quaternion (w, x, y, z), renormalised after tracking, without sign jumps. Frames may be given
at the position's size (``Frame(R, origin)``, or lifted position + velocity ones such as
``yaw_frame(p, yaw, 6)``): the model lifts them to its state, so the quaternion block turns with R
(local q = q_R^-1 * q); ``start`` may be the position, position + velocity, or the full state with
the current quaternion.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass
from typing import Callable, Sequence

import numpy as np
from scipy.special import gammaincinv, logsumexp

from . import checks
from .checks import PrimitiveError
from .demos import DemoSet, Demonstration, Frame
from .hsmm import DurationModel, forward_variable, learn_durations, resume_sequence, state_sequence, time_in_state
from .lqt import integrator, lqt_riccati
from .quaternions import align_views, continuous_references, lift_pose_frame
from .demos import frame_arrays
from .tpgmm import TPGMMParams, combine_frames, combine_frames_per_step, fit_tpgmm, gauss_logpdf, state_logpdf

log = logging.getLogger(__name__)


@dataclass(frozen=True, eq=False)
class Trajectory:
    """A generated motion: time (T,), position (T, n), velocity (T, n), extra dims (T, e) e.g. quaternion."""

    t: np.ndarray
    x: np.ndarray
    dx: np.ndarray
    q: np.ndarray | None = None
    states: np.ndarray | None = None  # HSMM state per step

    @property
    def duration(self) -> float:
        return float(self.t[-1] - self.t[0])


@dataclass(frozen=True)
class Layout:
    """How the D model dimensions split: [position n_pos, (velocity n_pos), extra n_extra]."""

    n_pos: int
    has_velocity: bool
    n_extra: int = 0
    orientation: bool = False  # the extra dims are a unit quaternion (w, x, y, z)

    @property
    def dim(self) -> int:
        return self.n_pos * (2 if self.has_velocity else 1) + self.n_extra

    @property
    def quaternion(self) -> slice | None:
        """The columns of the unit-quaternion block (None without orientation)."""
        return slice(self.dim - 4, self.dim) if self.orientation else None

    def lift(self, frame: Frame) -> Frame:
        """A frame of the position's size (or position + velocity) acting on the whole state."""
        return lift_pose_frame(frame, self.n_pos, self.has_velocity, self.n_extra, self.orientation)


def layout_of(demos: DemoSet | Sequence[Demonstration], n_pos: int | None = None) -> Layout:
    """Layout from the DemoSet's fields, else ``n_pos``, else a guess (velocity = derivative of position)."""
    D = demos[0].dim
    if isinstance(demos, DemoSet) and demos.block("position") is not None:
        pos, vel = demos.block("position"), demos.block("velocity")
        if pos.start != 0 or (vel is not None and (vel.start != pos.stop or vel.stop - vel.start != pos.stop)):
            raise ValueError("fields must start with position, then velocity of the same size, then other blocks")
        n = pos.stop
        extra = D - n * (2 if vel is not None else 1)
        ori = demos.block("orientation")
        is_quat = ori is not None and extra == 4 and ori.stop - ori.start == 4
        return Layout(n, vel is not None, extra, is_quat)
    if n_pos is not None:
        has_vel = 2 * n_pos <= D and n_pos != D
        return Layout(n_pos, has_vel, D - n_pos * (2 if has_vel else 1))
    if D % 2 == 0:  # guess: is the second half the time derivative of the first?
        d = demos[0]
        h = D // 2
        grad = np.gradient(d.x[:, :h], d.t, axis=0)
        num = np.sum(grad * d.x[:, h:])
        den = np.linalg.norm(grad) * np.linalg.norm(d.x[:, h:]) + 1e-12
        if num / den > 0.9:
            return Layout(h, True)
    return Layout(D, False)


# in a regenerated rest (generate_online), the last sample's precision counts this many times (models
# with velocity, whose final state is the demos' rest point; a position-only state's mean is its
# segment's average): the motion ends there. A finite-horizon LQT that starts off the path (after a
# frame moved) otherwise stops where keeping the demonstrated end velocity (at rest, tight) is cheaper
# than closing the gap: 4-8 mm (2.5 sigma) off for the shoe approach after the foot moved. A nominal
# motion starts on its path and is left as learned (weighting its end too moved it by 0.2 mm and
# sharpened its last samples enough that a workbench descent after it was no longer time-parameterisable)
END_WEIGHT = 1e3
# a regenerated rest that starts outside its HSMM state's 99 % position region (a frame moved: the tool is
# where the demonstrations never were) scales the velocity precision by q / d^2 (d: the position's
# Mahalanobis distance, q the chi-square quantile of OFF_PATH_LEVEL): the demonstrated velocity was
# learned on the distribution, and holding it off the distribution made the LQT close the 4.5 cm gap
# of the shoe approach over 0.6 s (velocity std 0.3-1 cm/s there). On its path a tool is not that far
# off, so a nominal regeneration is left as learned.
OFF_PATH_LEVEL = 0.99
COV_FLOOR = 1e-12  # (1 um)^2; the shipped sets' smallest reference eigenvalue is 4e-10


def _precision(cov: np.ndarray) -> np.ndarray:
    """Inverse covariances with their eigenvalues floored at ``COV_FLOOR``: the product of Gaussians of
    noise-free demonstrations can be singular in a direction, round-off then makes its eigenvalue
    negative, and an indefinite precision makes the LQT's cost unbounded (the motion runs away)."""
    w, V = np.linalg.eigh(cov)
    w = np.maximum(w, COV_FLOOR)
    return np.einsum("...ij,...j,...kj->...ik", V, 1.0 / w, V)


class TPHSMM:
    """Task-parameterised hidden semi-Markov model with LQT reproduction.

    ``fit(demos)`` runs EM over all frames jointly, decodes each demonstration's state
    sequence and learns the duration model. ``generate(frames, start)`` combines the frames
    by a product of Gaussians, draws the state sequence from the durations (scaled by
    ``duration_scale`` for speed) and tracks it with LQT.
    """

    kind = "tp-hsmm"

    def __init__(self, n_states: int = 6, reg: float = 1e-4, init: str = "time", control_weight: float = 1e-2,
                 max_iter: int = 200, tol: float = 1e-4, n_pos: int | None = None, seed: int = 0):
        if isinstance(n_states, bool) or not isinstance(n_states, (int, np.integer)) or n_states < 1:
            raise PrimitiveError(f"must be an integer >= 1, got {n_states!r}", "n_states", "pass e.g. n_states=6")
        self.n_states, self.reg, self.init, self.control_weight = int(n_states), float(reg), init, float(control_weight)
        self.max_iter, self.tol, self.n_pos, self.seed = int(max_iter), float(tol), n_pos, int(seed)
        self.params: TPGMMParams | None = None
        self.durations: DurationModel | None = None
        self.layout: Layout | None = None
        self.dt: float = 0.01
        self.frame_names: tuple[str, ...] = ()
        self.scale: tuple[float, float] = (1.0, 1.0)  # motion size L and duration T of the demos

    def hyper(self) -> dict:
        return {"n_states": self.n_states, "reg": self.reg, "init": self.init, "control_weight": self.control_weight,
                "max_iter": self.max_iter, "tol": self.tol, "n_pos": self.n_pos, "seed": self.seed}

    # ------------------------------------------------------------------ learning
    def fit(self, demos: DemoSet | Sequence[Demonstration],
            progress: Callable[[int, int], None] | None = None) -> "TPHSMM":
        """EM over all frames jointly; ``progress(iteration, max_iter)`` is called after every EM
        iteration (a long fit can say how far it is)."""
        if len(demos) and demos[0].n_frames == 0:
            raise PrimitiveError("a TP-HSMM needs at least one task frame per demonstration", "demos",
                                 "record the task frames (e.g. start and target) with the demonstrations")
        checks.demonstrations(demos, self.n_states)
        self.layout = layout_of(demos, self.n_pos)
        if isinstance(demos, DemoSet):
            self.frame_names = demos.frame_names
        views = [d.local() for d in demos]  # each (P, T, D)
        if self.layout.orientation:
            views = align_views(views, self.layout.quaternion)
        starts = np.cumsum([0] + [v.shape[1] for v in views[:-1]])
        Xl = np.concatenate(views, axis=1)
        self.dt = float(np.median([d.dt for d in demos]))
        n = self.layout.n_pos
        size = np.mean([np.sqrt(np.mean(np.sum((d.x[:, :n] - d.x[:, :n].mean(0)) ** 2, axis=1))) for d in demos])
        self.scale = (float(max(size, 1e-12)), float(np.median([d.t[-1] - d.t[0] for d in demos])))
        self.params = fit_tpgmm(Xl, starts, self.n_states, self.reg, self.init, self.max_iter, self.tol,
                                np.random.default_rng(self.seed), progress)
        seqs = self._decode(views)
        self.durations = learn_durations(seqs, self.n_states)
        return self

    def _decode(self, views: list[np.ndarray]) -> list[np.ndarray]:
        """Viterbi state sequence per demonstration under an HMM whose transitions come from the
        responsibilities (so a one-sample flicker does not count as a state visit)."""
        K = self.n_states
        logb = [state_logpdf(v, self.params.mu, self.params.sigma) for v in views]  # (K, T)
        hard = [np.argmax(lb, axis=0) for lb in logb]
        counts = np.full((K, K), 1e-3)
        for h in hard:
            np.add.at(counts, (h[:-1], h[1:]), 1.0)
        logA = np.log(counts / counts.sum(axis=1, keepdims=True))
        out = []
        for lb in logb:
            T = lb.shape[1]
            delta = np.log(np.full(K, 1.0 / K)) + lb[:, 0]
            back = np.zeros((T, K), dtype=int)
            for t in range(1, T):
                cand = delta[:, None] + logA
                back[t] = np.argmax(cand, axis=0)
                delta = cand[back[t], np.arange(K)] + lb[:, t]
            seq = np.empty(T, dtype=int)
            seq[-1] = int(np.argmax(delta))
            for t in range(T - 1, 0, -1):
                seq[t - 1] = back[t, seq[t]]
            out.append(seq)
        return out

    # ------------------------------------------------------------------ synthesis
    def _check_fitted(self) -> None:
        if self.params is None or self.durations is None:
            raise RuntimeError("TPHSMM is not fitted: call fit(demos) or load_model(path)")

    def state_gaussians(self, frames: Sequence[Frame], duration_scale: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
        """Per-state world Gaussians for these frames; velocities scaled by 1 / duration_scale so
        the slower motion follows the same path."""
        self._check_fitted()
        mean, cov = combine_frames(self.params, [self.layout.lift(f) for f in frames], self.layout.quaternion)
        return self._speed(mean, cov, duration_scale)

    def _speed(self, mean: np.ndarray, cov: np.ndarray, duration_scale: float) -> tuple[np.ndarray, np.ndarray]:
        lay = self.layout
        if lay.has_velocity and duration_scale != 1.0:
            v = slice(lay.n_pos, 2 * lay.n_pos)
            s = np.ones(lay.dim)
            s[v] = 1.0 / duration_scale
            mean = mean * s
            cov = cov * np.outer(s, s)
        return mean, cov

    def _timing(self, duration_scale: float, dt: float | None) -> tuple[DurationModel, float]:
        dt = self.dt if dt is None else float(dt)
        return self.durations.scaled(duration_scale * self.dt / dt), dt

    def _initial_state(self, start: np.ndarray, first_mean: np.ndarray, argument: str = "start") -> np.ndarray:
        """Integrator state [pos, vel, extra] from a position, position + velocity, the model's state
        layout, or the full integrator state. Missing velocity starts at zero and missing extra dims
        (orientation) at the first reference's mean; a quaternion is put in the references' hemisphere."""
        lay = self.layout
        start = checks.finite_array(start, argument, (None,), "pass the current tool state as finite numbers")
        n, e = lay.n_pos, lay.n_extra
        x0 = np.zeros(2 * n + e)
        x0[2 * n:] = first_mean[lay.dim - e:]
        sizes = {n: (n, 0), 2 * n + e: (2 * n, e), lay.dim: (lay.dim - e, e)}
        if e and lay.has_velocity:
            sizes.setdefault(2 * n, (2 * n, 0))
        if start.shape[0] not in sizes:
            raise PrimitiveError(f"has {start.shape[0]} values; the model's state is position ({n}), "
                                 f"{'position + velocity (' + str(2 * n) + '), ' if lay.has_velocity else ''}"
                                 f"or the full state ({lay.dim})", argument, "pass the tool position or its full state")
        head, extra = sizes[start.shape[0]]
        if head == lay.dim - e and not lay.has_velocity:
            x0[:n] = start[:n]
        else:
            x0[:head] = start[:head]
        if extra:
            x0[2 * n:] = start[head:head + extra]
            if lay.orientation and x0[2 * n:] @ first_mean[lay.dim - e:] < 0:
                x0[2 * n:] *= -1.0  # the same rotation, on the side of the references
        return x0

    def _check_call(self, frames: Sequence, duration_scale: float, dt: float | None, n_steps: int | None) -> None:
        checks.frames(frames, self.params.n_frames)
        checks.positive(duration_scale, "duration_scale", "pass the speed's duration factor, e.g. 1.0")
        if dt is not None:
            checks.positive(dt, "dt", "pass the control period in seconds, e.g. 0.01")
        if n_steps is not None and (isinstance(n_steps, bool) or not isinstance(n_steps, (int, np.integer)) or n_steps < 2):
            raise PrimitiveError(f"must be an integer >= 2, got {n_steps!r}", "n_steps", "pass None for the learned duration")

    def _references(self, frames, seq: np.ndarray, duration_scale: float) -> tuple[np.ndarray, np.ndarray]:
        """Per-step reference means (T, D) and precisions (T, D, D). ``frames``: P constant
        :class:`Frame` s, or per frame a pair (A (T, D, D), b (T, D)) for moving task parameters."""
        lay = self.layout
        if all(isinstance(f, Frame) for f in frames):
            mean, cov = self.state_gaussians(frames, duration_scale)
            mean, prec = mean[seq], _precision(cov)[seq]
        else:
            A, b = frame_arrays([self._lift_moving(f) for f in frames], seq.shape[0], lay.dim)
            mean, cov = combine_frames_per_step(self.params, A, b, seq, lay.quaternion)
            mean, cov = self._speed(mean, cov, duration_scale)
            prec = _precision(cov)
        return continuous_references(mean, prec, lay.quaternion) if lay.orientation else (mean, prec)

    def _lift_moving(self, frame):
        """A constant Frame, or per-step (A (T, d, d), b (T, d)), lifted to the model's state."""
        if isinstance(frame, Frame):
            return self.layout.lift(frame)
        A, b = np.asarray(frame[0], dtype=float), np.asarray(frame[1], dtype=float)
        if A.ndim == 2:
            return self.layout.lift(Frame(A, b))
        lifted = [self.layout.lift(Frame(a, bb)) for a, bb in zip(A, b)]
        return np.stack([f.A for f in lifted]), np.stack([f.b for f in lifted])

    def _steps(self, frames, n_steps: int | None, dm: DurationModel) -> int:
        if n_steps:
            return int(n_steps)
        moving = [f for f in frames if not isinstance(f, Frame)]
        return int(np.asarray(moving[0][1]).shape[0]) if moving else dm.expected_steps()

    def _track(self, seq: np.ndarray, mean: np.ndarray, prec: np.ndarray, x0: np.ndarray, dt: float,
               t0: float = 0.0, duration_scale: float = 1.0, end_weight: float = 1.0) -> Trajectory:
        """LQT along per-step references ``mean`` (T, D) with precisions ``prec`` (T, D, D); with velocity
        in the state, the last sample's precision is multiplied by ``end_weight``."""
        lay = self.layout
        # a quaternion is tracked with its rate in the state (starting at rest): the orientation then
        # turns with a continuous angular velocity, which the arm's joints can follow
        sys = integrator(lay.n_pos, dt, lay.has_velocity, lay.n_extra, extra_rates=lay.orientation)
        if lay.orientation:
            x0 = np.concatenate([x0, np.zeros(lay.n_extra)])
        # accelerations scale with 1 / duration_scale^2: weighting them by duration_scale^4 keeps the
        # tracking / effort trade-off, hence the path, the same at every speed
        if lay.has_velocity and end_weight != 1.0:  # the final state's mean is where the demos come to rest
            prec = prec.copy()
            prec[-1] = prec[-1] * end_weight
        xs, _ = lqt_riccati(sys, mean, prec, self.effort_weight(duration_scale), x0)
        n = lay.n_pos
        q = xs[:, 2 * n:2 * n + lay.n_extra] if lay.n_extra else None
        if q is not None and lay.orientation:  # tracked component-wise, handed out as unit quaternions
            q = q / np.linalg.norm(q, axis=1, keepdims=True)
        t = t0 + dt * np.arange(seq.shape[0])
        return Trajectory(t, xs[:, :n].copy(), xs[:, n:2 * n].copy(), q, seq)

    def effort_weight(self, duration_scale: float = 1.0) -> float:
        """The LQT control weight R: ``control_weight`` is relative to the demonstrations' motion size L
        and duration T (R = control_weight * T^4 / L^2, so the effort term is unit-free: accelerations
        scale as L / T^2), times duration_scale^4 so the path is the same at every speed."""
        size, duration = self.scale
        return self.control_weight * (duration * duration_scale) ** 4 / size ** 2

    def generate(self, frames: Sequence[Frame], start: np.ndarray, duration_scale: float = 1.0,
                 n_steps: int | None = None, dt: float | None = None) -> Trajectory:
        """A motion for new task frames from ``start`` (position or full state).

        ``frames``: one :class:`Frame` per model frame, or per frame a pair (A (T, D, D), b (T, D))
        of moving task parameters (the product of Gaussians is then taken at every step).

        ``duration_scale`` multiplies the duration means and stds (speed level); ``n_steps``
        defaults to the expected duration of the most likely state path.
        """
        self._check_fitted()
        self._check_call(frames, duration_scale, dt, n_steps)
        dm, dt = self._timing(duration_scale, dt)
        seq = state_sequence(dm, self._steps(frames, n_steps, dm))
        mean, prec = self._references(frames, seq, duration_scale)
        return self._track(seq, mean, prec, self._initial_state(start, mean[0]), dt, duration_scale=duration_scale)

    def generate_online(self, frames: Sequence[Frame], current: np.ndarray, elapsed: float,
                        duration_scale: float = 1.0, n_steps: int | None = None, dt: float | None = None,
                        on_schedule: bool = False) -> Trajectory:
        """The rest of a motion that started ``elapsed`` seconds ago, from the current state, for the
        (possibly moved) frames. The current HSMM state is re-estimated from the duration model's
        forward variable at the elapsed step and the likelihood of the current state; the time
        already spent in it gives the residual duration, and the sequence continues from there
        (so a motion that was held up resumes where it is, not where the clock says).

        ``on_schedule``: the caller knows the motion kept to its timing (it executed the reference on
        its own clock), so the state comes from the forward variable alone and the rest keeps the
        schedule ``generate`` planned (the same state sequence from the elapsed step on, so the learned
        duration holds however often the rest is regenerated). The likelihood of one
        sample under the states' full Gaussians is overconfident (log-likelihood gaps of hundreds
        against a prior's few units): a tool exactly on its reference just past a state boundary is
        judged to be in the state before, and after a moved frame the rest ran 0.4 s over the
        learned duration (shoe approach, foot moved 5 cm and turned 20 degrees half-way).

        A current position outside its state's 99 % region (``OFF_PATH_LEVEL``) weakens the velocity
        precision of the rest, so the gap a moved frame left is closed by position, not at the
        demonstrated velocity."""
        self._check_fitted()
        self._check_call(frames, duration_scale, dt, n_steps)
        elapsed = float(checks.finite_array(elapsed, "elapsed", (), "pass the seconds since the motion started"))
        if elapsed < 0:
            raise PrimitiveError(f"must be >= 0, got {elapsed:g}", "elapsed", "pass the seconds since the motion started")
        dm, dt = self._timing(duration_scale, dt)
        k = max(0, int(round(elapsed / dt)))
        prior = forward_variable(dm, k + 1)[k]
        mean, cov = self.state_gaussians([f if isinstance(f, Frame) else Frame(np.asarray(f[0])[0], np.asarray(f[1])[0])
                                          for f in frames], duration_scale)
        x = self._initial_state(current, mean[int(np.argmax(prior))], "current")
        lay = self.layout
        y = np.concatenate([x[:lay.n_pos], x[lay.n_pos:2 * lay.n_pos] if lay.has_velocity else [], x[2 * lay.n_pos:]])
        loglik = np.array([gauss_logpdf(y[None], mean[i], cov[i])[0] for i in range(self.n_states)])
        post = np.log(prior + 1e-12) + (0.0 if on_schedule else loglik)
        state = int(np.argmax(post))
        moving = [f for f in frames if not isinstance(f, Frame)]
        rest = int(n_steps) - k if n_steps else (int(np.asarray(moving[0][1]).shape[0]) if moving else None)
        if on_schedule:
            # the tail of the schedule ``generate`` executed, so regenerating never moves the planned end: the
            # residual duration given the time spent, E[D - s | D > s], exceeds the nominal remainder near a
            # state's mean end (it moved insert_shoe's planned end by a few hundredths of a second per regeneration)
            total = k + rest if rest is not None else dm.expected_steps()
            seq = state_sequence(dm, max(total, k + 2))[k:]
            state = int(seq[0])
        else:
            spent = time_in_state(dm, k, state) if prior[state] > 1e-6 else 0
            seq = resume_sequence(dm, state, spent, rest)
        ref_mean, ref_prec = self._references(frames, seq, duration_scale)
        ref_prec = self._off_path(ref_prec, x, mean[state], cov[state])
        return self._track(seq, ref_mean, ref_prec, x, dt, t0=k * dt, duration_scale=duration_scale, end_weight=END_WEIGHT)

    def _off_path(self, prec: np.ndarray, x: np.ndarray, mean: np.ndarray, cov: np.ndarray) -> np.ndarray:
        """``prec`` (T, D, D) with the velocity block scaled by q / d^2 when the tool's position ``x`` is
        outside the current state's (``mean``, ``cov``) OFF_PATH_LEVEL region (d^2 > q)."""
        lay = self.layout
        n = lay.n_pos
        if not lay.has_velocity:
            return prec
        delta = x[:n] - mean[:n]
        d2 = float(delta @ np.linalg.solve(cov[:n, :n], delta))
        limit = 2.0 * float(gammaincinv(n / 2.0, OFF_PATH_LEVEL))  # the chi-square quantile, n degrees of freedom
        if d2 <= limit:
            return prec
        s = np.ones(lay.dim)
        s[n:2 * n] = np.sqrt(limit / d2)
        return prec * np.outer(s, s)

    def log_likelihood(self, demo: Demonstration) -> float:
        self._check_fitted()
        logp = state_logpdf(demo.local(), self.params.mu, self.params.sigma) + np.log(self.params.priors)[:, None]
        return float(logsumexp(logp, axis=0).sum())
