#!/usr/bin/env bash
# The whole test suite, as README's quick start and CI (.ci/run) run it. Works on a fresh machine:
# everything it needs (the Python venv, the wheel build) is set up inside.
#
#   scripts/test.sh
#
# Steps: formatting, clippy with warnings denied, the binaries (end-to-end tests start the real daemon),
# the Python package (venv + maturin build through pip), the Rust tests, the bench smoke run, the Python tests
# and the stub check, and the ROS bridge tests when ROS is installed (scripts/ros-setup.sh installs it; CI does).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"

step() { printf '\n==> %s\n' "$*"; }

step "cargo fmt --all --check"
cargo fmt --all --check

step "cargo clippy --workspace --all-targets -- -D warnings"
cargo clippy --workspace --all-targets -- -D warnings

step "cargo build --workspace --bins (the end-to-end tests start the real binaries)"
cargo build --workspace --bins

step "Python package: venv and maturin build (scripts/py-setup.sh)"
scripts/py-setup.sh
export ORR_PYTHON="$root/.venv/bin/python"

step "cargo test --workspace --exclude orr-py"
cargo test --workspace --exclude orr-py

if [ -f benches/Cargo.toml ] && grep -q '^\[\[bench\]\]' benches/Cargo.toml; then
    step "cargo test -p orr-benches --benches (each bench once, as a smoke test)"
    cargo test -p orr-benches --benches
fi

step "Python tests and stub check (scripts/py-test.sh)"
scripts/py-test.sh

step "ROS bridge tests (scripts/ros-test.sh; they skip, saying so, when ROS is not installed)"
scripts/ros-test.sh
