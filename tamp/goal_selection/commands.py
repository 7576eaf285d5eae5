"""Text commands -> the paper's slots (Sec. 5.2): Action, Object, Object Description, Target,
Target Description; and slots -> robot steps, completing missing slots (Sec. 2) from the
interaction history, the nearest object, or the planner's next step.

Parsing never raises: unknown or garbled input gives a ``Parse`` with ``ok=False`` and a reply that
says what the robot can do. Slightly misspelled words are matched to the vocabulary (difflib).
"""

from __future__ import annotations

import difflib
import re
from dataclasses import dataclass, field, replace
from typing import Callable

from tamp.sdk import Step

from .model import HELD, Scene, TidyState

GET = ("get", "pick", "pickup", "grab", "take", "fetch", "lift", "collect", "grasp", "hold")
PUT = ("put", "place", "drop", "set", "leave", "release", "deposit", "lay", "stick")
MOVE = ("move", "bring", "carry", "shift", "transfer", "relocate", "push", "slide")
GOOD = ("tidy", "neat", "good", "perfect", "done", "nice", "great", "clean", "fine", "correct")
BAD = ("messy", "untidy", "bad", "wrong", "dirty", "incorrect")
NEGATION = ("not", "isn't", "isnt", "no", "nope")
SHAPES = {"block": ("block", "blocks", "cube", "cubes", "brick", "bricks"),
          "basket": ("basket", "baskets", "bin", "bins", "tub", "crate")}
GENERIC = ("object", "thing", "item", "one", "toy", "piece", "stuff")
PRONOUNS = ("it", "that", "this", "them")
CORNER = ("corner", "corners")
NEXT_TO = ("next", "beside", "near", "by", "alongside", "nearby", "adjacent", "close")
CENTRE = ("middle", "centre", "center")
VERTICAL = {"upper": "top", "top": "top", "lower": "bottom", "bottom": "bottom"}
HORIZONTAL = {"left": "left", "right": "right"}
# Words heard and ignored. Every vocabulary entry is a token ``_tokens`` can produce (a test checks
# it): entries like "now," or "upper-left" could never match and were removed.
STOP = {"the", "a", "an", "me", "please", "in", "on", "into", "onto", "to", "at", "of", "then", "hand", "now",
        "could", "you", "can", "would", "robot", "go", "there", "up", "down", "over", "for", "and", "is", "this",
        "that's", "thats", "it's", "its", "looks", "very", "really", "so", "ok", "okay", "all", "just",
        "again", "side", "handed", "part", "area", "table", "from", "back", "with", "let's", "lets", "thanks",
        "thank", "some", "other", "another", "kindly", "will", "should", "be", "hey", "y'know", "there's",
        "i", "want", "like", "need", "see", "too", "also", "we", "our", "my",
        "your"}
CAPABILITIES = ("I can get a block or basket (say its colour), put it in a corner (top left, top right, bottom "
                "left, bottom right), in the middle or next to another object, or hear 'this is tidy'.")


@dataclass(frozen=True)
class Slots:
    """One clause of a command: the paper's five slots (None when not said)."""

    action: str | None = None  # get | put | move | label
    obj: str | None = None  # block | basket | object | it
    obj_desc: str | None = None  # a colour class
    target: str | None = None  # corner | middle | object
    target_desc: str | None = None  # top_left ... for a corner, "colour shape" for an object
    label: bool | None = None  # for action label: True tidy, False not tidy

    def as_dict(self) -> dict:
        return {k: v for k, v in (("action", self.action), ("object", self.obj), ("object_description", self.obj_desc),
                                   ("target", self.target), ("target_description", self.target_desc),
                                   ("label", self.label)) if v is not None}


@dataclass(frozen=True)
class Parse:
    clauses: tuple[Slots, ...]
    ok: bool
    reply: str = ""
    unknown: tuple[str, ...] = ()


def _vocabulary(classes: tuple[str, ...]) -> set[str]:
    words = set(GET + PUT + MOVE + GOOD + BAD + NEGATION + GENERIC + PRONOUNS + CORNER + NEXT_TO + CENTRE)
    words |= set(VERTICAL) | set(HORIZONTAL) | set(classes) | STOP
    for forms in SHAPES.values():
        words |= set(forms)
    return words


def _tokens(text: str) -> list[str]:
    return re.findall(r"[a-z]+(?:'[a-z]+)?|,", text.lower().replace("pick up", "pick").replace("put down", "put"))


def _split(tokens: list[str]) -> list[list[str]]:
    """Clauses split at 'and' / 'then' when a new action verb follows."""
    verbs = set(GET + PUT + MOVE)
    out: list[list[str]] = [[]]
    for i, t in enumerate(tokens):
        if t in ("and", "then", ",") and i + 1 < len(tokens) and tokens[i + 1] in verbs | {"then"}:
            out.append([])
            continue
        if t != ",":
            out[-1].append(t)
    return [c for c in out if c]


def _region(words: list[str]) -> str | None:
    v = next((VERTICAL[w] for w in words if w in VERTICAL), None)
    h = next((HORIZONTAL[w] for w in words if w in HORIZONTAL), None)
    if v and h:
        return f"{v}_{h}"
    return None


def _object_ref(words: list[str], classes: tuple[str, ...]) -> tuple[str | None, str | None]:
    colour = next((w for w in words if w in classes), None)
    shape = next((s for s, forms in SHAPES.items() if any(w in forms for w in words)), None)
    if shape is None and any(w in GENERIC for w in words):
        shape = "object"
    return colour, shape


def _clause(words: list[str], classes: tuple[str, ...]) -> Slots:
    negated = any(w in NEGATION for w in words)
    if any(w in GOOD for w in words) and not any(w in GET + PUT + MOVE for w in words):
        return Slots(action="label", label=not negated)
    if any(w in BAD for w in words) and not any(w in GET + PUT + MOVE for w in words):
        return Slots(action="label", label=False)
    action = next(("get" if w in GET else "put" if w in PUT else "move" for w in words if w in GET + PUT + MOVE), None)
    # Words after a target cue describe the target; words before it describe the object.
    cue = next((i for i, w in enumerate(words) if w in CORNER + NEXT_TO + CENTRE or w in VERTICAL or w in HORIZONTAL),
               len(words))
    obj_words, tgt_words = words[:cue], words[cue:]
    colour, shape = _object_ref(obj_words, classes)
    obj = shape or ("it" if any(w in PRONOUNS for w in obj_words) else None)
    target = desc = None
    if any(w in NEXT_TO for w in tgt_words):
        t_colour, t_shape = _object_ref(tgt_words, classes)
        if t_colour or t_shape:
            target, desc = "object", " ".join(x for x in (t_colour, t_shape) if x and x != "object") or "object"
    elif any(w in CENTRE for w in tgt_words):
        target = "middle"
    elif tgt_words:
        desc = _region(tgt_words)
        target = "corner" if (desc or any(w in CORNER for w in tgt_words)) else None
    if action is None and target is not None:
        action = "put"
    if action is None and (colour or shape):
        action = "get"
    return Slots(action=action, obj=obj, obj_desc=colour, target=target, target_desc=desc)


def _misspelt(word: str, known: list[str]) -> str | None:
    """The vocabulary word ``word`` is a slip of: a close match, or a looser one with the same first
    letter (people rarely get the first letter wrong; 'make' must not become 'take')."""
    if len(word) <= 3:
        return None
    for cand in difflib.get_close_matches(word, known, n=3, cutoff=0.7):
        if cand[0] == word[0] or difflib.SequenceMatcher(None, word, cand).ratio() >= 0.85:
            return cand
    return None


def parse(text: str, classes: tuple[str, ...]) -> Parse:
    """Fill the slots of ``text``; never raises."""
    if not isinstance(text, str) or not text.strip():
        return Parse((), False, "I heard nothing. " + CAPABILITIES)
    vocab = _vocabulary(classes)
    known = sorted(vocab - STOP)
    words: list[str] = []
    unknown: list[str] = []
    for t in _tokens(text):
        if t in vocab or t == ",":
            words.append(t)
            continue
        close = _misspelt(t, known)
        if close:
            words.append(close)
        else:
            unknown.append(t)
    clauses = tuple(c for c in (_clause(w, classes) for w in _split(words)) if c.action is not None)
    if not clauses:
        heard = f" (I did not understand: {', '.join(repr(u) for u in unknown)})" if unknown else ""
        return Parse((), False, f"Sorry, that is not something I can do{heard}. " + CAPABILITIES, tuple(unknown))
    reply = f"I ignored {', '.join(repr(u) for u in unknown)}." if unknown else ""
    return Parse(clauses, True, reply, tuple(unknown))


# ----------------------------------------------------------------------------- slots -> steps


@dataclass(frozen=True)
class History:
    """What earlier interactions said, for filling missing slots."""

    last_object: int | None = None
    last_target: tuple[str, str | None] | None = None  # (target, target description)


Suggest = Callable[[TidyState], "tuple[int, int] | None"]  # planner's next (object, cell)


@dataclass(frozen=True)
class Resolution:
    steps: tuple[Step, ...]
    history: History
    reply: str = ""
    label: bool | None = None
    filled: dict = field(default_factory=dict)  # slot -> where its value came from


def _matching(scene: Scene, state: TidyState, colour: str | None, shape: str | None) -> list[int]:
    out = []
    for i, o in enumerate(scene.objects):
        if state.cells[i] == HELD:
            continue
        if colour and o.cls != colour:
            continue
        if shape and shape not in ("object", "it") and o.shape != shape:
            continue
        out.append(i)
    return out


def _nearest(scene: Scene, state: TidyState, candidates: list[int]) -> int:
    rx, ry = scene.grid.xy(state.robot)

    def dist(i: int) -> tuple[int, int]:
        x, y = scene.grid.xy(state.cells[i])
        return ((x - rx) ** 2 + (y - ry) ** 2, i)

    return min(candidates, key=dist)


def _pick_steps(scene: Scene, state: TidyState, i: int) -> list[Step]:
    steps = [] if state.robot == state.cells[i] else [Step("move", (scene.grid.name(state.cells[i]),), motion=True)]
    return steps + [Step("pick", (scene.objects[i].name,), motion=True)]


def resolve(parsed: Parse, scene: Scene, state: TidyState, history: History = History(),
            suggest: Suggest | None = None) -> Resolution:
    """Robot steps for a parsed command in ``state``; missing slots are filled, never guessed silently."""
    if not parsed.ok:
        return Resolution((), history, parsed.reply)
    if suggest is not None:
        # The planner's next step is computed once, for the state the command was given in (after
        # a pick the object is in the hand and the planner has nothing to say about it).
        memo: list = []
        raw = suggest

        def suggest(_: TidyState) -> "tuple[int, int] | None":
            if not memo:
                memo.append(raw(state))
            return memo[0]
    steps: list[Step] = []
    filled: dict = {}
    label = None
    notes = [parsed.reply] if parsed.reply else []
    cur = state
    for c in parsed.clauses:
        if c.action == "label":
            label = c.label
            continue
        held = [i for i in cur.held]
        obj: int | None = None
        if c.obj_desc or (c.obj and c.obj not in ("it",)):
            cands = _matching(scene, cur, c.obj_desc, c.obj)
            held_match = [i for i in held if (not c.obj_desc or scene.objects[i].cls == c.obj_desc)]
            if c.action == "put" and held_match:
                obj = held_match[-1]
            elif cands:
                obj = _nearest(scene, cur, cands)
                filled.setdefault("object", "nearest matching object")
            else:
                what = " ".join(x for x in (c.obj_desc, c.obj) if x and x != "object") or "object"
                return Resolution(tuple(steps), history, f"I cannot see a {what} that I could take.", label, filled)
        elif c.action == "put" and held:
            obj = held[-1]
            filled["object"] = "the object in the hand"
        elif history.last_object is not None and c.obj == "it":
            obj = history.last_object
            filled["object"] = "interaction history"
        elif suggest is not None and (s := suggest(cur)) is not None:
            obj = s[0]
            filled["object"] = "planner's next step"
        else:
            cands = _matching(scene, cur, None, None)
            if not cands:
                return Resolution(tuple(steps), history, "There is nothing I could take.", label, filled)
            obj = _nearest(scene, cur, cands)
            filled["object"] = "nearest object"
        if c.action in ("get", "move", "put") and cur.cells[obj] != HELD:
            if len(cur.held) >= scene.capacity:
                return Resolution(tuple(steps), history, "My hand is full: tell me where to put what I hold.",
                                  label, filled)
            for s in _pick_steps(scene, cur, obj):
                steps.append(s)
            cur = TidyState(tuple(HELD if k == obj else v for k, v in enumerate(cur.cells)), cur.cells[obj],
                            cur.held + (obj,))
        history = replace(history, last_object=obj)
        if c.action == "get" and c.target is None:
            continue
        cell, source, said = _target_cell(scene, cur, c, history, suggest, obj)
        if cell is None:
            return Resolution(tuple(steps), history, "There is no free cell there.", label, filled)
        filled["target"] = source
        if cur.robot != cell:
            steps.append(Step("move", (scene.grid.name(cell),), motion=True))
        steps.append(Step("place", (scene.objects[obj].name, scene.grid.name(cell)), motion=True))
        cur = TidyState(tuple(cell if k == obj else v for k, v in enumerate(cur.cells)), cell,
                        tuple(h for h in cur.held if h != obj))
        if said[0] is not None:
            history = replace(history, last_target=said)
    return Resolution(tuple(steps), history, " ".join(notes), label, filled)


def _target_cell(scene: Scene, state: TidyState, c: Slots, history: History, suggest: Suggest | None,
                 obj: int) -> tuple[int | None, str, tuple[str | None, str | None]]:
    grid = scene.grid
    occupied = state.occupied()
    landmarks = dict(grid.landmarks)
    target, desc, source = c.target, c.target_desc, "command"
    if target == "corner" and desc is None:
        if history.last_target and history.last_target[0] == "corner" and history.last_target[1]:
            desc, source = history.last_target[1], "interaction history"
        elif suggest is not None and (s := suggest(state)) is not None:
            desc = min(landmarks, key=lambda n: (grid.chebyshev(landmarks[n], s[1]), n))
            return grid.nearest_free(landmarks[desc], occupied), "planner's next step", ("corner", desc)
        else:
            rx = state.robot
            desc = min(landmarks, key=lambda n: (grid.chebyshev(landmarks[n], rx), n))
            source = "nearest corner"
    if target is None:
        if history.last_target is not None:
            target, desc = history.last_target
            source = "interaction history"
        elif suggest is not None and (s := suggest(state)) is not None:
            cell = s[1] if s[1] not in occupied else grid.nearest_free(s[1], occupied)
            return cell, "planner's next step", (None, None)
        else:
            return grid.nearest_free(state.robot, occupied), "where the robot is", (None, None)
    if target == "corner" and desc in landmarks:
        return grid.nearest_free(landmarks[desc], occupied), source, ("corner", desc)
    if target == "middle":
        return grid.nearest_free(grid.cell(grid.width // 2, grid.height // 2), occupied), source, ("middle", None)
    if target == "object" and desc:
        words = desc.split()
        colour = next((w for w in words if w in scene.classes), None)
        shape = next((w for w in words if w in SHAPES), None)
        cands = [i for i in _matching(scene, state, colour, shape) if i != obj]
        if cands:
            anchor = _nearest(scene, state, cands)
            return grid.nearest_free(state.cells[anchor], occupied), source, ("object", desc)
    return None, source, (None, None)
