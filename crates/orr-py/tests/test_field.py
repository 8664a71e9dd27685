"""field.rs: orr.Field."""

from __future__ import annotations

import sys
import threading
import time

import numpy as np
import pytest

import orr

SHAPE = (20, 40)


def bright(row: int = 10, col: int = 30, value: float = 1.0) -> np.ndarray:
    s = np.zeros(SHAPE, dtype=np.float32)
    s[row, col] = value
    return s


def run(field: orr.Field, stimulus: np.ndarray, steps: int = 20) -> None:
    for _ in range(steps):
        field.step(stimulus, dt=0.1)


def test_starts_at_rest_with_float32_arrays_of_the_field_shape() -> None:
    field = orr.Field(SHAPE)
    for name in ("u", "u_mem", "output", "lateral"):
        a = getattr(field, name)
        assert a.dtype == np.float32, name
        assert a.shape == SHAPE, name
        assert a.flags.c_contiguous, name
    np.testing.assert_array_equal(field.u, np.float32(-0.05))
    np.testing.assert_array_equal(field.u_mem, 0.0)
    assert field.shape == SHAPE
    assert field.cell_size_m == 0.05


def test_arrays_are_read_only_views_that_follow_the_live_state() -> None:
    field = orr.Field(SHAPE)
    u = field.u
    assert id(u.base) == id(field)
    assert not u.flags.writeable and not u.flags.owndata
    with pytest.raises(ValueError):
        u[0, 0] = 1.0
    with pytest.raises(ValueError):
        u.setflags(write=True)
    snapshot = u.copy()
    field.step(bright())
    assert not np.array_equal(u, snapshot), "the view shows the new state"
    np.testing.assert_array_equal(u, field.u)


def test_a_view_keeps_the_field_alive() -> None:
    u = orr.Field(SHAPE).u
    assert u.base is not None
    assert float(u.sum()) == pytest.approx(-0.05 * 800, rel=1e-5)


def test_a_peak_forms_at_a_bright_stimulus() -> None:
    field = orr.Field(SHAPE, params=orr.FieldParams.paper(), kernel=orr.Kernel.paper_eq2())
    run(field, bright(10, 30))
    assert field.peak_index == (10, 30)
    x, y = field.peak
    assert x == pytest.approx(30.5 * 0.05) and y == pytest.approx(10.5 * 0.05)
    assert field.peak_value > 0.5
    assert float(field.u[10, 30]) == field.peak_value
    assert float(field.output[10, 30]) > 0.5
    assert float(field.u_mem[10, 30]) > 0.0


def test_output_is_the_sigmoid_of_u() -> None:
    field = orr.Field(SHAPE)
    run(field, bright(), steps=5)
    u = field.u.astype(np.float64)
    np.testing.assert_allclose(field.output, 1.0 / (1.0 + np.exp(-50.0 * (u - 0.5))), rtol=1e-4, atol=1e-6)


def test_reset_returns_to_h_and_clears_the_memory() -> None:
    params = orr.FieldParams(h=-0.3)
    field = orr.Field(SHAPE, params=params)
    run(field, bright(), steps=5)
    field.reset()
    np.testing.assert_array_equal(field.u, np.float32(-0.3))
    np.testing.assert_array_equal(field.u_mem, 0.0)


def test_relaxes_toward_h_plus_a_subthreshold_input() -> None:
    field = orr.Field((3, 3), kernel=orr.Kernel.from_array([[0.0]]))
    s = np.full((3, 3), 0.2)
    for _ in range(200):
        field.step(s, dt=0.05)
    np.testing.assert_allclose(field.u, -0.05 + 0.2, atol=1e-3)


def test_accepts_float64_lists_and_non_contiguous_arrays() -> None:
    a, b, c = orr.Field(SHAPE), orr.Field(SHAPE), orr.Field(SHAPE)
    s32 = bright()
    a.step(s32)
    b.step(s32.astype(np.float64).tolist())
    c.step(np.asfortranarray(s32.astype(np.float64)))
    np.testing.assert_array_equal(a.u, b.u)
    np.testing.assert_array_equal(a.u, c.u)


def test_stepping_with_its_own_state_is_the_same_as_with_a_copy() -> None:
    a, b = orr.Field(SHAPE), orr.Field(SHAPE)
    for f in (a, b):
        f.step(bright())
    a.step(a.u)
    b.step(b.u.copy())
    np.testing.assert_array_equal(a.u, b.u)


def test_a_transposed_stimulus_is_a_shape_error() -> None:
    field = orr.Field(SHAPE)
    with pytest.raises(orr.ShapeError, match=r"^stimulus has shape \(40, 20\), the field has shape \(20, 40\)$"):
        field.step(np.zeros((40, 20)))


def test_a_flat_stimulus_is_a_shape_error() -> None:
    with pytest.raises(orr.ShapeError, match=r"stimulus must be a 2-D array, got 1 dimension\(s\) with shape \(800,\)"):
        orr.Field(SHAPE).step(np.zeros(800))


def test_a_non_finite_stimulus_is_refused_and_leaves_the_state_intact() -> None:
    field = orr.Field(SHAPE)
    field.step(bright())
    before = field.u.copy()
    s = bright()
    s[3, 4] = np.nan
    with pytest.raises(orr.NonFiniteError, match="row 3, col 4"):
        field.step(s)
    np.testing.assert_array_equal(field.u, before)


def test_float64_values_beyond_float32_are_non_finite() -> None:
    s = np.zeros(SHAPE)
    s[0, 1] = 1e300
    # numpy warns about the overflowing cast; the field refuses the resulting inf.
    with pytest.warns(RuntimeWarning, match="overflow"), pytest.raises(orr.NonFiniteError, match="row 0, col 1"):
        orr.Field(SHAPE).step(s)


@pytest.mark.parametrize("dt", [0.0, -0.1, float("nan")])
def test_a_bad_dt_is_refused(dt: float) -> None:
    with pytest.raises(orr.InvalidParameterError, match=r"^dt must be finite and > 0 s, got "):
        orr.Field(SHAPE).step(bright(), dt=dt)


def test_softmax_sums_to_one_and_peaks_at_the_peak() -> None:
    field = orr.Field(SHAPE)
    run(field, bright(5, 7))
    p = field.softmax(temperature=0.1)
    assert p.dtype == np.float32 and p.shape == SHAPE
    assert float(p.sum(dtype=np.float64)) == pytest.approx(1.0, abs=1e-5)
    assert tuple(int(i) for i in np.unravel_index(np.argmax(p), SHAPE)) == (5, 7)
    assert p.flags.writeable and p.base is None


@pytest.mark.parametrize("t", [0.0, -1.0, float("inf")])
def test_softmax_rejects_a_bad_temperature(t: float) -> None:
    with pytest.raises(orr.InvalidParameterError, match="temperature must be finite and > 0"):
        orr.Field(SHAPE).softmax(temperature=t)


def test_margin_is_none_with_one_peak_and_positive_with_two() -> None:
    field = orr.Field(SHAPE)
    assert field.margin is None
    s = bright(10, 30, 1.0)
    s[10, 5] = 0.6
    run(field, s)
    margin = field.margin
    assert margin is not None and margin > 0.0


@pytest.mark.parametrize("engine", ["direct", "separable", "fft"])
@pytest.mark.parametrize("border", ["zero", "periodic"])
def test_every_engine_agrees_with_direct(engine: str, border: str) -> None:
    kernel = orr.Kernel.dog(c_exc=1.5, sigma_exc_cells=1.5, c_inh=1.0, sigma_inh_cells=4.0)
    ref = orr.Field(SHAPE, kernel=kernel, border=border, engine="direct")
    f = orr.Field(SHAPE, kernel=kernel, border=border, engine=engine)
    assert f.engine == engine and f.border == border
    rng = np.random.default_rng(1)
    s = rng.uniform(0.0, 1.0, SHAPE).astype(np.float32)
    run(ref, s, steps=5)
    run(f, s, steps=5)
    np.testing.assert_allclose(f.u, ref.u, rtol=1e-4, atol=1e-5)


def test_auto_engine_reports_the_one_it_chose() -> None:
    assert orr.Field(SHAPE).engine in ("direct", "separable", "fft")


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"border": "wrap"}, "border must be 'zero' or 'periodic', got \"wrap\""),
        ({"engine": "gpu"}, "engine must be 'auto', 'direct', 'separable' or 'fft', got \"gpu\""),
        ({"cell_size_m": 0.0}, "cell_size_m must be finite and > 0 m, got 0"),
    ],
)
def test_bad_construction_arguments(kwargs: dict[str, object], message: str) -> None:
    with pytest.raises(orr.InvalidParameterError) as info:
        orr.Field(SHAPE, **kwargs)  # type: ignore[arg-type]
    assert str(info.value) == message


def test_a_kernel_in_metres_must_match_the_cell_size() -> None:
    kernel = orr.Kernel.gaussian(c=1.0, sigma_m=0.1, cell_size_m=0.05)
    orr.Field(SHAPE, kernel=kernel, cell_size_m=0.05)
    with pytest.raises(orr.KernelError, match="discretised for 0.05 m cells, the field has 0.025 m cells"):
        orr.Field(SHAPE, kernel=kernel, cell_size_m=0.025)


def test_set_state_round_trips_a_snapshot() -> None:
    field = orr.Field(SHAPE)
    run(field, bright(), steps=3)
    u, m = field.u.copy(), field.u_mem.copy()
    run(field, bright(2, 2), steps=3)
    field.set_state(u=u, u_mem=m)
    np.testing.assert_array_equal(field.u, u)
    np.testing.assert_array_equal(field.u_mem, m)
    with pytest.raises(orr.ShapeError, match="u_mem has shape"):
        field.set_state(u=u, u_mem=m.T)


def test_params_and_kernel_read_back() -> None:
    params = orr.FieldParams(tau=0.3)
    kernel = orr.Kernel.from_array([[0.0, 0.1, 0.0], [0.1, 1.0, 0.1], [0.0, 0.1, 0.0]])
    field = orr.Field(SHAPE, params=params, kernel=kernel)
    assert field.params == params
    np.testing.assert_array_equal(field.kernel.weights, kernel.weights)
    assert repr(field).startswith("Field(shape=(20, 40), cell_size_m=0.05, border='zero', engine='")


def test_step_releases_the_gil() -> None:
    # With a huge switch interval a thread keeps the GIL until it blocks or releases it, so the main thread
    # can only count while the worker is inside a step that released the GIL.
    field = orr.Field((200, 200), params=orr.FieldParams(substeps=5), engine="direct")
    stimulus = np.zeros((200, 200), dtype=np.float32)
    done = threading.Event()
    count = 0

    def worker() -> None:
        for _ in range(3):
            field.step(stimulus)
        done.set()

    old = sys.getswitchinterval()
    sys.setswitchinterval(1000.0)
    try:
        t = threading.Thread(target=worker)
        t.start()
        while not done.is_set():
            count += 1
            time.sleep(0)
        t.join()
    finally:
        sys.setswitchinterval(old)
    assert count > 0
