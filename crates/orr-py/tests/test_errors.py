"""errors.rs: one exception type per core error kind, all ValueErrors, carrying the core's message."""

from __future__ import annotations

import numpy as np
import pytest

import orr

KINDS = [
    orr.InvalidParameterError,
    orr.GridError,
    orr.ShapeError,
    orr.NonFiniteError,
    orr.KernelError,
    orr.ConfigError,
    orr.CueError,
    orr.ObjectError,
    orr.TimeError,
]


@pytest.mark.parametrize("kind", KINDS)
def test_every_kind_is_an_orr_error_and_a_value_error(kind: type) -> None:
    assert issubclass(kind, orr.OrrError)
    assert issubclass(kind, ValueError)


def test_too_many_persons_is_a_cue_error() -> None:
    assert issubclass(orr.TooManyPersonsError, orr.CueError)


def test_invalid_parameter_names_the_python_argument_and_the_value() -> None:
    with pytest.raises(orr.InvalidParameterError, match=r"^tau_mem must be finite and > 0 s, got -2$"):
        orr.FieldParams(tau_mem=-2.0)


def test_grid_error_for_an_empty_shape() -> None:
    with pytest.raises(orr.GridError, match=r"at least one row and one column, got 0 x 5"):
        orr.Field((0, 5))


def test_non_finite_reports_row_and_col() -> None:
    field = orr.Field((4, 6))
    stimulus = np.zeros((4, 6))
    stimulus[2, 3] = np.inf
    with pytest.raises(orr.NonFiniteError, match=r"stimulus value at row 2, col 3 is not finite: inf"):
        field.step(stimulus)


def test_catching_value_error_catches_orr_errors() -> None:
    with pytest.raises(ValueError):
        orr.Kernel.from_array(np.ones((2, 2)))
