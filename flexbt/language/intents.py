"""Intents: the verbs a command may use, one entry each in ``INTENTS``: the phrases that say it
(English and simplified Chinese), the skill it needs, its spoken form (the few phrases and the
grammar rule the speech decoder listens for) and its expansion into steps.

A new verb is one :class:`Intent` here with its expansion function beside it; the lexicon, the
parser, completion and the speech grammar all read this table.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

from flexbt.language.parse import Clause, ParseError

if TYPE_CHECKING:
    from flexbt.language.expander import Expander


def _pick(x: Expander, clause: Clause, later: list[Clause]) -> None:
    names = x.objects(clause, clause.locations)
    if len(names) > 1:
        raise ParseError(f"I can hold one object at a time: say where to put them (e.g. "
                         f"'put {x.phrase(clause)} in {x.some_container()}')",
                         clause.verb)
    x.grab(names[0], clause.verb)


def _put(x: Expander, clause: Clause, later: list[Clause]) -> None:
    locations = list(clause.locations)
    dest_token = locations.pop() if locations else x.dest_from(later)
    if dest_token is None:
        raise ParseError(f"put it where? Say a location ({x.location_list()})",
                         clause.verb)
    if clause.refs:
        names = x.objects(clause, locations)
    elif x.held:
        names = [x.held]
    elif x.last:
        names = x.last
    else:
        raise ParseError("put what? I am not holding anything; name the object",
                         clause.verb)
    dest = x.one_location(dest_token)
    for name in names:
        x.grab(name, clause.verb)
        x.drive(dest)
        x.add("place", on=dest)
        x.moved[name] = dest
        x.held = None
    x.last = names


def _bring(x: Expander, clause: Clause, later: list[Clause]) -> None:
    names = x.objects(clause, clause.locations[:-1] if len(clause.locations) > 1
                          else clause.locations)
    if len(names) > 1:
        raise ParseError("I can bring one object at a time", clause.verb)
    x.grab(names[0], clause.verb)
    home = "home" if "home" in x.scene.locations else None
    if home is None:
        raise ParseError("this scene has no 'home' location to bring things to", clause.verb)
    x.drive(home)


def _go(x: Expander, clause: Clause, later: list[Clause]) -> None:
    if clause.locations:
        x.drive(x.one_location(clause.locations[-1]))
    elif clause.refs:
        names = x.objects(clause, [])
        x.drive(x.where(names[0], clause.verb))
    else:
        raise ParseError(f"go where? Say a location ({x.location_list()})", clause.verb)


def _find(x: Expander, clause: Clause, later: list[Clause]) -> None:
    for name in x.objects(clause, clause.locations):
        x.drive(x.where(name, clause.verb))
        x.add("perceive", object=name)


def _inspect(x: Expander, clause: Clause, later: list[Clause]) -> None:
    for name in x.objects(clause, clause.locations):
        if x.held == name:
            raise ParseError(f"I am holding {name}: put it down before inspecting it",
                             clause.verb)
        x.drive(x.where(name, clause.verb))
        x.add("perceive", object=name)
        x.add("inspect", object=name)


def _change_tool(x: Expander, clause: Clause, later: list[Clause]) -> None:
    stand = x.scene.tools
    if stand is None:
        raise ParseError("this cell has no tool stand", clause.verb)
    if not clause.tools:
        raise ParseError(f"change to which tool? Tools are: {', '.join(stand.names)}",
                         clause.verb)
    if x.held is not None:
        raise ParseError(f"I am holding {x.held}: put it down before changing the tool",
                         clause.verb)
    x.drive(stand.location)
    x.add("change_tool", tool=clause.tools[-1].value)


def _stop(x: Expander, clause: Clause, later: list[Clause]) -> None:
    x.result.stop = True


@dataclass(frozen=True)
class Intent:
    """One verb: how it is said, what it needs and what it expands to."""

    name: str
    phrases: tuple[str, ...]                 # English and Chinese, as typed
    skill: str                               # the skill it needs ("": none); without it, unknown
    expand: Callable[[Expander, Clause, list[Clause]], None]  # (expander, clause, later ones)
    spoken: tuple[str, ...] = ()             # English phrases of the speech grammar
    spoken_rule: str = ""                    # its JSGF rule, after the verb (<object>, <place>)


INTENTS: dict[str, Intent] = {i.name: i for i in (
    Intent("pick", ("pick up", "pick", "grab", "take", "get", "lift", "拿起", "抓起", "捡起", "拿",
                    "取", "抓"), "grasp", _pick,
           ("pick up", "grab", "take"), "<object> [from <place>]"),
    Intent("put", ("put down", "put", "place", "drop", "set", "leave", "放到", "放在", "放进",
                   "放入", "放"), "place", _put,
           ("put", "place", "drop"), "[<object>] (on | in | into) <place>"),
    Intent("bring", ("bring me", "bring", "fetch", "hand me", "拿过来", "拿给我", "带给我",
                     "递给我", "带过来"), "grasp", _bring,
           ("bring me", "fetch"), "<object>"),
    Intent("go", ("go to", "go", "move to", "drive to", "navigate to", "head to", "come to",
                  "return to", "移动到", "前往", "开到", "回到", "去", "到"), "navigate", _go,
           ("go to", "move to", "drive to"), "<place>"),
    Intent("find", ("look for", "search for", "find", "locate", "找到", "寻找", "找"), "perceive",
           _find, ("find", "look for"), "<object>"),
    Intent("inspect", ("inspect", "check", "examine", "检查", "质检"), "inspect", _inspect,
           ("inspect", "check"), "<object>"),
    Intent("change_tool", ("change the tool to", "change tool to", "change the tool",
                           "change tool", "switch tool to", "switch tool", "swap tool", "更换工具",
                           "换工具", "换成"), "change_tool", _change_tool),
    Intent("stop", ("stop", "halt", "abort", "停止", "停下", "停"), "", _stop, ("stop",), ""),
)}
