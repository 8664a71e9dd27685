#!/usr/bin/env python3
"""orr.Field.step against a straightforward NumPy/SciPy implementation of the same equations, side by side.

Setup (once): the package and SciPy in the project's venv:

    scripts/py-setup.sh                      # builds and installs `orr` into .venv
    .venv/bin/python -m pip install scipy    # optional: without it numpy.fft is used

Run:

    .venv/bin/python benches/python_vs_numpy.py

For each size (40 x 20 at 5 cm, 200 x 100 at 1 cm) both implementations get the same kernel (the paper preset's
Eq. 2 at the physical width sigma = 0.035 m, the weights taken from `orr.Kernel`), the same parameters (Table I),
the same stimulus and the same start state. The script first checks that they agree (max |du| after 20 steps),
then times one step of each (timeit, best of 7 repeats) and prints the speed-up. Exit status 1 if they disagree
or a speed-up is below its target (10x at 40 x 20, 5x at 200 x 100). Timings depend on the machine's load: run
it on a quiet machine (see docs/PERFORMANCE.md).

The NumPy side is what a researcher would write: float32 arrays (the same precision as orr; float64 would be
slower still), `scipy.signal.fftconvolve(..., mode="same")` for the zero-border convolution (or an equivalent
zero-padded `numpy.fft.rfft2` when SciPy is missing), and the Euler update with a NumPy sigmoid.
"""

from __future__ import annotations

import sys
import timeit

import numpy as np

import orr

try:
    from scipy.signal import fftconvolve

    CONV = "scipy.signal.fftconvolve"
except ImportError:  # pragma: no cover - depends on the environment
    fftconvolve = None
    CONV = "numpy.fft.rfft2 (scipy missing)"

PAPER_SIGMA_M = 0.7 * 0.05
SIZES = [  # (name, rows, cols, cell_size_m, target speed-up)
    ("40x20", 20, 40, 0.05, 10.0),
    ("200x100", 100, 200, 0.01, 5.0),
]
DT = 0.1
AGREE_STEPS = 20
TOLERANCE = 1e-3


def convolve_same(x: np.ndarray, k: np.ndarray) -> np.ndarray:
    """Zero-border 'same' convolution of x with an odd-sized kernel k."""
    if fftconvolve is not None:
        return fftconvolve(x, k, mode="same")
    rows, cols = x.shape
    kr, kc = k.shape
    shape = (rows + kr - 1, cols + kc - 1)
    full = np.fft.irfft2(np.fft.rfft2(x, shape) * np.fft.rfft2(k, shape), shape)
    r0, c0 = kr // 2, kc // 2
    return full[r0 : r0 + rows, c0 : c0 + cols].astype(np.float32)


class NumpyField:
    """The field and memory equations (Eq. 1, 3, 4) in NumPy, one Euler substep per step."""

    def __init__(self, shape: tuple[int, int], p: orr.FieldParams, kernel: np.ndarray) -> None:
        self.p = p
        self.k = np.ascontiguousarray(kernel, dtype=np.float32)
        self.u = np.full(shape, p.h, dtype=np.float32)
        self.m = np.zeros(shape, dtype=np.float32)
        self.f = self.sigmoid(self.u)

    def sigmoid(self, u: np.ndarray) -> np.ndarray:
        # exp overflows to inf far below threshold, and 1 / (1 + inf) = 0 is the right value.
        with np.errstate(over="ignore"):
            return (1.0 / (1.0 + np.exp(-self.p.beta * (u - self.p.theta)))).astype(np.float32)

    def step(self, s: np.ndarray, dt: float) -> None:
        p = self.p
        lateral = convolve_same(self.f, self.k)
        du = (dt / p.tau) * (-self.u + p.h + s + lateral + p.c_mem * self.m)
        self.m += (dt / p.tau_mem) * (-self.m + self.f)
        self.u += du
        self.f = self.sigmoid(self.u)


def blob(rows: int, cols: int, cell: float, x_m: float, y_m: float, sigma_m: float) -> np.ndarray:
    y = (np.arange(rows) + 0.5) * cell
    x = (np.arange(cols) + 0.5) * cell
    d2 = (x[None, :] - x_m) ** 2 + (y[:, None] - y_m) ** 2
    return np.exp(-d2 / (2 * sigma_m**2)).astype(np.float32)


def best_per_call(fn, number: int) -> float:
    return min(timeit.repeat(fn, number=number, repeat=7)) / number


def main() -> int:
    print(f"orr {getattr(orr, '__version__', '?')}, numpy {np.__version__}, convolution: {CONV}")
    failed = False
    for name, rows, cols, cell, target in SIZES:
        params = orr.FieldParams.paper()
        kernel = orr.Kernel.paper_eq2(sigma_cells=PAPER_SIGMA_M / cell, cell_size_m=cell)
        field = orr.Field((rows, cols), params=params, kernel=kernel, border="zero", cell_size_m=cell)
        ref = NumpyField((rows, cols), params, np.asarray(kernel.weights))
        stimulus = blob(rows, cols, cell, 1.2, 0.45, 0.04)

        for _ in range(AGREE_STEPS):
            field.step(stimulus, dt=DT)
            ref.step(stimulus, DT)
        err_u = float(np.max(np.abs(np.asarray(field.u) - ref.u)))
        err_m = float(np.max(np.abs(np.asarray(field.u_mem) - ref.m)))
        agree = err_u <= TOLERANCE and err_m <= TOLERANCE
        print(
            f"{name}: kernel {kernel.shape[0]}x{kernel.shape[1]}, orr engine {field.engine}; after {AGREE_STEPS} "
            f"steps max |du| {err_u:.2e}, max |du_mem| {err_m:.2e} ({'agree' if agree else 'DISAGREE'})"
        )
        if not agree:
            failed = True
            continue

        number = 2000 if rows * cols < 10_000 else 200
        t_orr = best_per_call(lambda: field.step(stimulus, dt=DT), number)
        t_np = best_per_call(lambda: ref.step(stimulus, DT), max(number // 10, 20))
        speedup = t_np / t_orr
        ok = speedup >= target
        failed |= not ok
        print(
            f"{name}: orr.Field.step {t_orr * 1e6:9.1f} us   numpy/scipy {t_np * 1e6:9.1f} us   "
            f"speed-up {speedup:6.1f}x (target {target:.0f}x: {'met' if ok else 'MISSED'})"
        )
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
