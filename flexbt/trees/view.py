"""Tree views for people: the text tree that ``show``, the shell and ``do --dry-run`` print (each
skill with its arguments, a legend for the composite markers), and a picture of it (PNG, drawn
with OpenCV: no Graphviz to install)."""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np
import py_trees

from flexbt.errors import FlexbtError

Behaviour = py_trees.behaviour.Behaviour
STATUS = {"SUCCESS": "✔", "FAILURE": "✘", "RUNNING": "…", "INVALID": "·"}
LEGEND = ("legend: [-] sequence: its children in order, until one fails · [o] selector: the "
          "first child that succeeds · /_/ parallel: all at once · -^- decorator · --> skill")


def marker(node: Behaviour) -> str:
    """py_trees' markers: [-] sequence, [o] selector, /_/ parallel, -^- decorator, --> skill."""
    if isinstance(node, py_trees.composites.Sequence):
        return "[-]"
    if isinstance(node, py_trees.composites.Selector):
        return "[o]"
    if isinstance(node, py_trees.composites.Parallel):
        return "/_/"
    if isinstance(node, py_trees.decorators.Decorator):
        return "-^-"
    return "-->"


def arguments(node: Behaviour) -> str:
    """A skill's arguments as given ('to=station_a'), defaults left out."""
    given = getattr(node, "given", None)
    if not given:
        return ""
    defaults = {p.name: p.default for p in getattr(node, "PARAMS", ())}
    shown = [f"{k}={v}" for k, v in given.items() if defaults.get(k, object()) != v]
    return " ".join(shown)


def label(node: Behaviour, statuses: bool = False) -> str:
    """One node's line: marker, (status,) name and arguments."""
    mark = f"{STATUS[node.status.name]} " if statuses else ""
    args = arguments(node)
    return f"{marker(node)} {mark}{node.name}" + (f"  {args}" if args else "")


def tree_text(root: Behaviour, statuses: bool = False, legend: bool = True) -> str:
    """The tree drawn in text, each node under its parent, and the legend."""
    lines = [label(root, statuses)]

    def walk(node: Behaviour, prefix: str) -> None:
        for k, child in enumerate(node.children):
            last = k == len(node.children) - 1
            lines.append(f"{prefix}{'└── ' if last else '├── '}{label(child, statuses)}")
            walk(child, prefix + ("    " if last else "│   "))

    walk(root, "")
    if legend:
        lines.append(LEGEND)
    return "\n".join(lines)


# --- the picture -----------------------------------------------------------------------------
_FONT, _SCALE, _THICK = cv2.FONT_HERSHEY_SIMPLEX, 0.45, 1
_BOX_H, _GAP_X, _GAP_Y, _PAD = 44, 16, 36, 8
_FILL = {"[-]": (235, 206, 135), "[o]": (150, 215, 150), "/_/": (200, 170, 230),
         "-^-": (200, 200, 200), "-->": (250, 250, 250)}   # BGR


def _text_width(text: str) -> int:
    return cv2.getTextSize(text, _FONT, _SCALE, _THICK)[0][0]


def tree_png(root: Behaviour, path: str | Path) -> Path:
    """The tree as a PNG: a box per node (its kind by colour and marker, its name, its
    arguments), children below their parent, left to right in order."""
    path = Path(path)
    if path.suffix.lower() != ".png":
        raise FlexbtError(f"{path}: the picture is a PNG; give a name ending in .png")
    lines = {id(n): (f"{marker(n)} {n.name}", arguments(n)) for n in root.iterate()}
    width = {k: max(_text_width(a), _text_width(b)) + 2 * _PAD for k, (a, b) in lines.items()}
    place: dict[int, tuple[int, int]] = {}

    def layout(node: Behaviour, x: int, depth: int) -> int:
        """Place ``node``'s subtree from ``x``; returns the width it takes."""
        if not node.children:
            place[id(node)] = (x, depth)
            return width[id(node)]
        used = 0
        for child in node.children:
            used += layout(child, x + used, depth + 1) + _GAP_X
        used -= _GAP_X
        span = max(used, width[id(node)])
        place[id(node)] = (x + (span - width[id(node)]) // 2, depth)
        return span

    total = layout(root, _GAP_X, 0) + 2 * _GAP_X
    depth = max(d for _, d in place.values()) + 1
    image = np.full((depth * (_BOX_H + _GAP_Y) + _GAP_Y, total, 3), 255, np.uint8)
    for node in root.iterate():
        x, d = place[id(node)]
        y = _GAP_Y + d * (_BOX_H + _GAP_Y)
        for child in node.children:
            cx, cd = place[id(child)]
            cv2.line(image, (x + width[id(node)] // 2, y + _BOX_H),
                     (cx + width[id(child)] // 2, _GAP_Y + cd * (_BOX_H + _GAP_Y)),
                     (90, 90, 90), 1, cv2.LINE_AA)
        w = width[id(node)]
        cv2.rectangle(image, (x, y), (x + w, y + _BOX_H), _FILL[marker(node)], -1)
        cv2.rectangle(image, (x, y), (x + w, y + _BOX_H), (60, 60, 60), 1)
        name, args = lines[id(node)]
        cv2.putText(image, name, (x + _PAD, y + 18), _FONT, _SCALE, (0, 0, 0), _THICK,
                    cv2.LINE_AA)
        cv2.putText(image, args, (x + _PAD, y + 36), _FONT, _SCALE, (70, 70, 70), _THICK,
                    cv2.LINE_AA)
    path.parent.mkdir(parents=True, exist_ok=True)
    if not cv2.imwrite(str(path), image):
        raise FlexbtError(f"{path}: could not write the picture")
    return path
