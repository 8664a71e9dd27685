#!/usr/bin/env python3
"""Plots how cost grows with cells and with people from criterion's estimates, into docs/perf/scaling.png.

    cargo bench -p orr-benches --bench field --bench tick
    .venv/bin/python benches/plot.py        # needs matplotlib (in the venv from scripts/py-setup.sh)
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
CRITERION = ROOT / "target" / "criterion"
SIZES = [("40x20", 800), ("200x100", 20_000), ("400x200", 80_000)]
PEOPLE = [1, 4, 16]


def median_us(bench_id: str) -> float | None:
    path = CRITERION / bench_id / "new" / "estimates.json"
    if not path.exists():
        return None
    return json.loads(path.read_text())["median"]["point_estimate"] / 1e3


def main() -> int:
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4.2))
    for engine in ["direct", "fft", "auto", "dog-separable"]:
        pts = [(cells, median_us(f"field_dense/{engine}/{name}")) for name, cells in SIZES]
        pts = [(c, t) for c, t in pts if t is not None]
        if pts:
            ax1.plot(*zip(*pts), marker="o", label=engine)
    budget = [(800, 10), (20_000, 150), (80_000, 600)]
    ax1.plot(*zip(*budget), "k--", linewidth=1, label="target")
    ax1.set(xscale="log", yscale="log", xlabel="cells", ylabel="median time per field step (us)",
            title="Field step vs grid size, dense stimulus (kernel sigma 0.035 m)")
    ax1.grid(True, which="both", alpha=0.3)
    ax1.legend()

    for name, _ in SIZES:
        pts = [(p, median_us(f"tick/{p}p/{name}")) for p in PEOPLE]
        pts = [(p, t / 1e3) for p, t in pts if t is not None]
        if pts:
            ax2.plot(*zip(*pts), marker="o", label=name)
    ax2.axhline(100, color="k", linestyle="--", linewidth=1, label="10 Hz period (100 ms)")
    ax2.set(xscale="log", yscale="log", xlabel="people", ylabel="median time per tick (ms)",
            title="Recogniser tick vs people")
    ax2.set_xticks(PEOPLE, [str(p) for p in PEOPLE])
    ax2.grid(True, which="both", alpha=0.3)
    ax2.legend()

    fig.tight_layout()
    out = ROOT / "docs" / "perf" / "scaling.png"
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=110)
    print(f"wrote {out.relative_to(ROOT)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
