"""Safe YAML loading that remembers where each value came from.

Mappings load as :class:`YamlMap` (a dict) and sequences as :class:`YamlList` (a list); both carry
the file and the line/column of each key or item, so that errors can say ``file:line:column``.
Only plain data is built: no tags, no code.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

import yaml

from flexbt.errors import ConfigError


class YamlMap(dict):
    """A mapping with the source position of each key."""

    source: str = "<string>"
    line: int = 1
    column: int = 1
    key_marks: dict[str, tuple[int, int]]
    value_marks: dict[str, tuple[int, int]]

    def where(self, key: str | None = None) -> str:
        """``file:line:column`` of ``key`` (or of the mapping itself)."""
        line, col = self.key_marks.get(key, (self.line, self.column)) if key else (
            self.line, self.column)
        return f"{self.source}:{line}:{col}"

    def where_value(self, key: str) -> str:
        """``file:line:column`` of the value of ``key`` (of the key, if not known)."""
        marks = getattr(self, "value_marks", {})
        if key not in marks:
            return self.where(key)
        return f"{self.source}:{marks[key][0]}:{marks[key][1]}"


class YamlList(list):
    """A sequence with the source position of each item."""

    source: str = "<string>"
    line: int = 1
    column: int = 1
    item_marks: list[tuple[int, int]]

    def where(self, index: int | None = None) -> str:
        if index is not None and 0 <= index < len(self.item_marks):
            line, col = self.item_marks[index]
        else:
            line, col = self.line, self.column
        return f"{self.source}:{line}:{col}"


# libyaml's parser where PyYAML's wheel has it (the pure-Python one took 60 ms a scene file)
SafeLoader = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


class _Loader(SafeLoader):  # type: ignore[misc, valid-type]
    """SafeLoader whose containers remember positions, with YAML 1.2 booleans: only true and
    false are booleans, so that ``on: tray`` means the word 'on'."""


_Loader.yaml_implicit_resolvers = {
    first: [(tag, regexp) for tag, regexp in resolvers if tag != "tag:yaml.org,2002:bool"]
    for first, resolvers in yaml.SafeLoader.yaml_implicit_resolvers.items()}
_Loader.add_implicit_resolver("tag:yaml.org,2002:bool",
                              re.compile(r"^(?:true|True|TRUE|false|False|FALSE)$"),
                              list("tTfF"))


def _mark(node: yaml.Node) -> tuple[int, int]:
    return node.start_mark.line + 1, node.start_mark.column + 1


def _construct_map(loader: _Loader, node: yaml.MappingNode) -> YamlMap:
    result = YamlMap()
    result.source = loader.source_name
    result.line, result.column = _mark(node)
    result.key_marks, result.value_marks = {}, {}
    loader.flatten_mapping(node)
    for key_node, value_node in node.value:
        key = loader.construct_object(key_node, deep=True)
        if not isinstance(key, str | int | float | bool):
            raise ConfigError(
                f"{loader.source_name}:{_mark(key_node)[0]}:{_mark(key_node)[1]}: "
                "mapping keys must be plain words or numbers")
        if key in result:
            line, col = _mark(key_node)
            raise ConfigError(f"{loader.source_name}:{line}:{col}: duplicate key '{key}'")
        result[key] = loader.construct_object(value_node, deep=True)
        result.key_marks[str(key)] = _mark(key_node)
        result.value_marks[str(key)] = _mark(value_node)
    return result


def _construct_seq(loader: _Loader, node: yaml.SequenceNode) -> YamlList:
    result = YamlList(loader.construct_object(child, deep=True) for child in node.value)
    result.source = loader.source_name
    result.line, result.column = _mark(node)
    result.item_marks = [_mark(child) for child in node.value]
    return result


_Loader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _construct_map)
_Loader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_SEQUENCE_TAG, _construct_seq)


def loads(text: str, source: str = "<string>") -> Any:
    """Parse YAML text; syntax errors become :class:`ConfigError` with ``source:line:column``."""
    loader = None
    try:
        loader = _Loader(text)  # its reader refuses control characters already
        loader.source_name = source
        return loader.get_single_data()
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        pos = f"{source}:{mark.line + 1}:{mark.column + 1}" if mark else source
        raise ConfigError(f"{pos}: YAML syntax error: {exc.problem or exc.context}") from None
    except yaml.reader.ReaderError as exc:
        line = text[:exc.position].count("\n") + 1
        raise ConfigError(f"{source}:{line}: a character YAML does not allow ({exc.character!r}"
                          f" at offset {exc.position}); is this a text file?") from None
    except yaml.YAMLError as exc:
        raise ConfigError(f"{source}: YAML error: {' '.join(str(exc).split())}") from None
    finally:
        if loader is not None:
            loader.dispose()


def read_text(path: str | Path) -> str:
    """A text file's content (UTF-8); a missing, unreadable or binary file is a
    :class:`ConfigError` that says which."""
    path = Path(path)
    try:
        return path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ConfigError(f"{path}: file not found") from None
    except IsADirectoryError:
        raise ConfigError(f"{path}: a folder, not a file") from None
    except UnicodeDecodeError as exc:
        line = path.read_bytes()[:exc.start].count(b"\n") + 1
        raise ConfigError(f"{path}:{line}: not UTF-8 text (byte 0x{exc.object[exc.start]:02x} at "
                          f"offset {exc.start}); save it as UTF-8") from None
    except OSError as exc:
        raise ConfigError(f"{path}: cannot read: {exc.strerror}") from None


def load(path: str | Path) -> Any:
    """Load a YAML file; a missing, unreadable or binary file is a :class:`ConfigError`."""
    return loads(read_text(path), str(path))


def where(container: Any, key: Any = None) -> str:
    """Position of ``key`` in ``container`` if it came from YAML, else ''."""
    if isinstance(container, YamlMap | YamlList):
        return container.where(key)
    return ""


def plain(node: Any) -> Any:
    """Loaded data as plain dicts (string keys) and lists, without positions: to hand on (as
    JSON, to a checker that knows no YAML)."""
    if isinstance(node, dict):
        return {str(k): plain(v) for k, v in node.items()}
    if isinstance(node, list):
        return [plain(v) for v in node]
    return node
