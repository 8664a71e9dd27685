#!/usr/bin/env python3
"""orr.Field.step against a careful NumPy implementation of the same equations, on a dense random stimulus.

Setup (once): the package in the project's venv (`scripts/py-setup.sh`). Run:

    .venv/bin/python benches/python_vs_numpy.py            # all three sizes
    .venv/bin/python benches/python_vs_numpy.py 40x20      # one size

For each size (40 x 20 at 5 cm, 200 x 100 at 1 cm, 400 x 200 at 5 mm) both implementations get the same kernel
(the paper preset's Eq. 2 at the physical width sigma = 0.035 m, the weights taken from `orr.Kernel`), the same
parameters (Table I), the same start state and the benches' dense stimulus (`U(0, 1)**3` per cell, seeded: most
units end far below threshold, the state that once filled orr's field with subnormal floats, issue 13). The
script first checks that they agree (max |du| and |du_mem| after 5 steps: with many units near a steep threshold
the dense state amplifies rounding differences, even between orr's own engines, about tenfold every three steps,
so a later comparison measures that chaos, not the implementations), steps both on to 30 steps (the Rust benches'
warm-up), then times one step of each (timeit, best of 7 repeats) and prints the speed-up. Exit status 1 if they disagree or a speed-up is below its target
(5x at 40 x 20, 3x at 200 x 100 and 400 x 200). Timings depend on the machine's load: run it on a quiet machine
and say what the load was (see docs/PERFORMANCE.md).

The NumPy side is the careful field, not a naive one: float32 throughout (NumPy >= 2 transforms float32 in
float32), the kernel's spectrum computed once, and per step a single `rfft2`/`irfft2` pair on a zero-padded
transform of 5-smooth size `>= rows + radius` (enough that the circular convolution never wraps onto the grid),
then the Euler update and a NumPy sigmoid.

It also prints the cost of a call from Python: a step of a 1 x 1 field, whose work in Rust is a few nanoseconds,
so what is measured is the call itself (argument checks, the GIL's release and return).
"""

from __future__ import annotations

import sys
import timeit
from typing import Callable

import numpy as np

import orr

PAPER_SIGMA_M = 0.7 * 0.05
SIZES = [  # (name, rows, cols, cell_size_m, target speed-up)
    ("40x20", 20, 40, 0.05, 5.0),
    ("200x100", 100, 200, 0.01, 3.0),
    ("400x200", 200, 400, 0.005, 3.0),
]
DT = 0.1
AGREE_STEPS = 5
WARM_STEPS = 30
TOLERANCE = 1e-4
SEED = 13


def next_fast_len(n: int) -> int:
    """The smallest 5-smooth integer >= n (the lengths pocketfft transforms fastest)."""
    m = n
    while True:
        k = m
        for p in (2, 3, 5):
            while k % p == 0:
                k //= p
        if k == 1:
            return m
        m += 1


class NumpyField:
    """The field and memory equations (Eq. 1, 3, 4) in NumPy, one Euler substep per step, zero border."""

    def __init__(self, shape: tuple[int, int], p: orr.FieldParams, kernel: np.ndarray) -> None:
        self.p = p
        rows, cols = shape
        kr, kc = kernel.shape
        self.shape = shape
        self.fshape = (next_fast_len(rows + kr // 2), next_fast_len(cols + kc // 2))
        # The kernel wrapped around the origin of the padded array, so the product of spectra is a centred
        # convolution; its spectrum is computed once.
        wrapped = np.zeros(self.fshape, dtype=np.float32)
        for a in range(kr):
            for b in range(kc):
                wrapped[(a - kr // 2) % self.fshape[0], (b - kc // 2) % self.fshape[1]] += kernel[a, b]
        self.k_hat = np.fft.rfft2(wrapped)
        self.u = np.full(shape, p.h, dtype=np.float32)
        self.m = np.zeros(shape, dtype=np.float32)
        self.f = self.sigmoid(self.u)
        self.a = np.float32(DT / p.tau)
        self.a_mem = np.float32(DT / p.tau_mem)

    def sigmoid(self, u: np.ndarray) -> np.ndarray:
        """``1 / (1 + exp(-beta (u - theta)))`` in float32."""
        # exp overflows to inf far below threshold, and 1 / (1 + inf) = 0 is the right value.
        with np.errstate(over="ignore"):
            x = np.float32(-self.p.beta) * (u - np.float32(self.p.theta))
            return np.float32(1.0) / (np.float32(1.0) + np.exp(x))

    def step(self, s: np.ndarray) -> None:
        """One Euler step of length ``DT`` under stimulus ``s`` (float32, the field's shape)."""
        p, (rows, cols) = self.p, self.shape
        lateral = np.fft.irfft2(np.fft.rfft2(self.f, self.fshape) * self.k_hat, self.fshape)[:rows, :cols]
        du = self.a * (-self.u + np.float32(p.h) + s + lateral + np.float32(p.c_mem) * self.m)
        self.m += self.a_mem * (-self.m + self.f)
        self.u += du
        self.f = self.sigmoid(self.u)


def dense_stimulus(rows: int, cols: int) -> np.ndarray:
    """``U(0, 1)**3`` per cell from a fixed seed (the distribution of the Rust benches' dense stimulus)."""
    return (np.random.default_rng(SEED).random((rows, cols), dtype=np.float32) ** 3).astype(np.float32)


def best_per_call(fn: Callable[[], object], number: int) -> float:
    """The fastest of 7 timeit repeats of ``number`` calls, per call, in seconds."""
    return min(timeit.repeat(fn, number=number, repeat=7)) / number


def call_overhead_us() -> float:
    """Microseconds per ``orr.Field.step`` of a 1 x 1 field: the call from Python, nearly no work."""
    field = orr.Field((1, 1), kernel=orr.Kernel.from_array(np.zeros((1, 1), dtype=np.float32)), engine="direct")
    stimulus = np.zeros((1, 1), dtype=np.float32)
    return best_per_call(lambda: field.step(stimulus, dt=DT), 20000) * 1e6


def main(argv: list[str]) -> int:
    """Runs the comparison for the sizes named in ``argv`` (all when empty); returns the exit status."""
    print(f"orr {getattr(orr, '__version__', '?')}, numpy {np.__version__}")
    wanted = [s for s in SIZES if not argv or s[0] in argv]
    failed = False
    for name, rows, cols, cell, target in wanted:
        params = orr.FieldParams.paper()
        kernel = orr.Kernel.paper_eq2(sigma_cells=PAPER_SIGMA_M / cell, cell_size_m=cell)
        field = orr.Field((rows, cols), params=params, kernel=kernel, border="zero", cell_size_m=cell)
        ref = NumpyField((rows, cols), params, np.asarray(kernel.weights))
        stimulus = dense_stimulus(rows, cols)

        for _ in range(AGREE_STEPS):
            field.step(stimulus, dt=DT)
            ref.step(stimulus)
        err_u = float(np.max(np.abs(np.asarray(field.u) - ref.u)))
        err_m = float(np.max(np.abs(np.asarray(field.u_mem) - ref.m)))
        agree = err_u <= TOLERANCE and err_m <= TOLERANCE
        for _ in range(WARM_STEPS - AGREE_STEPS):
            field.step(stimulus, dt=DT)
            ref.step(stimulus)
        print(
            f"{name}: kernel {kernel.shape[0]}x{kernel.shape[1]}, orr engine {field.engine}, numpy transform "
            f"{ref.fshape[0]}x{ref.fshape[1]}; after {AGREE_STEPS} steps max |du| {err_u:.2e}, "
            f"max |du_mem| {err_m:.2e} ({'agree' if agree else 'DISAGREE'})"
        )
        if not agree:
            failed = True
            continue

        number = 2000 if rows * cols < 10_000 else 100
        t_orr = best_per_call(lambda: field.step(stimulus, dt=DT), number)
        t_np = best_per_call(lambda: ref.step(stimulus), max(number // 10, 20))
        speedup = t_np / t_orr
        ok = speedup >= target
        failed |= not ok
        print(
            f"{name}: orr.Field.step {t_orr * 1e6:9.1f} us   numpy {t_np * 1e6:9.1f} us   "
            f"speed-up {speedup:6.1f}x (target {target:.0f}x: {'met' if ok else 'MISSED'})"
        )
    print(f"call overhead: orr.Field.step of a 1 x 1 field {call_overhead_us():.2f} us")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
