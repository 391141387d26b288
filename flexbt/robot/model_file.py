"""Load a robot model file (MJCF or URDF) into MuJoCo, with clear errors.

The same file is handed to Pinocchio by :mod:`flexbt.robot.model`; this module is MuJoCo's side.
"""

from __future__ import annotations

import math
import re
from pathlib import Path

import mujoco
import numpy as np

from flexbt.errors import ModelError
from flexbt.robot.mesh_convert import for_mujoco

# MuJoCo's URDF reader: keep fixed links as bodies (TCP frames live there), collision geometry only.
_URDF_MUJOCO_TAG = (
    '<mujoco><compiler fusestatic="false" discardvisual="true" strippath="false" '
    'balanceinertia="true" autolimits="true"/></mujoco>'
)


def model_format(path: Path) -> str:
    suffix = path.suffix.lower()
    if suffix == ".xml":
        return "mjcf"
    if suffix == ".urdf":
        return "urdf"
    raise ModelError(f"{path}: unknown model format '{suffix}'; formats are: .urdf, .xml (MJCF)")


def resolve_packages(text: str, package_dirs: tuple[Path, ...]) -> str:
    """Replace ``package://NAME/...`` with the first package dir holding that path."""

    def repl(match: re.Match[str]) -> str:
        rel = match.group(1)
        for base in package_dirs:
            if (base / rel).exists():
                return str(base / rel)
            parts = Path(rel).parts  # package://<pkg>/<rest>: try without the package name
            if len(parts) > 1 and (base / Path(*parts[1:])).exists():
                return str(base / Path(*parts[1:]))
        return str(package_dirs[0] / rel) if package_dirs else rel

    return re.sub(r"package://([^\"'<>\s]+)", repl, text)


def package_roots() -> tuple[Path, ...]:
    """Where ``package://NAME/`` is looked for, as ROS 2 finds a package's share folder:
    ``ROS_PACKAGE_PATH``'s folders, ``AMENT_PREFIX_PATH``'s ``share/``, and the ``share/`` of
    the cmeel prefix in the Python environment (where pip puts robot packages such as
    example-robot-data, Pinocchio's own)."""
    import os
    import sys

    roots = [Path(p) for p in os.environ.get("ROS_PACKAGE_PATH", "").split(os.pathsep) if p]
    roots += [Path(p) / "share" for p in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep)
              if p]
    roots += [Path(p) / "cmeel.prefix" / "share" for p in sys.path if p]
    return tuple(dict.fromkeys(r for r in roots if r.is_dir()))


def locate(value: str, base: Path) -> Path:
    """A path a config names: ``package://NAME/REST`` (found under :func:`package_roots`), or
    a path relative to ``base`` (the config's folder)."""
    if not value.startswith("package://"):
        return (base / value).resolve()
    rel = Path(value[len("package://"):])
    roots = package_roots()
    for root in roots:
        if (root / rel).exists():
            return (root / rel).resolve()
    looked = ", ".join(str(r) for r in roots) or "(no ROS_PACKAGE_PATH, AMENT_PREFIX_PATH or " \
                                                "cmeel prefix found)"
    raise ModelError(f"{value}: package '{rel.parts[0]}' not found; looked in: {looked}. Install "
                     "it (pip install example-robot-data, for its robots) or add its parent "
                     "folder to ROS_PACKAGE_PATH")


def find_package_dirs(path: Path) -> tuple[Path, ...]:
    """Where the ``package://NAME/`` paths of the URDF at ``path`` lead, found as ROS does
    without a workspace: a folder above the file named NAME, or holding a package.xml whose
    <name> is NAME (then the folder above it, or it), or under ``ROS_PACKAGE_PATH``."""
    import os

    try:
        names = set(re.findall(r"package://([^/\"'<>\s]+)/", path.read_text(encoding="utf-8")))
    except OSError:
        return ()
    found: list[Path] = []
    roots = [Path(p) for p in os.environ.get("ROS_PACKAGE_PATH", "").split(os.pathsep) if p]
    for name in sorted(names):
        for folder in [*path.resolve().parents, *roots]:
            manifest = folder / "package.xml"
            if folder.name == name:
                found.append(folder.parent)
                break
            if manifest.is_file() and f"<name>{name}</name>" in \
                    manifest.read_text(encoding="utf-8", errors="replace"):
                found.append(folder)  # package:// with the package's own name dropped
                break
            if (folder / name).is_dir():
                found.append(folder)
                break
    return tuple(dict.fromkeys(found))


CONTINUOUS_RANGE = 2 * math.pi  # a continuous joint planned within one turn either way
_CONTINUOUS = re.compile(r"<joint\b[^>]*?(type\s*=\s*[\"']continuous[\"'])[^>]*>.*?</joint>",
                         re.S)


def bounded_continuous(text: str) -> str:
    """Continuous joints as revolute ones within +-``CONTINUOUS_RANGE``: Pinocchio gives a
    continuous joint two coordinates (cos, sin) where MuJoCo and the planner count one angle;
    a turn either way of the start is room enough for any motion planned here."""
    lim = f'lower="{-CONTINUOUS_RANGE:.6f}" upper="{CONTINUOUS_RANGE:.6f}"'

    def repl(match: re.Match[str]) -> str:
        kind = match.group(1)
        joint = match.group(0).replace(kind, kind.replace("continuous", "revolute"), 1)
        limit = re.search(r"<limit\b[^>]*>", joint)
        if limit and "lower" in limit.group(0) and "upper" in limit.group(0):
            return joint  # its own bounds, as written
        if limit:
            return re.sub(r"<limit\b", f"<limit {lim}", joint, count=1)
        return joint.replace("</joint>", f'<limit {lim} effort="0" velocity="1"/></joint>', 1)

    return _CONTINUOUS.sub(repl, text)


def resolve_relative(text: str, folder: Path) -> str:
    """Mesh (and other) file names written relative to the URDF made absolute: MuJoCo, given the
    text, would look for them from the current directory, not beside the file."""

    def repl(match: re.Match[str]) -> str:
        name = match.group(2)
        if "://" in name or Path(name).is_absolute():
            return match.group(0)
        return f"{match.group(1)}{(folder / name).resolve()}{match.group(3)}"

    return re.sub(r"""(filename\s*=\s*["'])([^"']+)(["'])""", repl, text)


def urdf_text(path: Path, package_dirs: tuple[Path, ...]) -> str:
    """The URDF with package paths and relative file names resolved (for MuJoCo and Pinocchio
    alike)."""
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise ModelError(f"{path}: cannot read: {exc.strerror}") from None
    text = bounded_continuous(text)
    text = resolve_packages(text, (*package_dirs, *find_package_dirs(path)) or (path.parent,))
    return resolve_relative(text, path.parent.resolve())


_MIN_INERTIA = 1e-12


def _refused(body: mujoco.MjsBody) -> bool:
    """Would MuJoCo refuse this body's inertia as written (no mass, or not positive definite)?"""
    if body.mass <= _MIN_INERTIA:
        return True
    f = body.fullinertia
    if not np.isnan(f[0]):
        tensor = np.array([[f[0], f[3], f[4]], [f[3], f[1], f[5]], [f[4], f[5], f[2]]])
        return float(np.linalg.eigvalsh(tensor).min()) <= _MIN_INERTIA
    return float(np.min(body.inertia)) <= _MIN_INERTIA


def repair_inertia(spec: mujoco.MjSpec) -> list[str]:
    """The bodies whose inertias MuJoCo would refuse take theirs from their collision shapes
    (a body with none: a 1 g point mass); every other keeps what the file says. Their names."""
    fixed = [b.name for b in spec.bodies if b.name != "world" and _refused(b)]
    if not fixed:
        return fixed
    shapes = spec.copy()  # every body's inertia from its shapes, to take the refused ones'
    shapes.compiler.inertiafromgeom = mujoco.mjtInertiaFromGeom.mjINERTIAFROMGEOM_TRUE
    for body in shapes.bodies:
        body.explicitinertial, body.fullinertia = False, np.full(6, np.nan)
    model = shapes.compile()
    for name in fixed:
        body, b = spec.body(name), model.body(name).id
        body.fullinertia = np.full(6, np.nan)
        if model.body_mass[b] > _MIN_INERTIA:
            body.mass, body.inertia = float(model.body_mass[b]), model.body_inertia[b].copy()
            body.ipos, body.iquat = model.body_ipos[b].copy(), model.body_iquat[b].copy()
        else:  # no shapes either: a gram at the frame
            body.mass, body.inertia = 1e-3, np.full(3, 1e-9)
    return fixed


INERTIA_CHOICES = ("as_written", "repaired", "from_geometry")


def load_mjspec(path: Path, package_dirs: tuple[Path, ...] = (),
                inertia: str = "as_written") -> mujoco.MjSpec:
    """Parse the robot file into an editable MuJoCo spec. ``inertia``: as the file writes it;
    ``repaired``: the links whose inertias MuJoCo refuses get theirs from their shapes; or
    ``from_geometry``: every link's mass and inertia from its collision shapes."""
    if inertia not in INERTIA_CHOICES:
        raise ModelError(f"unknown inertia '{inertia}'; choices are: "
                         f"{', '.join(INERTIA_CHOICES)}")
    if not path.is_file():
        raise ModelError(f"{path}: model file not found")
    fmt = model_format(path)
    try:
        if fmt == "mjcf":
            spec = mujoco.MjSpec.from_file(str(path))
        else:
            text = for_mujoco(urdf_text(path, package_dirs))
            text = re.sub(r"(<robot\b[^>]*>)", r"\1" + _URDF_MUJOCO_TAG, text, count=1)
            spec = mujoco.MjSpec.from_string(text)
    except ValueError as exc:
        raise ModelError(f"{path}: MuJoCo could not load the model: {exc}{_hint(exc)}") from None
    if inertia == "repaired":
        repair_inertia(spec)
    if inertia == "from_geometry":
        spec.compiler.inertiafromgeom = mujoco.mjtInertiaFromGeom.mjINERTIAFROMGEOM_TRUE
        for body in spec.bodies:  # what the file wrote is checked even when replaced: unset it
            body.explicitinertial = False
            body.fullinertia = np.full(6, np.nan)
    return spec


def _hint(exc: Exception) -> str:
    """What to do about an error MuJoCo gives for many published descriptions."""
    text = str(exc).lower()
    if "inertia" in text or "mass" in text:
        return ("; many published descriptions have links with no or inconsistent inertia: set "
                "'inertia: repaired' in the robot config (those links' inertias from their "
                "collision shapes) or 'inertia: from_geometry' (every link's)")
    return ""


def compile_spec(spec: mujoco.MjSpec, source: Path | str) -> mujoco.MjModel:
    try:
        return spec.compile()
    except ValueError as exc:
        raise ModelError(f"{source}: MuJoCo could not compile the model: {exc}{_hint(exc)}"
                         ) from None
