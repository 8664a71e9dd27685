#!/usr/bin/env bash
# Sets up the ROS 1 side on a fresh Debian machine: the Debian ROS packages (when missing), and a virtual
# environment `.venv-ros` made with Debian's own /usr/bin/python3 and --system-site-packages, so that it
# sees rospy (which Debian installs for that interpreter only) and also holds the `orr` wheel, iceoryx2 and
# pytest. The bridge runs as `.venv-ros/bin/python -m orr.ros`; docs/ROS.md describes it.
#
# Idempotent, quiet and fast on re-runs: apt runs only when a package is missing, the tools are installed
# only when their pins change (a stamp file in the venv records them), and the wheel is built by maturin in
# the workspace's cargo target directory, so a rebuild recompiles only what changed (the package is abi3:
# the same build serves Debian's Python 3.11).
#
#   scripts/ros-setup.sh            # needs root (or sudo) only when the packages are missing
#
# ORR_PY_PROFILE picks the cargo profile of the wheel, as in scripts/py-setup.sh (default release).
set -euo pipefail
# shellcheck source=scripts/apt.sh
source "$(dirname "${BASH_SOURCE[0]}")/apt.sh"

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
venv="$root/.venv-ros"
syspy=/usr/bin/python3

# 1. The Debian packages: ROS 1 (roscore, roslaunch, rostopic), rospack (`rospack find`; ros-core does not
#    pull it in when recommends are off), rospy and the message packages the bridge uses, and venv for
#    Debian's python.
packages=(ros-core rospack-tools python3-rospy python3-geometry-msgs python3-visualization-msgs python3-nav-msgs
    python3-std-msgs python3-venv)
apt_install_missing ros-setup "${packages[@]}" || {
    echo "ros-setup: install ROS 1 by hand (docs/ROS.md)" >&2
    exit 1
}
"$syspy" -c 'import rospy, geometry_msgs.msg, visualization_msgs.msg, nav_msgs.msg, std_msgs.msg' || {
    echo "ros-setup: $syspy cannot import rospy and the message packages" >&2
    exit 1
}

# 2. The venv, on Debian's interpreter, seeing its dist-packages (rospy, genpy, the messages).
if [ ! -x "$venv/bin/python" ]; then
    echo "ros-setup: creating $venv (from $syspy, --system-site-packages)"
    "$syspy" -m venv --system-site-packages "$venv"
fi
vpy="$venv/bin/python"
pip=("$vpy" -m pip install --quiet --disable-pip-version-check)

tools=(
    "maturin>=1.16,<2"
    "numpy>=1.22"
    "pytest>=7"
    "mypy>=1.10"
)
stamp="$venv/.orr-ros-tools"
if [ "$(cat "$stamp" 2>/dev/null || true)" != "${tools[*]}" ]; then
    echo "ros-setup: installing tools: ${tools[*]}"
    # --ignore-installed: never touch (or trip over) the Debian-managed copies in dist-packages.
    "${pip[@]}" --ignore-installed "${tools[@]}"
    printf '%s' "${tools[*]}" >"$stamp"
fi

# 3. The package, built in-tree by the venv's maturin (no build isolation) with cargo's incremental target
#    directory; --force-reinstall --no-deps so that a changed source tree always replaces the installed copy.
profile="${ORR_PY_PROFILE:-release}"  # as in scripts/py-setup.sh
echo "ros-setup: building ($profile profile) and installing crates/orr-py into .venv-ros"
MATURIN_PEP517_ARGS="--profile $profile" "${pip[@]}" --no-build-isolation --force-reinstall --no-deps "$root/crates/orr-py"
"${pip[@]}" --no-build-isolation "$root/crates/orr-py[ros]" # the bridge's dependencies: the `ros` extra (iceoryx2)
"$vpy" -c 'import orr, orr.ros, rospy; print(f"ros-setup: orr {orr.__version__} with rospy in .venv-ros")'
