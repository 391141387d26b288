"""Expander: a command's clauses to skill steps, tracking what the robot will hold and where
things will be; each verb's expansion is its intent's (:mod:`flexbt.language.intents`)."""

from __future__ import annotations

from typing import Any

import numpy as np

from flexbt.language.intents import INTENTS
from flexbt.language.parse import (
    Ask,
    Clause,
    Parse,
    ParseError,
    Question,
    Ref,
    Step,
    Token,
    WorldView,
)


class Expander:
    """Clauses to steps, tracking what the robot will hold and where things will be."""

    def __init__(self, parser: Any, view: WorldView, normalized: str,
                 result: Parse) -> None:
        self.parser, self.view, self.normalized, self.result = parser, view, normalized, result
        self.held = view.held()
        self.at = view.robot_at()
        self.moved: dict[str, str] = {}
        self.last = list(view.last_referents())
        self.place = view.last_location()   # what "there" means: the location named last
        self.scene = parser.lexicon.scene

    def run(self, clauses: list[Clause]) -> None:
        verb: Token | None = None
        for k, clause in enumerate(clauses):
            if clause.verb is None:
                clause.verb = self._implied_verb(clause, clauses[k + 1:], verb)
                if clause.verb is None:  # a topic: "the blue cup? find it"
                    self.last = self.objects(clause, clause.sources + clause.locations)
                    continue
            verb = clause.verb
            intent = INTENTS[clause.verb.value]
            self.result.intents.append(intent.name)
            intent.expand(self, clause, clauses[k + 1:])
        self.result.referents = self.last
        self.result.place = self.place

    @staticmethod
    def _implied_verb(clause: Clause, later: list[Clause], previous: Token | None
                      ) -> Token | None:
        """The verb of a clause said without one: the previous clause's ("pick the red cup and
        the blue cup"), none for a topic that a later pronoun refers to ("the blue cup? find
        it"), a later clause's ("把红杯子和蓝杯子放到托盘": both go), or what its words imply:
        an object and a place, a put ("red cup to the tray"); a place alone, a drive ("station b
        please")."""
        if previous is not None:
            return previous
        places = clause.destinations or clause.locations
        following = next((c for c in later if c.verb is not None), None)
        if following is not None and clause.refs:
            pronouns = [r for r in following.refs if r.values("pronoun")]
            if following.refs and len(pronouns) == len(following.refs):
                return None
            return following.verb
        first = clause.first
        if clause.tools and not clause.refs and first is not None:  # "i need the vacuum tool"
            return Token("verb", ("change_tool",), first.text, first.start, first.end)
        if places and first is not None:
            implied = "put" if clause.refs else "go"
            return Token("verb", (implied,), first.text, first.start, first.end)
        raise ParseError("what should I do? Start with a verb (pick, put, bring, go, find, "
                         "inspect, ...)", first)

    # --- helpers ---------------------------------------------------------------------------------
    def add(self, skill: str, **args: Any) -> None:
        self.result.steps.append(Step(skill, args))

    def drive(self, location: str) -> None:
        if self.at != location:
            self.add("navigate", to=location)
            self.at = location

    def grab(self, name: str, verb: Token | None) -> None:
        if self.held == name:
            return
        if self.held is not None:
            raise ParseError(f"I am holding {self.held}: say where to put it first", verb)
        self.drive(self.where(name, verb))
        self.add("perceive", object=name)
        self.add("grasp", object=name)
        self.held = name
        self.last = [name]

    def where(self, name: str, token: Token | None) -> str:
        where = self.moved.get(name) or self.view.where(name)
        if where is None:
            raise ParseError(f"I do not know where {name} is", token)
        return where

    def dest_from(self, later: list[Clause]) -> Token | None:
        """'put the red cup and the blue cup on the tray': the first borrows the destination."""
        for c in later:
            if c.verb is not None and c.verb.value != "put":
                return None
            if c.destinations or c.locations:
                return (c.destinations or c.locations)[-1]
        return None

    def one_location(self, token: Token) -> str:
        """The location a token names: itself, one of several (asked), or, for "here" and
        "there", where the robot is and the place named last."""
        if token.kind == "deictic":
            found = self.view.robot_at() if token.value == "here" else self.place
            if found is None:
                raise ParseError(f"where is '{token.text}'? " + (
                    "the robot is not at a named location" if token.value == "here" else
                    "no place was named before it") + f"; say a location ({self.location_list()})",
                    token)
            return found
        if len(token.values) == 1:
            self.place = token.value
            return token.value
        options = tuple((v, v) for v in token.values)
        raise Ask(Question(f"which {token.text}? " + " ".join(
            f"{k}) {v}" for k, (v, _) in enumerate(options, 1)), options,
            (token.start, token.end), self.normalized))

    def location_list(self) -> str:
        return ", ".join(self.scene.locations)

    def some_container(self) -> str:
        return next((n for n, loc in self.scene.locations.items() if loc.kind == "container"),
                    "the tray")

    def phrase(self, clause: Clause) -> str:
        a, b = clause.refs[0].span if clause.refs else (0, 0)
        return self.normalized[a:b] or "them"

    def objects(self, clause: Clause, filters: list[Token]) -> list[str]:
        if not clause.refs:
            if self.last:
                return list(self.last)
            raise ParseError("which object? Name it (e.g. 'the red cup')", clause.verb)
        names: list[str] = []
        for ref in clause.refs:
            names += self._resolve(ref, filters)
        self.last = names
        return names

    def _resolve(self, ref: Ref, filters: list[Token]) -> list[str]:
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
            allowed = {v for t in filters for v in (
                (self.one_location(t),) if t.kind == "deictic" else t.values)}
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
            raise Ask(Question(text, options, ref.span, self.normalized))
        return cands

    def _attribute(self, attr: str, cands: list[str], ref: Ref) -> list[str]:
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


def _volume(spec: Any) -> float:
    size = spec.size
    if spec.shape == "box":
        return float(np.prod(size))
    return float(np.pi / 4 * size[0] ** 2 * size[1])  # cylinder, cup: diameter, height
