"""YAML loading: plain data reads back equal, positions are kept, no code is run."""

import pytest
import yaml
from hypothesis import given
from hypothesis import strategies as st

from flexbt import yamlio
from flexbt.errors import ConfigError

_scalars = st.one_of(st.none(), st.booleans(), st.integers(-10**6, 10**6),
                     st.floats(allow_nan=False, allow_infinity=False, width=32),
                     st.text(st.characters(codec="utf-8", exclude_categories=["Cs", "Cc"]),
                             max_size=12))
_data = st.recursive(_scalars, lambda inner: st.one_of(
    st.lists(inner, max_size=4),
    st.dictionaries(st.text(st.characters(categories=["L", "N"]), min_size=1, max_size=8), inner,
                    max_size=4)), max_leaves=20)


@given(_data)
def test_round_trip(value):
    assert yamlio.loads(yaml.safe_dump(value, allow_unicode=True)) == value


def test_positions_are_kept():
    data = yamlio.loads("a: 1\nb:\n  - x\n  - {c: 2}\n", "f.yaml")
    assert data.where("b") == "f.yaml:2:1"
    assert data["b"].where(1) == "f.yaml:4:5"


def test_duplicate_key_is_an_error():
    with pytest.raises(ConfigError, match="f.yaml:2:1: duplicate key 'a'"):
        yamlio.loads("a: 1\na: 2\n", "f.yaml")


def test_no_python_objects():
    with pytest.raises(ConfigError, match="f.yaml"):
        yamlio.loads("a: !!python/object/apply:os.system ['true']\n", "f.yaml")


def test_missing_file(tmp_path):
    with pytest.raises(ConfigError, match="file not found"):
        yamlio.load(tmp_path / "nope.yaml")
