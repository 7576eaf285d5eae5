"""Outcome probabilities: read ``p:`` values and check that every action's outcomes form a distribution."""

from __future__ import annotations

import itertools
import math
import re
from fractions import Fraction
from typing import Any, Sequence

from ..errors import Collector
from ..errors import did_you_mean
from ..yamlsource import Pos, YMap
from .conditions_parse import yaml11_trap
from .model import RELATIVE_KEYS, Prob, UserModel

TOLERANCE = 1e-9
FRACTION = re.compile(r"^\s*\d+\s*/\s*\d+\s*$")  # 3/4, as PPDDL writes probabilities


def _is_number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _check_value(value: Any, pos: Pos | None, c: Collector, what: str) -> float | None:
    if not _is_number(value):
        c.error(pos, f"the probability of {what} must be a number between 0 and 1, found {value!r}",
                "write a number such as 0.8 or 3/4, a table such as {slow: 0.9, medium: 0.8, quick: 0.6}, or 'rest'")
        return None
    if not (0.0 <= float(value) <= 1.0) or math.isnan(float(value)):
        c.error(pos, f"the probability of {what} is {value}, outside [0, 1]",
                "use a probability between 0 and 1 (e.g. 0.8 rather than 80)")
        return None
    return float(value)


def parse_prob(value: Any, pos: Pos | None, speed_levels: Sequence[str], verbosity_levels: Sequence[str],
               c: Collector, what: str, allow_rest: bool = True) -> Prob | None:
    """Read one ``p:`` value into a :class:`Prob` (const, speed, relative, verbosity or rest)."""
    if isinstance(value, str) and str(value).strip() == "rest":
        if not allow_rest:
            c.error(pos, f"'rest' is not allowed for {what}", "give a number or a table; the domain's 'rest' outcome absorbs the difference")
            return None
        return Prob("rest")
    if isinstance(value, str) and FRACTION.match(value):
        numerator, denominator = (int(part) for part in value.split("/"))
        if denominator == 0:
            c.error(pos, f"the probability of {what} is '{value}', a division by zero", "write a fraction such as 3/4")
            return None
        v = _check_value(float(Fraction(numerator, denominator)), pos, c, what)
        return Prob("const", v) if v is not None else None
    if isinstance(value, str) and _looks_numeric(str(value)):
        c.error(pos, f"the probability of {what} is the text '{value}', not a number{yaml11_trap(value)}",
                f"write it without quotes or '%': p: {_numeric_hint(str(value))}")
        return None
    if isinstance(value, str):
        c.error(pos, f"the probability of {what} is '{value}', which is neither a number, a table nor 'rest'"
                     f"{did_you_mean(value, ['rest'])}",
                "write a number such as 0.8, a table keyed by speed levels, or 'rest'")
        return None
    if _is_number(value):
        v = _check_value(value, pos, c, what)
        return Prob("const", v) if v is not None else None
    if isinstance(value, dict):
        return _parse_table(value, pos, speed_levels, verbosity_levels, c, what)
    c.error(pos, f"the probability of {what} must be a number, a table or 'rest', found {type(value).__name__}",
            "write a number such as 0.8")
    return None


def _looks_numeric(text: str) -> bool:
    try:
        float(text.strip().rstrip("%"))
        return True
    except ValueError:
        return False


def _numeric_hint(text: str) -> str:
    t = text.strip()
    return f"{float(t[:-1]) / 100:g}" if t.endswith("%") else f"{float(t):g}"


def _parse_table(value: dict, pos: Pos | None, speed_levels: Sequence[str], verbosity_levels: Sequence[str],
                 c: Collector, what: str) -> Prob | None:
    keys = [str(k) for k in value]
    families = (("speed", tuple(speed_levels)), ("relative", RELATIVE_KEYS), ("verbosity", tuple(verbosity_levels)))
    mode, levels = None, ()
    for name, lv in families:
        if keys and set(keys) <= set(lv):
            mode, levels = name, lv
            break
    if mode is None:
        known = [k for _, lv in families for k in lv]
        bad = [k for k in keys if k not in known]
        mixed = not bad
        if not keys:
            c.error(pos, f"the probability table of {what} is empty", "give one probability per speed level, e.g. {slow: 0.9, medium: 0.8, quick: 0.6}")
        elif mixed:
            c.error(pos, f"the probability table of {what} mixes keys of different kinds ({', '.join(keys)})",
                    f"key it by all speed levels ({', '.join(speed_levels)}), by {', '.join(RELATIVE_KEYS)}, "
                    f"or by all verbosity levels ({', '.join(verbosity_levels)})")
        else:
            for k in bad:
                kpos = value.where_key(k) if isinstance(value, YMap) else pos
                c.error(kpos, f"'{k}' in the probability table of {what} is not a speed level, verbosity level or "
                              f"relative key{did_you_mean(k, known)}",
                        f"use the speed levels {', '.join(speed_levels)}, or {', '.join(RELATIVE_KEYS)}, "
                        f"or the verbosity levels {', '.join(verbosity_levels)}")
        return None
    missing = [lv for lv in levels if lv not in keys]
    if missing:
        label = {"speed": "speed level", "relative": "relative key", "verbosity": "verbosity level"}[mode]
        c.error(pos, f"the {mode} table of {what} misses the {label}(s) {', '.join(missing)}",
                f"give a probability for every {label}: {', '.join(levels)}")
        return None
    table, ok = [], True
    for k in levels:
        raw = value[k]
        v = _check_value(raw, value.where(k) if isinstance(value, YMap) else pos, c, f"{what} at {k}")
        ok = ok and v is not None
        table.append((k, v))
    return Prob(mode, 0.0, tuple(table)) if ok else None


def _combos(speed_levels: Sequence[str], verbosity_levels: Sequence[str], user_speeds: Sequence[str]):
    return itertools.product(speed_levels, verbosity_levels, user_speeds)


def check_distribution(outcomes: Sequence[tuple[str, Prob, Pos | None]], speed_levels: Sequence[str],
                       verbosity_levels: Sequence[str], c: Collector, pos: Pos | None, what: str,
                       user_speeds: Sequence[str] | None = None, who: str = "") -> bool:
    """Check that the outcomes form a distribution for every speed, verbosity and user speed.

    With a ``rest`` outcome the others must not exceed 1; without one they must sum to 1.
    Reports the combination that fails worst (one problem per action).
    """
    rests = [(n, p) for n, p, _ in outcomes if p.mode == "rest"]
    if len(rests) > 1:
        second = [q for n, p, q in outcomes if p.mode == "rest"][1]
        c.error(second, f"{what} has {len(rests)} outcomes with p: rest ({', '.join(n for n, _ in rests)}); at most one may take the rest",
                "give all but one of them an explicit probability")
        return False
    users = list(user_speeds) if user_speeds is not None else list(speed_levels)
    worst: tuple[float, tuple[str, str, str], float] | None = None  # (violation, combination, total)
    for speed, verb, user_speed in _combos(speed_levels, verbosity_levels, users):
        user = UserModel("_check", user_speed, verb)
        total = sum(p.resolve(speed, verb, user, tuple(speed_levels)) for _, p, _ in outcomes if p.mode != "rest")
        violation = total - 1.0 if rests else abs(total - 1.0)
        if violation > TOLERANCE and (worst is None or violation > worst[0]):
            worst = (violation, (speed, verb, user_speed), total)
    if worst is None:
        return True
    _, (speed, verb, user_speed), total = worst
    context = _context(outcomes, speed, verb, user_speed, who)
    if rests:  # report the worst combination: fixing it fixes the others
        c.error(pos, f"in {what} the outcome '{rests[0][0]}' (p: rest) would get 1 - {total:.6g} = {1 - total:.6g} < 0{context}",
                "lower the other outcomes' probabilities so that they sum to at most 1")
    else:
        c.error(pos, f"the outcome probabilities of {what} sum to {total:.6g}, not 1{context}",
                "make them sum to 1, or give one outcome p: rest to take what is left")
    return False


def _context(outcomes, speed: str, verb: str, user_speed: str, who: str) -> str:
    modes = {p.mode for _, p, _ in outcomes}
    bits = []
    if "speed" in modes or "relative" in modes:
        bits.append(f"speed {speed}")
    if "relative" in modes:
        bits.append(f"{who or 'a user'} preferring {user_speed}")
    if "verbosity" in modes:
        bits.append(f"verbosity {verb}")
    return f" (at {', '.join(bits)})" if bits else ""


def format_prob(prob: Prob) -> Any:
    """Plain data that :func:`parse_prob` reads back into an equal :class:`Prob`."""
    if prob.mode == "rest":
        return "rest"
    if prob.mode == "const":
        return prob.value
    return {k: v for k, v in prob.table}
