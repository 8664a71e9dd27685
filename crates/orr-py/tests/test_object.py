"""object.rs: orr.Object."""

from __future__ import annotations

import pytest

import orr


def test_fields_and_defaults() -> None:
    o = orr.Object(id=3, x=0.5, y=0.25, radius=0.04, label="cube")
    assert (o.id, o.x, o.y, o.radius, o.label) == (3, 0.5, 0.25, 0.04, "cube")
    assert orr.Object(1, 0.1, 0.2, 0.03).label == ""


def test_equality_and_repr() -> None:
    a = orr.Object(1, 0.5, 0.5, 0.04, label="cube")
    assert a == orr.Object(1, 0.5, 0.5, 0.04, label="cube")
    assert a != orr.Object(1, 0.5, 0.5, 0.04, label="ball")
    assert repr(a) == 'Object(id=1, x=0.5, y=0.5, radius=0.04, label="cube")'


def test_label_is_keyword_only_and_the_object_frozen() -> None:
    with pytest.raises(TypeError):
        orr.Object(1, 0.5, 0.5, 0.04, "cube")  # type: ignore[call-arg]
    o = orr.Object(1, 0.5, 0.5, 0.04)
    with pytest.raises(AttributeError):
        o.x = 1.0  # type: ignore[misc]


def test_a_negative_id_does_not_fit() -> None:
    with pytest.raises(OverflowError):
        orr.Object(-1, 0.5, 0.5, 0.04)
