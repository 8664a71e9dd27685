#!/usr/bin/env python3
"""Checks criterion's estimates against the budgets in benches/budget.toml (python3 stdlib only).

    cargo bench -p orr-benches            # the timed runs (on a quiet machine)
    python3 benches/check_budget.py       # exit 0: every budget met; 1: over budget or estimates missing

Reads `<target>/criterion/<group>/<bench>/new/estimates.json` (the median point estimate, ns) for every id in
`[budgets]` and `[advisory]`; `[budgets]` entries fail the check, `[advisory]` ones are only reported.
Options: `--budget FILE` (default benches/budget.toml), `--target DIR` (default $CARGO_TARGET_DIR or target/).
Not run in CI: timed numbers from a loaded CI machine are not meaningful.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def load_toml(path: Path) -> dict[str, dict[str, float]]:
    try:
        import tomllib  # Python 3.11+

        with path.open("rb") as f:
            return tomllib.load(f)
    except ModuleNotFoundError:
        # The subset budget.toml uses: [table] headers and "quoted/key" = integer lines.
        tables: dict[str, dict[str, float]] = {}
        current = None
        for n, raw in enumerate(path.read_text().splitlines(), 1):
            line = raw.split("#", 1)[0].strip()
            if not line:
                continue
            if m := re.fullmatch(r"\[([A-Za-z0-9_-]+)\]", line):
                current = tables.setdefault(m.group(1), {})
            elif (m := re.fullmatch(r'"([^"]+)"\s*=\s*([0-9_]+)', line)) and current is not None:
                current[m.group(1)] = float(m.group(2).replace("_", ""))
            else:
                raise SystemExit(f"{path}:{n}: cannot parse {raw!r}")
        return tables


def median_ns(target: Path, bench_id: str) -> float:
    path = target / "criterion" / bench_id / "new" / "estimates.json"
    if not path.exists():
        raise FileNotFoundError(path)
    with path.open() as f:
        return float(json.load(f)["median"]["point_estimate"])


def fmt(ns: float) -> str:
    for unit, scale in (("ms", 1e6), ("us", 1e3)):
        if ns >= scale:
            return f"{ns / scale:.3f} {unit}"
    return f"{ns:.1f} ns"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--budget", type=Path, default=ROOT / "benches" / "budget.toml")
    ap.add_argument("--target", type=Path, default=Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target")))
    args = ap.parse_args()

    tables = load_toml(args.budget)
    over, missing = [], []
    for table, binding in (("budgets", True), ("advisory", False)):
        for bench_id, budget in tables.get(table, {}).items():
            budget = float(budget)
            try:
                ns = median_ns(args.target, bench_id)
            except (FileNotFoundError, KeyError, ValueError) as e:
                print(f"MISSING  {bench_id}: no estimate ({e}); run `cargo bench -p orr-benches` first")
                if binding:
                    missing.append(bench_id)
                continue
            ratio = ns / budget
            tag = "ok" if ns <= budget else ("OVER" if binding else "over (advisory)")
            print(f"{tag:<8} {bench_id}: {fmt(ns)} of {fmt(budget)} ({ratio * 100:.0f} %)")
            if ns > budget and binding:
                over.append(f"{bench_id} is over budget by {fmt(ns - budget)} ({(ratio - 1) * 100:.0f} %)")
    for line in over:
        print(f"error: {line}", file=sys.stderr)
    if missing:
        print(f"error: {len(missing)} estimate(s) missing: {', '.join(missing)}", file=sys.stderr)
    return 1 if over or missing else 0


if __name__ == "__main__":
    sys.exit(main())
