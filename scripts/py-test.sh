#!/usr/bin/env bash
# The Python test suite: sets up .venv and builds the package (scripts/py-setup.sh; skipped when
# ORR_PY_SETUP_DONE=1, as scripts/test.sh sets after running it), then runs pytest and checks the
# hand-written stubs against the native module with mypy.stubtest.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
[ "${ORR_PY_SETUP_DONE:-0}" = 1 ] || "$root/scripts/py-setup.sh"
"$root/scripts/perception-setup.sh"  # the perception extra (MediaPipe, OpenCV) for tests/test_perception_*.py
vpy="$root/.venv/bin/python"

cd "$root/crates/orr-py"
"$vpy" -m pytest -q tests
"$vpy" -m mypy.stubtest orr._orr
# The ROS bridge (python/orr/ros) needs rospy, which only the ROS venv has: scripts/ros-test.sh checks it.
"$vpy" -m mypy --exclude '^python/orr/ros/' python/orr tests examples
