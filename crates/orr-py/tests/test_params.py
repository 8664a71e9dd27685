"""params.rs: orr.FieldParams."""

from __future__ import annotations

import pytest

import orr


def test_paper_is_table_one() -> None:
    p = orr.FieldParams.paper()
    assert (p.tau, p.h, p.beta, p.theta, p.c_mem, p.tau_mem) == (0.2, -0.05, 50.0, 0.5, 0.2, 2.0)
    assert (p.c_glob, p.noise_q, p.noise_seed, p.substeps) == (0.0, 0.0, 0, 1)


def test_defaults_equal_paper_and_eq_compares_values() -> None:
    assert orr.FieldParams() == orr.FieldParams.paper()
    assert orr.FieldParams(tau=0.3) != orr.FieldParams.paper()
    assert orr.FieldParams(tau=0.2, h=-0.05, beta=50.0, theta=0.5, c_mem=0.2, tau_mem=2.0) == orr.FieldParams.paper()


def test_extras_round_trip() -> None:
    p = orr.FieldParams(c_glob=0.5, noise_q=0.01, noise_seed=7, substeps=4)
    assert (p.c_glob, p.noise_q, p.noise_seed, p.substeps) == (0.5, 0.01, 7, 4)


def test_repr_reads_back() -> None:
    p = orr.FieldParams(tau=0.25, substeps=2)
    assert repr(p).startswith("FieldParams(tau=0.25, h=-0.05, beta=50.0,")
    assert eval(repr(p), {"FieldParams": orr.FieldParams}) == p


def test_arguments_are_keyword_only() -> None:
    with pytest.raises(TypeError):
        orr.FieldParams(0.2)  # type: ignore[call-arg]


def test_frozen() -> None:
    p = orr.FieldParams.paper()
    with pytest.raises(AttributeError):
        p.tau = 1.0  # type: ignore[misc]


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"tau": 0.0}, "tau must be finite and > 0 s, got 0"),
        ({"beta": -1.0}, "beta must be finite and > 0, got -1"),
        ({"h": float("nan")}, "h must be finite, got NaN"),
        ({"substeps": 0}, "substeps must be >= 1, got 0"),
        ({"noise_q": -0.1}, "noise_q must be finite and >= 0, got -0.1"),
    ],
)
def test_invalid_values_are_rejected_with_the_core_message(kwargs: dict[str, float], message: str) -> None:
    with pytest.raises(orr.InvalidParameterError) as info:
        orr.FieldParams(**kwargs)  # type: ignore[arg-type]
    assert str(info.value) == message
