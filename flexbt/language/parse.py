"""The values of a parse: tokens, clauses, steps, questions and errors."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Protocol

import numpy as np

# words that make a reference plural ("the cups", "all the boxes")
PLURALS = {"cups", "mugs", "boxes", "blocks", "cubes", "cylinders", "cans", "ones", "things",
           "objects", "parts"}


@dataclass(frozen=True)
class Token:
    """A phrase of the lexicon (or an unknown word) where it stands in the text."""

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
    """One skill with its arguments: what a command expands to."""

    skill: str
    args: dict[str, Any]

    def to_json(self) -> dict[str, Any]:
        return {"skill": self.skill, "args": dict(self.args)}


@dataclass(frozen=True)
class Question:
    """An ambiguous reference, asked about: the options and the words each stands for."""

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
    """The outcome of parsing a command: steps, or an error with a pointer, or a question."""

    text: str
    steps: list[Step] = field(default_factory=list)
    intents: list[str] = field(default_factory=list)
    referents: list[str] = field(default_factory=list)
    place: str | None = None   # the location named last: what "there" means next time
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
    def last_location(self) -> str | None: ...


class ParseError(Exception):
    """What did not parse, and the tokens to point at."""

    def __init__(self, message: str, *tokens: Token | None) -> None:
        super().__init__(message)
        self.tokens = [t for t in tokens if t is not None]
        self.token = self.tokens[0] if self.tokens else None


class Ask(Exception):
    """Raised inside the parse to ask a question instead of guessing."""


    def __init__(self, question: Question) -> None:
        super().__init__(question.text)
        self.question = question


@dataclass
class Ref:
    """An object reference: its words (name, colour, class, size or side, "all", "it")."""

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
class Clause:
    """One clause of a command: its verb, object references, locations and tools."""

    verb: Token | None = None
    refs: list[Ref] = field(default_factory=list)
    locations: list[Token] = field(default_factory=list)       # said without a particle
    destinations: list[Token] = field(default_factory=list)    # "to the tray", "into bin a"
    sources: list[Token] = field(default_factory=list)         # "from station b", "从A站"
    tools: list[Token] = field(default_factory=list)
    first: Token | None = None
