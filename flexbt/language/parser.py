"""Parser: text (English or simplified Chinese) to skill steps, over a closed vocabulary.

Text is cut into the lexicon's phrases (longest first; Chinese needs no spaces), the phrases
into clauses ("and", "then", "然后", "再", ...), and each clause into a verb, object references
(name, colour, class, size or side, "all", "it") and locations. References are resolved against
the world's objects; an ambiguous one becomes a question, an unknown word an error that points at
it. Nothing is guessed, and nothing runs unless the whole text parsed.
"""

from __future__ import annotations

import difflib
from dataclasses import dataclass, field
from typing import Any, Protocol

import numpy as np

from flexbt.language.lexicon import PLURALS, Lexicon, normalize

REF_KINDS = ("object", "colour", "class", "attr", "all", "pronoun")


@dataclass(frozen=True)
class Token:
    kind: str        # a lexicon kind, or "unknown"
    values: tuple[str, ...]
    text: str
    start: int
    end: int

    @property
    def value(self) -> str:
        return self.values[0]


@dataclass(frozen=True)
class Step:
    skill: str
    args: dict[str, Any]

    def to_json(self) -> dict[str, Any]:
        return {"skill": self.skill, "args": dict(self.args)}


@dataclass(frozen=True)
class Question:
    text: str
    options: tuple[tuple[str, str], ...]   # (label, the words that replace the span)
    span: tuple[int, int]
    normalized: str

    def answer(self, choice: int) -> str:
        """The command again, with option ``choice`` (1-based) in place of the ambiguous words."""
        if not 1 <= choice <= len(self.options):
            raise ValueError(f"choose 1..{len(self.options)}")
        a, b = self.span
        return self.normalized[:a] + self.options[choice - 1][1] + self.normalized[b:]


@dataclass
class Parse:
    text: str
    steps: list[Step] = field(default_factory=list)
    intents: list[str] = field(default_factory=list)
    referents: list[str] = field(default_factory=list)
    error: str = ""
    pointer: str = ""
    question: Question | None = None
    stop: bool = False

    @property
    def ok(self) -> bool:
        return not self.error and self.question is None


class WorldView(Protocol):
    """What the parser may know of the world: the object database, the robot's beliefs."""

    def object_names(self) -> list[str]: ...
    def spec(self, name: str) -> Any: ...
    def where(self, name: str) -> str | None: ...
    def position(self, name: str) -> np.ndarray | None: ...
    def robot_at(self) -> str | None: ...
    def held(self) -> str | None: ...
    def last_referents(self) -> list[str]: ...


class ParseError(Exception):
    def __init__(self, message: str, token: Token | None = None) -> None:
        super().__init__(message)
        self.token = token


class _Ask(Exception):
    def __init__(self, question: Question) -> None:
        super().__init__(question.text)
        self.question = question


@dataclass
class _Ref:
    tokens: list[Token] = field(default_factory=list)

    def values(self, kind: str) -> list[str]:
        return [t.value for t in self.tokens if t.kind == kind]

    @property
    def span(self) -> tuple[int, int]:
        return self.tokens[0].start, self.tokens[-1].end

    @property
    def plural(self) -> bool:
        return bool(self.values("all")) or any(t.text in PLURALS or t.text in ("them", "它们")
                                                for t in self.tokens)


@dataclass
class _Clause:
    verb: Token | None = None
    refs: list[_Ref] = field(default_factory=list)
    locations: list[Token] = field(default_factory=list)
    tools: list[Token] = field(default_factory=list)
    first: Token | None = None


class CommandParser:
    def __init__(self, lexicon: Lexicon) -> None:
        self.lexicon = lexicon
        self._by_first: dict[str, list[str]] = {}
        for phrase in lexicon.phrases:
            self._by_first.setdefault(phrase[0], []).append(phrase)

    # --- tokens ----------------------------------------------------------------------------------
    def tokenize(self, text: str) -> tuple[str, list[Token]]:
        s = normalize(text)
        tokens: list[Token] = []
        i = 0
        while i < len(s):
            if s[i] == " ":
                i += 1
                continue
            phrase = self._match(s, i)
            if phrase:
                entries = self.lexicon.entries[phrase]
                kinds = {e.kind for e in entries}
                kind = entries[0].kind if len(kinds) == 1 else _prefer(kinds)
                values = tuple(e.value for e in entries if e.kind == kind)
                if kind != "stop":
                    tokens.append(Token(kind, values, phrase, i, i + len(phrase)))
                i += len(phrase)
                continue
            j = i + 1
            if _word_char(s[i]):
                while j < len(s) and _word_char(s[j]):
                    j += 1
            elif _cjk(s[i]):
                while j < len(s) and _cjk(s[j]) and not self._match(s, j):
                    j += 1
            else:  # punctuation the lexicon does not know: ignore
                i = j
                continue
            tokens.append(Token("unknown", (s[i:j],), s[i:j], i, j))
            i = j
        return s, tokens

    def _match(self, s: str, i: int) -> str:
        for phrase in self._by_first.get(s[i], ()):
            if s.startswith(phrase, i):
                end = i + len(phrase)
                if _word_char(phrase[-1]) and end < len(s) and _word_char(s[end]):
                    continue  # "cup" must not match the start of "cupboard"
                if _word_char(phrase[0]) and i > 0 and _word_char(s[i - 1]):
                    continue
                return phrase
        return ""

    # --- parse -----------------------------------------------------------------------------------
    def parse(self, text: str, view: WorldView) -> Parse:
        normalized, tokens = self.tokenize(text)
        result = Parse(text)
        try:
            unknown = [t for t in tokens if t.kind == "unknown"]
            if unknown:
                raise ParseError(self._unknown(unknown[0]), unknown[0])
            if not tokens:
                raise ParseError("nothing to do: say what the robot should do, e.g. 'pick up "
                                 "the red cup and put it on the tray'")
            clauses = self._clauses(tokens)
            _Expander(self, view, normalized, result).run(clauses)
        except ParseError as exc:
            result.error = str(exc)
            if exc.token is not None:
                t = exc.token
                result.pointer = normalized + "\n" + " " * _width(normalized[:t.start]) + \
                    "^" * max(1, _width(t.text))
            result.steps = []
        except _Ask as ask:
            result.question = ask.question
            result.steps = []
        return result

    def _unknown(self, token: Token) -> str:
        words = [w for w in self.lexicon.words() if w.isascii() == token.text.isascii()]
        close = difflib.get_close_matches(token.text, words, n=3, cutoff=0.6)
        hint = f"; did you mean: {', '.join(close)}?" if close else ""
        verbs = sorted({e.value for es in self.lexicon.entries.values() for e in es
                        if e.kind == "verb"})
        return (f"I did not understand '{token.text}'{hint} (I know the verbs "
                f"{', '.join(verbs)}, and this cell's objects and locations)")

    @staticmethod
    def _clauses(tokens: list[Token]) -> list[_Clause]:
        clauses, current = [], _Clause()
        ref: _Ref | None = None
        for t in tokens:
            if current.first is None:
                current.first = t
            if t.kind == "conj":
                clauses.append(current)
                current, ref = _Clause(), None
                continue
            if t.kind in REF_KINDS:
                if ref is None or _closes(ref):
                    ref = _Ref()
                    current.refs.append(ref)
                ref.tokens.append(t)
                continue
            ref = None
            if t.kind == "verb":
                if current.verb is not None:  # "pick ... put ...": a new clause without "and"
                    clauses.append(current)
                    current = _Clause(first=t)
                current.verb = t
            elif t.kind == "location":
                current.locations.append(t)
            elif t.kind == "tool":
                current.tools.append(t)
        clauses.append(current)
        return [c for c in clauses if c.first is not None and (c.verb or c.refs or c.locations
                                                                or c.tools)]


def _closes(ref: _Ref) -> bool:
    """A reference ends at its head word (an object name, a class, a pronoun)."""
    return ref.tokens[-1].kind in ("object", "class", "pronoun")


def _volume(spec: Any) -> float:
    size = spec.size
    if spec.shape == "box":
        return float(np.prod(size))
    return float(np.pi / 4 * size[0] ** 2 * size[1])  # cylinder, cup: diameter, height


def _prefer(kinds: set[str]) -> str:
    for kind in ("verb", "location", "object", "class", "colour", "attr", "all", "pronoun",
                 "tool", "conj", "stop"):
        if kind in kinds:
            return kind
    return sorted(kinds)[0]


def _word_char(c: str) -> bool:
    return c.isascii() and (c.isalnum() or c == "'")


def _cjk(c: str) -> bool:
    return "\u4e00" <= c <= "\u9fff"


def _width(text: str) -> int:
    return sum(2 if _cjk(c) else 1 for c in text)


class _Expander:
    """Clauses to steps, tracking what the robot will hold and where things will be."""

    def __init__(self, parser: CommandParser, view: WorldView, normalized: str,
                 result: Parse) -> None:
        self.parser, self.view, self.normalized, self.result = parser, view, normalized, result
        self.held = view.held()
        self.at = view.robot_at()
        self.moved: dict[str, str] = {}
        self.last = list(view.last_referents())
        self.scene = parser.lexicon.scene

    def run(self, clauses: list[_Clause]) -> None:
        verb: Token | None = None
        for k, clause in enumerate(clauses):
            if clause.verb is None:
                if verb is None:
                    raise ParseError("what should I do? Start with a verb (pick, put, bring, go, "
                                     "find, inspect, ...)", clause.first)
                clause.verb = verb
            verb = clause.verb
            intent = clause.verb.value
            self.result.intents.append(intent)
            getattr(self, f"_{intent}")(clause, clauses[k + 1:])
        self.result.referents = self.last

    # --- intents ---------------------------------------------------------------------------------
    def _pick(self, clause: _Clause, later: list[_Clause]) -> None:
        names = self._objects(clause, clause.locations)
        if len(names) > 1:
            raise ParseError(f"I can hold one object at a time: say where to put them (e.g. "
                             f"'put {self._phrase(clause)} in {self._some_container()}')",
                             clause.verb)
        self._grab(names[0], clause.verb)

    def _put(self, clause: _Clause, later: list[_Clause]) -> None:
        locations = list(clause.locations)
        dest_token = locations.pop() if locations else self._dest_from(later)
        if dest_token is None:
            raise ParseError(f"put it where? Say a location ({self._location_list()})",
                             clause.verb)
        if clause.refs:
            names = self._objects(clause, locations)
        elif self.held:
            names = [self.held]
        elif self.last:
            names = self.last
        else:
            raise ParseError("put what? I am not holding anything; name the object",
                             clause.verb)
        dest = self._one_location(dest_token)
        for name in names:
            self._grab(name, clause.verb)
            self._drive(dest)
            self._add("place", on=dest)
            self.moved[name] = dest
            self.held = None
        self.last = names

    def _bring(self, clause: _Clause, later: list[_Clause]) -> None:
        names = self._objects(clause, clause.locations[:-1] if len(clause.locations) > 1
                              else clause.locations)
        if len(names) > 1:
            raise ParseError("I can bring one object at a time", clause.verb)
        self._grab(names[0], clause.verb)
        home = "home" if "home" in self.scene.locations else None
        if home is None:
            raise ParseError("this scene has no 'home' location to bring things to", clause.verb)
        self._drive(home)

    def _go(self, clause: _Clause, later: list[_Clause]) -> None:
        if clause.locations:
            self._drive(self._one_location(clause.locations[-1]))
        elif clause.refs:
            names = self._objects(clause, [])
            self._drive(self._where(names[0], clause.verb))
        else:
            raise ParseError(f"go where? Say a location ({self._location_list()})", clause.verb)

    def _find(self, clause: _Clause, later: list[_Clause]) -> None:
        for name in self._objects(clause, clause.locations):
            self._drive(self._where(name, clause.verb))
            self._add("perceive", object=name)

    def _inspect(self, clause: _Clause, later: list[_Clause]) -> None:
        for name in self._objects(clause, clause.locations):
            if self.held == name:
                raise ParseError(f"I am holding {name}: put it down before inspecting it",
                                 clause.verb)
            self._drive(self._where(name, clause.verb))
            self._add("perceive", object=name)
            self._add("inspect", object=name)

    def _change_tool(self, clause: _Clause, later: list[_Clause]) -> None:
        stand = self.scene.tools
        if stand is None:
            raise ParseError("this cell has no tool stand", clause.verb)
        if not clause.tools:
            raise ParseError(f"change to which tool? Tools are: {', '.join(stand.names)}",
                             clause.verb)
        if self.held is not None:
            raise ParseError(f"I am holding {self.held}: put it down before changing the tool",
                             clause.verb)
        self._drive(stand.location)
        self._add("change_tool", tool=clause.tools[-1].value)

    def _stop(self, clause: _Clause, later: list[_Clause]) -> None:
        self.result.stop = True

    # --- helpers ---------------------------------------------------------------------------------
    def _add(self, skill: str, **args: Any) -> None:
        self.result.steps.append(Step(skill, args))

    def _drive(self, location: str) -> None:
        if self.at != location:
            self._add("navigate", to=location)
            self.at = location

    def _grab(self, name: str, verb: Token | None) -> None:
        if self.held == name:
            return
        if self.held is not None:
            raise ParseError(f"I am holding {self.held}: say where to put it first", verb)
        self._drive(self._where(name, verb))
        self._add("perceive", object=name)
        self._add("grasp", object=name)
        self.held = name
        self.last = [name]

    def _where(self, name: str, token: Token | None) -> str:
        where = self.moved.get(name) or self.view.where(name)
        if where is None:
            raise ParseError(f"I do not know where {name} is", token)
        return where

    def _dest_from(self, later: list[_Clause]) -> Token | None:
        """'put the red cup and the blue cup on the tray': the first borrows the destination."""
        for c in later:
            if c.verb is not None and c.verb.value != "put":
                return None
            if c.locations:
                return c.locations[-1]
        return None

    def _one_location(self, token: Token) -> str:
        if len(token.values) == 1:
            return token.value
        options = tuple((v, v) for v in token.values)
        raise _Ask(Question(f"which {token.text}? " + " ".join(
            f"{k}) {v}" for k, (v, _) in enumerate(options, 1)), options,
            (token.start, token.end), self.normalized))

    def _location_list(self) -> str:
        return ", ".join(self.scene.locations)

    def _some_container(self) -> str:
        return next((n for n, loc in self.scene.locations.items() if loc.kind == "container"),
                    "the tray")

    def _phrase(self, clause: _Clause) -> str:
        a, b = clause.refs[0].span if clause.refs else (0, 0)
        return self.normalized[a:b] or "them"

    def _objects(self, clause: _Clause, filters: list[Token]) -> list[str]:
        if not clause.refs:
            if self.last:
                return list(self.last)
            raise ParseError("which object? Name it (e.g. 'the red cup')", clause.verb)
        names: list[str] = []
        for ref in clause.refs:
            names += self._resolve(ref, filters)
        self.last = names
        return names

    def _resolve(self, ref: _Ref, filters: list[Token]) -> list[str]:
        view = self.view
        if ref.values("pronoun"):
            if not self.last and self.held:
                return [self.held]
            if not self.last:
                raise ParseError(f"'{ref.tokens[0].text}': nothing was named before it",
                                 ref.tokens[0])
            return list(self.last)
        cands = view.object_names()
        for name in ref.values("object"):
            cands = [c for c in cands if c == name]
        for colour in ref.values("colour"):
            cands = [c for c in cands if view.spec(c).colour == colour]
        for cls in ref.values("class"):
            if cls != "*":
                cands = [c for c in cands if view.spec(c).cls == cls]
        if filters:
            allowed = {v for t in filters for v in t.values}
            cands = [c for c in cands if (self.moved.get(c) or view.where(c)) in allowed]
        described = self.normalized[ref.span[0]:ref.span[1]]
        if filters:
            described += " on " + " or ".join(t.text for t in filters)
        if not cands:
            known = ", ".join(f"{n} ({self.moved.get(n) or view.where(n)})"
                              for n in view.object_names())
            raise ParseError(f"there is no {described} here; objects are: {known}",
                             ref.tokens[-1])
        for attr in ref.values("attr"):
            cands = self._attribute(attr, cands, ref)
        if ref.plural:
            return cands
        if len(cands) > 1:
            options = tuple((f"{c} on {self.moved.get(c) or view.where(c)}", c) for c in cands)
            text = f"which {described}? " + " ".join(f"{k}) {label}"
                                                     for k, (label, _) in enumerate(options, 1))
            raise _Ask(Question(text, options, ref.span, self.normalized))
        return cands

    def _attribute(self, attr: str, cands: list[str], ref: _Ref) -> list[str]:
        if len(cands) < 2:
            return cands
        view = self.view
        if attr in ("small", "big"):
            volume = {c: _volume(view.spec(c)) for c in cands}
            best = (min if attr == "small" else max)(volume.values())
            return [c for c in cands if abs(volume[c] - best) < 1e-9]
        positions = {c: view.position(c) for c in cands}
        if any(p is None for p in positions.values()):
            return cands  # not seen yet: which is left is not known, so it will be asked
        place = self.scene.locations.get(view.where(cands[0]) or "")
        yaw = place.base_pose[2] if place is not None and place.base_pose else 0.0
        left = np.array([-np.sin(yaw), np.cos(yaw)])
        score = {c: float(positions[c][:2] @ left) for c in cands}
        best = (max if attr == "left" else min)(score.values())
        return [c for c in cands if abs(score[c] - best) < 1e-6]
