"""Readable text for people: domain summaries, policies, step lines and episode summaries."""

from __future__ import annotations

import statistics
from typing import Any

from .executive import Episode, TraceLine


def describe_domain(domain: Any) -> str:
    summary = getattr(domain, "summary", None)
    return f"{domain.kind}: {summary()}" if summary else domain.kind


def step_line(line: TraceLine) -> str:
    text = f"{line.index:3d}. {line.step.label()}"
    if line.step.utterance:
        text += f'  says "{line.step.utterance}"'
    outcome = (f"{line.outcome}" + (f" ({line.why})" if line.why and line.why != line.outcome else "")) if line.outcome else None
    outcome = outcome or ("unexpected: " + ", ".join(line.observed) if isinstance(line.observed, list) else "unexpected")
    if line.expected:
        text += f"\n     -> {outcome}"
    elif line.result.events:  # kinds without discrete outcomes: say what the world reported
        text += "\n     -> " + "; ".join(line.result.events)
    if line.result.status.value != "done":
        text += f"\n     !! {line.result.status.value}: {line.result.reason}"
    motion = line.result.motion
    if motion:
        keys = ("duration", "path_length", "peak_speed", "min_person_distance", "p_success")
        parts = [f"{k} {motion[k]:.3g}" for k in keys if isinstance(motion.get(k), (int, float))]
        if parts:
            text += "\n     motion: " + ", ".join(parts)
    if line.user_update:
        text += f"\n     ** {line.user_update}"
    if line.replanned:
        text += f"\n     replanned ({line.replan_reason}) in {line.plan_ms:.1f} ms"
    return text


def summary_lines(episode: Episode, wall_seconds: float) -> list[str]:
    plan = episode.plan_ms
    lines = [
        f"result: {episode.status.value} - {episode.reason}",
        f"{_plural(episode.steps, 'step')}, {_plural(episode.replans, 'replan')}, "
        f"planning {sum(plan):.1f} ms total (median {statistics.median(plan):.2f} ms), wall {wall_seconds:.2f} s",
    ]
    sim_time = sum(l.result.duration for l in episode.lines)
    if sim_time:
        lines.append(f"simulated time {sim_time:.1f} s")
    return lines


def _plural(n: int, word: str) -> str:
    return f"{n} {word}" + ("" if n == 1 else "s")


def policy_lines(domain: Any, user: Any, policy: Any, table: list[dict]) -> list[str]:
    stats = policy.stats
    lines = [
        f"{domain.name} for user {getattr(user, 'name', '?')} "
        f"(speed {getattr(user, 'speed', '-')}, verbosity {getattr(user, 'verbosity', '-')})",
        f"method {stats.method}: value {stats.value:.3f}, goal probability {stats.goal_probability:.4f}, "
        f"expected steps {stats.expected_steps:.2f}, {stats.states_expanded} states expanded in {stats.seconds * 1000:.1f} ms",
        "",
    ]
    rows = [row for row in table if row.get("step") is not None]
    for i, row in enumerate(rows):
        step = row["step"]
        label = f"{step['action']}({', '.join(step['args'])})"
        style = ", ".join(x for x in (step.get("speed"), step.get("verbosity")) if x)
        lines.append(f"[{i}] when {' & '.join(row['state']) or '(nothing true)'}")
        lines.append(f"    do {label}" + (f" [{style}]" if style else "") +
                     f"   value {row['value']:.3f}, P(goal) {row['goal_probability']:.3f}")
        for out in row.get("outcomes", []):
            why = out.get("why") or ""
            lines.append(f"      {out['p']:.2f}  {out['name']}" + (f": {why}" if why and why != out["name"] else ""))
    return lines
