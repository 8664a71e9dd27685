#!/usr/bin/env bash
# The Python test suite: sets up .venv and builds the package (scripts/py-setup.sh), then runs pytest and
# checks the hand-written stubs against the native module with mypy.stubtest.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/py-setup.sh"
vpy="$root/.venv/bin/python"

cd "$root/crates/orr-py"
"$vpy" -m pytest -q tests
"$vpy" -m mypy.stubtest orr._orr
"$vpy" -m mypy python/orr/adapters.py python/orr/__init__.py tests
