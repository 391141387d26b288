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

from flexbt.language.parse import Clause, ParseError, Token

if TYPE_CHECKING:
    from flexbt.language.expander import Expander


def _pick(x: Expander, clause: Clause, later: list[Clause]) -> None:
    if clause.tools and not clause.refs:  # "grab the suction tool": a tool change
        _change_tool(x, clause, later)
        return
    if clause.destinations:  # "take the red cup to the tray": a move
        _move(x, clause, later)
        return
    names = x.objects(clause, clause.sources + clause.locations)
    if len(names) > 1:
        raise ParseError(f"I can hold one object at a time: say where to put them (e.g. "
                         f"'put {x.phrase(clause)} in {x.some_container()}')",
                         clause.verb)
    x.grab(names[0], clause.verb)


def _put(x: Expander, clause: Clause, later: list[Clause]) -> None:
    locations = list(clause.locations)
    if clause.tools and not clause.refs and not locations and not clause.destinations:
        _change_tool(x, clause, later)  # "put the suction cup on"
        return
    if clause.destinations:
        dest_token = clause.destinations[-1]
    else:
        dest_token = locations.pop() if locations else x.dest_from(later)
    if dest_token is None:
        raise ParseError(f"put it where? Say a location ({x.location_list()})",
                         clause.verb)
    _deliver(x, clause, clause.sources + locations, dest_token)


def _move(x: Expander, clause: Clause, later: list[Clause]) -> None:
    """'move/carry/transfer X (from A) to B': a put; with nothing to move, a drive."""
    if not clause.refs and x.held is None and not x.last:
        _go(x, clause, later)
        return
    _put(x, clause, later)


def _deliver(x: Expander, clause: Clause, filters: list[Token], dest_token: Token) -> None:
    """The objects of ``clause`` (or the one held, or the last named) taken to a location."""
    if clause.refs:
        names = x.objects(clause, filters)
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
    dest = clause.destinations[-1] if clause.destinations else None
    if dest is not None and not (dest.kind == "deictic" and dest.value == "here"):
        _move(x, clause, later)  # "bring the red cup to the tray"
        return
    here = [t for t in clause.locations if t.kind == "deictic" and t.value == "here"]
    places = [t for t in clause.locations if t not in here]
    names = x.objects(clause, clause.sources + (places[:-1] if len(places) > 1 else places))
    if len(names) > 1:
        raise ParseError("I can bring one object at a time", clause.verb)
    x.grab(names[0], clause.verb)
    home = "home" if "home" in x.scene.locations else None
    if home is None:
        raise ParseError("this scene has no 'home' location to bring things to", clause.verb)
    x.drive(home)  # to the people: "bring me", "bring it here"


def _go(x: Expander, clause: Clause, later: list[Clause]) -> None:
    places = clause.destinations or clause.locations
    if clause.refs and places:  # "把红杯子移动到托盘": the object goes there
        _put(x, clause, later)
    elif places:
        x.drive(x.one_location(places[-1]))
    elif clause.refs:
        names = x.objects(clause, clause.sources)
        x.drive(x.where(names[0], clause.verb))
    else:
        raise ParseError(f"go where? Say a location ({x.location_list()})", clause.verb)


def _find(x: Expander, clause: Clause, later: list[Clause]) -> None:
    for name in x.objects(clause, clause.sources + clause.locations + clause.destinations):
        x.drive(x.where(name, clause.verb))
        x.add("perceive", object=name)


def _inspect(x: Expander, clause: Clause, later: list[Clause]) -> None:
    for name in x.objects(clause, clause.sources + clause.locations + clause.destinations):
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
    Intent("pick", ("pick up", "pick", "grab", "take", "get", "lift", "collect", "pick out",
                    "pick it up", "grab hold of", "picking up", "grabbing", "taking", "lifting",
                    "拿起", "抓起", "捡起", "拿", "取", "抓", "拾起", "捡", "拿走", "取走", "抓取",
                    "提起"), "grasp", _pick,
           ("pick up", "grab", "take"), "<object> [from <place>]"),
    Intent("put", ("put down", "put", "place", "drop", "set", "leave", "drop off", "set down",
                   "put back", "deposit", "store", "stack", "putting", "placing", "dropping",
                   "goes", "belongs", "pop", "stick", "toss", "throw", "plonk", "placed",
                   "put away",
                   "放到", "放在", "放进", "放入", "放", "放回", "放置", "摆到", "摆在", "摆放",
                   "丢进", "投入"), "place", _put,
           ("put", "place", "drop"), "[<object>] (on | in | into) <place>"),
    Intent("move", ("move", "carry", "transfer", "relocate", "shift", "deliver", "transport",
                    "moving", "carrying", "transferring", "delivering", "moved", "carried",
                    "搬到", "送到", "移到",
                    "移动", "搬运", "运送", "搬运到", "运送到",
                    "运到", "带到", "挪到", "拿到", "拿去", "搬去", "送去", "转移到", "转移",
                    "搬", "送", "运", "挪", "移"), "place", _move,
           ("move", "carry"), "<object> to <place>"),
    Intent("bring", ("bring me", "bring", "fetch", "hand me", "hand over", "hand", "get me",
                     "bring over", "bringing", "fetching", "brought", "can i have",
                     "could i have", "may i have", "我要", "我需要", "拿过来", "拿给我",
                     "带给我", "递给我", "带过来", "拿来", "递过来", "送过来", "取来"), "grasp",
           _bring,
           ("bring me", "fetch"), "<object>"),
    Intent("go", ("go to", "go", "move to", "drive to", "navigate to", "head to", "come to",
                  "return to", "head over to", "drive over to", "go over to", "go back to",
                  "travel to", "proceed to", "going to", "driving to", "head", "drive",
                  "return", "come", "walk", "roll", "移动到", "前往", "开到", "回到", "去", "到",
                  "走到", "开往", "过去", "回", "返回"), "navigate", _go,
           ("go to", "move to", "drive to"), "<place>"),
    Intent("find", ("look for", "search for", "find", "locate", "spot", "look at", "finding",
                    "have a look at", "take a look at",
                    "looking for", "找到", "寻找", "找", "看看", "看一下", "定位"), "perceive",
           _find, ("find", "look for"), "<object>"),
    Intent("inspect", ("inspect", "check", "examine", "verify", "quality check", "inspecting",
                       "run an inspection on", "do an inspection of", "inspection of",
                       "checking", "检查", "质检", "检验", "检测"), "inspect", _inspect,
           ("inspect", "check"), "<object>"),
    Intent("change_tool", ("change the tool to", "change tool to", "change the tool",
                           "change tool", "switch tool to", "switch tool", "swap tool",
                           "switch to", "swap to", "change to", "use", "mount", "attach",
                           "equip", "put on the tool", "switch the tool to", "swap the tool for",
                           "switch back to", "swap back to", "change back to", "switch", "swap",
                           "更换工具", "换工具", "换成", "换上", "装上", "切换到", "切换为", "换回",
                           "使用", "用", "改用"), "change_tool", _change_tool),
    Intent("stop", ("stop", "halt", "abort", "cancel", "freeze", "停止", "停下", "停", "别动",
                    "取消"), "", _stop, ("stop",), ""),
)}
