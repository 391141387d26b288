"""Failure classes, from the reasons a run recorded (the skills' feedback messages)."""

from __future__ import annotations

from typing import Any

# (class, words in a reason), first match wins: specific before general
CLASSES: tuple[tuple[str, tuple[str, ...]], ...] = (
    ("safety violation", ("safety violation:",)),
    ("protective stop", ("protective stop for",)),
    ("robot-robot collision", ("robot-robot collision",)),
    ("deadlock", ("deadlock:",)),
    ("resource starvation", ("resource starvation:",)),
    ("traffic jam", ("traffic:",)),
    ("timeout", ("took longer than", "time limit", "timed out")),
    ("perception miss", ("in view of", "not seen in", "has not been perceived")),
    ("grasp slip", ("no longer between the fingers", "no longer in the hand", "nothing held",
                    "not a firm hold", "not holding", "slipped", "dropped")),
    ("IK / planning failure", ("IK", "no collision-free path", "no motion", "collides between",
                               "is in collision", "no place to stand", "no free spot",
                               "cannot stow", "cannot clear", "unreachable", "no base pose",
                               "straight-line move", "singularity", "joint limit")),
    ("collision", ("tracking error", "blocked", "collision", "did not settle")),
    ("inspection reject", ("fails inspection",)),
    ("interrupted", ("interrupted",)),
)
OTHER = "other"
EXPECTATION = "expectation not met"


def classify_reason(reason: str) -> str:
    for name, words in CLASSES:
        if any(w in reason for w in words):
            return name
    return OTHER


def classify(failures: list[dict[str, Any]], expectations: list[dict[str, Any]]) -> str:
    """The class of a failed trial: the latest classified skill failure (the one recovery did
    not get past), else an unmet expectation, else 'other'."""
    classes = [classify_reason(f.get("reason", "")) for f in failures]
    known = [c for c in classes if c != OTHER]
    if known:
        return known[-1]
    if any(not e.get("ok", True) for e in expectations):
        return EXPECTATION
    return OTHER
