"""Tree views for people: the text tree that ``show``, the shell and ``do --dry-run`` print (each
skill with its arguments, a legend for the composite markers), and a picture of it (PNG, drawn
with OpenCV: no Graphviz to install)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any
from xml.sax.saxutils import escape

import cv2
import numpy as np
import py_trees

from flexbt.errors import FlexbtError
from flexbt.trees.any_order import AnyOrder

Behaviour = py_trees.behaviour.Behaviour
STATUS = {"SUCCESS": "✔", "FAILURE": "✘", "RUNNING": "…", "INVALID": "·"}
LEGEND = ("legend: [-] sequence: its children in order, until one fails · [o] selector: the "
          "first child that succeeds · /_/ parallel: all at once · [~] any order: each child "
          "once, the next where no one is · -^- decorator · --> skill")


def marker(node: Behaviour) -> str:
    """py_trees' markers: [-] sequence, [o] selector, /_/ parallel, -^- decorator, --> skill;
    flexbt's [~] any order."""
    if isinstance(node, AnyOrder):
        return "[~]"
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
         "[~]": (180, 225, 235),
         "-^-": (200, 200, 200), "-->": (250, 250, 250)}   # BGR
_EDGE = {"SUCCESS": (40, 160, 40), "FAILURE": (40, 40, 220), "RUNNING": (0, 170, 230),
         "INVALID": (60, 60, 60)}                           # BGR
_DECORATORS = ("Retry", "Repeat", "SimTimeout", "Timeout", "Inverter", "FailureIsSuccess",
               "SuccessIsFailure", "Decorator")
_KIND_MARKS = {"Sequence": "[-]", "Selector": "[o]", "Parallel": "/_/", "AnyOrder": "[~]"}


@dataclass(frozen=True)
class Box:
    """One node as drawn: its marker, name, arguments and status, under its parent."""

    id: int
    parent: int | None
    marker: str
    name: str
    args: str
    status: str = "INVALID"


def boxes(root: Behaviour, statuses: bool = False) -> list[Box]:
    """A live tree's nodes (pre-order), to draw."""
    ids = {id(n): k for k, n in enumerate(root.iterate())}
    return [Box(ids[id(n)], ids[id(n.parent)] if n.parent is not None and id(n.parent) in ids
                else None, marker(n), n.name, arguments(n),
                n.status.name if statuses else "INVALID") for n in root.iterate()]


def recorded_boxes(nodes: list[dict[str, Any]]) -> list[Box]:
    """A recorded tree's nodes (``replay.state_at``'s ``tree``), to draw with their statuses."""
    out = []
    for n in nodes:
        kind = n.get("kind", "")
        mark = _KIND_MARKS.get(kind, "-^-" if kind in _DECORATORS else "-->")
        params = n.get("params") or {}
        args = " ".join(f"{k}={v}" for k, v in params.items() if v not in ("", None))
        out.append(Box(n["id"], n["parent"] if n["parent"] is not None and n["parent"] >= 0
                       else None, mark, n["name"], args, n.get("status", "INVALID")))
    return out


def _text_width(text: str) -> int:
    return cv2.getTextSize(text, _FONT, _SCALE, _THICK)[0][0]


def _layout(nodes: list[Box]) -> tuple[dict[int, tuple[int, int, int]], int, int]:
    """Each node's (x, y, width): children below their parent, left to right in order."""
    children: dict[int | None, list[Box]] = {}
    for n in nodes:
        children.setdefault(n.parent, []).append(n)
    width = {n.id: max(_text_width(f"{n.marker} {n.name}"), _text_width(n.args)) + 2 * _PAD
             for n in nodes}
    place: dict[int, tuple[int, int, int]] = {}

    def layout(node: Box, x: int, depth: int) -> int:
        kids = children.get(node.id, [])
        y = _GAP_Y + depth * (_BOX_H + _GAP_Y)
        if not kids:
            place[node.id] = (x, y, width[node.id])
            return width[node.id]
        used = 0
        for kid in kids:
            used += layout(kid, x + used, depth + 1) + _GAP_X
        used -= _GAP_X
        span = max(used, width[node.id])
        place[node.id] = (x + (span - width[node.id]) // 2, y, width[node.id])
        return span

    roots = children.get(None, [])
    if not roots:
        raise FlexbtError("a tree with no root to draw")
    total = layout(roots[0], _GAP_X, 0) + 2 * _GAP_X
    height = max(y for _, y, _ in place.values()) + _BOX_H + _GAP_Y
    return place, total, height


def draw_png(nodes: list[Box], path: str | Path) -> Path:
    """The tree as a PNG: a box per node (its kind by colour and marker, its name and
    arguments, its status by the border's colour)."""
    path = Path(path)
    if path.suffix.lower() != ".png":
        raise FlexbtError(f"{path}: the picture is a PNG; give a name ending in .png")
    place, total, height = _layout(nodes)
    image = np.full((height, total, 3), 255, np.uint8)
    for n in nodes:
        x, y, w = place[n.id]
        if n.parent is not None:
            px, py, pw = place[n.parent]
            cv2.line(image, (px + pw // 2, py + _BOX_H), (x + w // 2, y), (90, 90, 90), 1,
                     cv2.LINE_AA)
    for n in nodes:
        x, y, w = place[n.id]
        cv2.rectangle(image, (x, y), (x + w, y + _BOX_H), _FILL[n.marker], -1)
        cv2.rectangle(image, (x, y), (x + w, y + _BOX_H), _EDGE[n.status],
                      1 if n.status == "INVALID" else 3)
        cv2.putText(image, f"{n.marker} {n.name}", (x + _PAD, y + 18), _FONT, _SCALE, (0, 0, 0),
                    _THICK, cv2.LINE_AA)
        cv2.putText(image, n.args, (x + _PAD, y + 36), _FONT, _SCALE, (70, 70, 70), _THICK,
                    cv2.LINE_AA)
    path.parent.mkdir(parents=True, exist_ok=True)
    if not cv2.imwrite(str(path), image):
        raise FlexbtError(f"{path}: could not write the picture")
    return path


def draw_svg(nodes: list[Box], path: str | Path) -> Path:
    """The same picture as an SVG (text a browser shows and searches)."""
    path = Path(path)
    if path.suffix.lower() != ".svg":
        raise FlexbtError(f"{path}: give a name ending in .svg")
    place, total, height = _layout(nodes)

    def rgb(bgr: tuple[int, int, int]) -> str:
        return f"rgb({bgr[2]},{bgr[1]},{bgr[0]})"

    parts = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{total}" height="{height}" '
             f'font-family="sans-serif" font-size="12">',
             f'<rect width="{total}" height="{height}" fill="white"/>']
    for n in nodes:
        x, y, w = place[n.id]
        if n.parent is not None:
            px, py, pw = place[n.parent]
            parts.append(f'<line x1="{px + pw // 2}" y1="{py + _BOX_H}" x2="{x + w // 2}" '
                         f'y2="{y}" stroke="rgb(90,90,90)"/>')
    for n in nodes:
        x, y, w = place[n.id]
        stroke = 1 if n.status == "INVALID" else 3
        parts.append(f'<g><title>{escape(n.name)}: {n.status.lower()}</title>'
                     f'<rect x="{x}" y="{y}" width="{w}" height="{_BOX_H}" '
                     f'fill="{rgb(_FILL[n.marker])}" stroke="{rgb(_EDGE[n.status])}" '
                     f'stroke-width="{stroke}"/>'
                     f'<text x="{x + _PAD}" y="{y + 18}">{escape(f"{n.marker} {n.name}")}</text>'
                     f'<text x="{x + _PAD}" y="{y + 36}" fill="rgb(70,70,70)">'
                     f'{escape(n.args)}</text></g>')
    parts.append("</svg>")
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("\n".join(parts) + "\n", encoding="utf-8")
    return path


def tree_png(root: Behaviour, path: str | Path) -> Path:
    """A live tree as a PNG."""
    return draw_png(boxes(root), path)


def tree_svg(root: Behaviour, path: str | Path) -> Path:
    """A live tree as an SVG."""
    return draw_svg(boxes(root), path)


def recorded_tree_png(nodes: list[dict[str, Any]], path: str | Path) -> Path:
    """A recorded tree at one tick, with its statuses, as a PNG or (by the name) an SVG."""
    drawn = recorded_boxes(nodes)
    return draw_svg(drawn, path) if str(path).lower().endswith(".svg") else draw_png(drawn, path)
