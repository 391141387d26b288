"""flexbt: a behavior-tree task executive for general-purpose factory robots."""

import os
from importlib.metadata import PackageNotFoundError, version

# Headless rendering unless the user chose a backend; must precede any import of mujoco.
os.environ.setdefault("MUJOCO_GL", "egl")

try:
    __version__ = version("flexbt")
except PackageNotFoundError:  # running from a source tree that is not installed
    __version__ = "0.0.0+source"

__all__ = ["__version__"]
