"""Load a robot model file (MJCF or URDF) into MuJoCo, with clear errors.

The same file is handed to Pinocchio by :mod:`flexbt.robot.model`; this module is MuJoCo's side.
"""

from __future__ import annotations

import re
from pathlib import Path

import mujoco

from flexbt.errors import ModelError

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
    text = resolve_packages(text, package_dirs or (path.parent,))
    return resolve_relative(text, path.parent.resolve())


def load_mjspec(path: Path, package_dirs: tuple[Path, ...] = (),
                inertia_from_geometry: bool = False) -> mujoco.MjSpec:
    """Parse the robot file into an editable MuJoCo spec; ``inertia_from_geometry``: every
    link's mass and inertia computed from its collision shapes (for descriptions whose links
    have none, or inertias MuJoCo refuses)."""
    if not path.is_file():
        raise ModelError(f"{path}: model file not found")
    fmt = model_format(path)
    try:
        if fmt == "mjcf":
            spec = mujoco.MjSpec.from_file(str(path))
        else:
            text = urdf_text(path, package_dirs)
            text = re.sub(r"(<robot\b[^>]*>)", r"\1" + _URDF_MUJOCO_TAG, text, count=1)
            spec = mujoco.MjSpec.from_string(text)
    except ValueError as exc:
        raise ModelError(f"{path}: MuJoCo could not load the model: {exc}{_hint(exc)}") from None
    if inertia_from_geometry:
        spec.compiler.inertiafromgeom = mujoco.mjtInertiaFromGeom.mjINERTIAFROMGEOM_TRUE
    return spec


def _hint(exc: Exception) -> str:
    """What to do about an error MuJoCo gives for many published descriptions."""
    text = str(exc).lower()
    if "inertia" in text or "mass" in text:
        return ("; many published descriptions have links with no or inconsistent inertia: set "
                "'inertia: from_geometry' in the robot config to compute them from the links' "
                "collision shapes")
    return ""


def compile_spec(spec: mujoco.MjSpec, source: Path | str) -> mujoco.MjModel:
    try:
        return spec.compile()
    except ValueError as exc:
        raise ModelError(f"{source}: MuJoCo could not compile the model: {exc}{_hint(exc)}"
                         ) from None
