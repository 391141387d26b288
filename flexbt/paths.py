"""Where flexbt's built-in assets live (installed wheel or source checkout)."""

from __future__ import annotations

from pathlib import Path

_PACKAGE = Path(__file__).resolve().parent


def robots_dir() -> Path:
    """The built-in ``robots/`` folder (robot descriptions and ``scenes/``)."""
    installed = _PACKAGE / "_data" / "robots"
    return installed if installed.is_dir() else _PACKAGE.parent / "robots"


def scenes_dir() -> Path:
    return robots_dir() / "scenes"


def skills_dir() -> Path:
    """The built-in ``skills/`` folder (imported as :mod:`flexbt.builtin_skills`)."""
    installed = _PACKAGE / "_data" / "skills"
    return installed if installed.is_dir() else _PACKAGE.parent / "skills"


def builtin_configs(folder: Path) -> dict[str, Path]:
    """The configs of a folder of built-ins: ``<folder>/<name>/<name>.yaml``, by name."""
    return {cfg.stem: cfg for cfg in sorted(folder.glob("*/*.yaml")) if cfg.stem == cfg.parent.name}


def resolve_config(kind: str, name_or_path: str, folder: Path) -> Path:
    """A built-in's name (from ``folder``), or the path of a config YAML of that kind."""
    from flexbt.errors import ConfigError, UnknownNameError

    path = Path(name_or_path)
    if path.suffix in (".yaml", ".yml"):
        if not path.is_file():
            raise ConfigError(f"{path}: {kind} config not found")
        return path
    found = builtin_configs(folder)
    if name_or_path not in found:
        raise UnknownNameError(kind, name_or_path, found)
    return found[name_or_path]


def state_path(name: str) -> Path:
    """A file under flexbt's state directory (``$XDG_STATE_HOME/flexbt``: the shell's history,
    the order queue)."""
    import os

    base = Path(os.environ.get("XDG_STATE_HOME") or Path.home() / ".local" / "state")
    return base / "flexbt" / name


def cache_path(name: str) -> Path:
    """A file or folder under flexbt's cache directory (``$XDG_CACHE_HOME/flexbt``: the
    self-collision pairs, converted meshes): safe to delete, made again when needed."""
    import os

    base = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache")
    return base / "flexbt" / name
