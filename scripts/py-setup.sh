#!/usr/bin/env bash
# Sets up the Python side on a fresh machine: a virtual environment at the repo root (`.venv`), the
# development tools, and the `orr` package itself, built by maturin through pip (a real wheel build).
#
# Idempotent and fast on re-runs: the tools are installed only when their pins change (a stamp file
# in the venv records them) and cargo's incremental target directory makes the rebuild cheap.
# Needs only python3 (3.9 or newer, with venv and pip), and cargo on PATH.
#
# ORR_PY_PROFILE picks the cargo profile of the extension module: release (the default, what users want) or
# dev (scripts/test.sh: it shares the dependencies the tests compile anyway, and the tests run just as well).
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
venv="$root/.venv"
python="${PYTHON:-python3}"

if [ ! -x "$venv/bin/python" ]; then
    echo "py-setup: creating $venv"
    "$python" -m venv "$venv"
fi
vpy="$venv/bin/python"

tools=(
    "maturin>=1.16,<2"
    "numpy>=1.22"
    "pytest>=7"
    "mypy>=1.10"
    "matplotlib>=3.5"
    "iceoryx2==0.10.0"
    "mcap>=1.1"
    "furhat-remote-api==1.0.2"
    "websockets>=12"
)
stamp="$venv/.orr-tools"
if [ "$(cat "$stamp" 2>/dev/null || true)" != "${tools[*]}" ]; then
    echo "py-setup: installing tools: ${tools[*]}"
    "$vpy" -m pip install --quiet --disable-pip-version-check --upgrade pip
    "$vpy" -m pip install --quiet --disable-pip-version-check "${tools[@]}"
    printf '%s' "${tools[*]}" >"$stamp"
fi

# The package: maturin (already in the venv, hence no build isolation) builds the wheel with cargo in
# the workspace's target directory, and pip installs it. --force-reinstall --no-deps so that a changed
# source tree always replaces the installed copy even though the version number did not change.
profile="${ORR_PY_PROFILE:-release}"
echo "py-setup: building ($profile profile) and installing crates/orr-py"
MATURIN_PEP517_ARGS="--profile $profile" "$vpy" -m pip install --quiet --disable-pip-version-check --no-build-isolation --force-reinstall --no-deps \
    "$root/crates/orr-py"
"$vpy" -c 'import orr; print(f"py-setup: orr {orr.__version__} installed")'
