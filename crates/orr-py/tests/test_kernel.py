"""kernel.rs: orr.Kernel."""

from __future__ import annotations

import numpy as np
import pytest

import orr


def test_from_array_keeps_the_weights_as_float32() -> None:
    w = np.arange(15, dtype=np.float64).reshape(3, 5)
    k = orr.Kernel.from_array(w)
    assert k.shape == (3, 5)
    assert k.weights.dtype == np.float32
    assert k.weights.shape == (3, 5)
    np.testing.assert_array_equal(k.weights, w.astype(np.float32))
    assert k.sum == pytest.approx(w.sum())
    assert k.cell_size_m is None


def test_from_array_accepts_nested_lists() -> None:
    assert orr.Kernel.from_array([[0.0, 1.0, 0.0]]).shape == (1, 3)


def test_weights_are_a_read_only_view_owned_by_the_kernel() -> None:
    k = orr.Kernel.gaussian(c=1.0, sigma_cells=1.0)
    w = k.weights
    assert not w.flags.writeable
    assert id(w.base) == id(k)
    with pytest.raises(ValueError):
        w[0, 0] = 1.0
    with pytest.raises(ValueError):
        w.setflags(write=True)


def test_from_array_rejects_even_sizes_with_the_core_message() -> None:
    with pytest.raises(orr.KernelError, match=r"^explicit kernel must have odd sizes so it has a centre cell, got 3 x 4"):
        orr.Kernel.from_array(np.zeros((3, 4)))


def test_from_array_rejects_other_ranks() -> None:
    with pytest.raises(orr.KernelError, match=r"must be a 2-D array, got 1 dimension\(s\) with shape \(3,\)"):
        orr.Kernel.from_array(np.zeros(3))


def test_from_array_rejects_nan() -> None:
    w = np.zeros((3, 3))
    w[1, 2] = np.nan
    with pytest.raises(orr.NonFiniteError, match="kernel value at row 1, col 2"):
        orr.Kernel.from_array(w)


def test_gaussian_in_metres_integrates_to_c_and_depends_on_the_cell_size() -> None:
    k = orr.Kernel.gaussian(c=2.0, sigma_m=0.1, cell_size_m=0.05)
    assert k.sum == pytest.approx(2.0, rel=1e-3)
    assert k.cell_size_m == 0.05
    rows, cols = k.shape
    assert rows == cols and rows % 2 == 1
    w = k.weights
    assert tuple(int(i) for i in np.unravel_index(np.argmax(w), w.shape)) == (rows // 2, cols // 2)
    np.testing.assert_allclose(w, w.T)


def test_gaussian_needs_exactly_one_width() -> None:
    with pytest.raises(orr.InvalidParameterError, match="give one of sigma_m and sigma_cells"):
        orr.Kernel.gaussian(c=1.0)
    with pytest.raises(orr.InvalidParameterError, match="not both"):
        orr.Kernel.gaussian(c=1.0, sigma_m=0.1, sigma_cells=2.0)


def test_dog_is_excitatory_at_the_centre_and_inhibitory_around() -> None:
    k = orr.Kernel.dog(c_exc=2.0, sigma_exc_cells=1.0, c_inh=1.0, sigma_inh_cells=3.0)
    w = k.weights
    r = k.shape[0] // 2
    assert w[r, r] > 0
    assert w[r, r + 4] < 0
    assert k.sum == pytest.approx(1.0, rel=1e-2)
    assert k.cell_size_m is None


def test_mexican_hat_sums_to_about_zero() -> None:
    k = orr.Kernel.mexican_hat(c=1.0, sigma_cells=2.0)
    assert abs(k.sum) < 1e-2


def test_paper_eq2_defaults_to_sigma_point_seven_cells() -> None:
    k = orr.Kernel.paper_eq2()
    assert k == orr.Kernel.paper_eq2(sigma_cells=0.7)
    assert k != orr.Kernel.paper_eq2(sigma_cells=1.0)
    r = k.shape[0] // 2
    # Eq. 2 at d = 0: 2 / sqrt(3 * 0.7 * pi^(1/4)).
    assert k.weights[r, r] == pytest.approx(2.0 / np.sqrt(3 * 0.7 * np.pi**0.25), rel=1e-5)


def test_width_errors_come_from_the_core() -> None:
    with pytest.raises(orr.InvalidParameterError, match="sigma must be finite and > 0, got -1"):
        orr.Kernel.gaussian(c=1.0, sigma_cells=-1.0)
    with pytest.raises(orr.KernelError, match="exceeds the bound"):
        orr.Kernel.gaussian(c=1.0, sigma_m=100.0, cell_size_m=0.05)


def test_repr() -> None:
    assert repr(orr.Kernel.from_array([[1.0]])) == "Kernel(shape=(1, 1), sum=1.0)"
