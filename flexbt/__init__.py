"""flexbt: a behavior-tree task executive for general-purpose factory robots."""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("flexbt")
except PackageNotFoundError:  # running from a source tree that is not installed
    __version__ = "0.0.0+source"

__all__ = ["__version__"]
