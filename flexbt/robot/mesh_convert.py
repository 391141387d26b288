"""Meshes MuJoCo cannot read, converted for it: COLLADA (``.dae``), common in published URDFs
(Kinova's, TIAGo's), becomes STL through trimesh, cached by the file's content. Pinocchio reads
the original itself (assimp); ``flexbt robots check`` confirms the two agree."""

from __future__ import annotations

import hashlib
import os
import re
from pathlib import Path

from flexbt.errors import ModelError
from flexbt.paths import cache_path

CONVERTED = (".dae",)  # what MuJoCo has no decoder for


def converted(path: Path) -> Path:
    """An STL of the mesh at ``path`` (made once, kept under :func:`cache_dir`)."""
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise ModelError(f"{path}: cannot read the mesh: {exc.strerror}") from None
    out = cache_path("meshes") / f"{path.stem}-{hashlib.sha256(data).hexdigest()[:16]}.stl"
    if out.is_file():
        return out
    try:
        import trimesh
    except ImportError:
        raise ModelError(f"{path}: MuJoCo cannot read {path.suffix} meshes and trimesh, which "
                         "converts them, is not installed: pip install trimesh pycollada") from None
    try:
        mesh = trimesh.load(str(path), force="mesh")
    except Exception as exc:  # trimesh raises many kinds for a broken file
        raise ModelError(f"{path}: could not read the mesh to convert it for MuJoCo ({exc}); "
                         "convert it to STL or OBJ yourself and point the URDF at that") from None
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_suffix(f".{os.getpid()}.tmp")
    mesh.export(str(tmp), file_type="stl")
    tmp.replace(out)  # whole or not at all: another process may be converting it too
    return out


def for_mujoco(text: str) -> str:
    """The URDF text with every mesh of a kind MuJoCo cannot read replaced by its conversion
    (file names must already be absolute)."""

    def repl(match: re.Match[str]) -> str:
        name = Path(match.group(2))
        if name.suffix.lower() not in CONVERTED or not name.is_absolute():
            return match.group(0)
        return f"{match.group(1)}{converted(name)}{match.group(3)}"

    return re.sub(r"""(filename\s*=\s*["'])([^"']+)(["'])""", repl, text)
