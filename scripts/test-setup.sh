#!/usr/bin/env bash
# The system packages the end-to-end tests need beyond the Rust and Python toolchains, from Debian's packages:
#
# - faketime (libfaketime): `clock::the_wall_clock_stepping_forward_and_back_...` steps the daemon's wall clock
#   with it (LD_PRELOAD); without it that test skips, saying so, unless CI=true or ORR_REQUIRE_FAKETIME=1.
# - util-linux (mount, umount, setpriv): the `disk::*` tests mount a small tmpfs and drop capabilities; they
#   also need root (CI=true, ORR_REQUIRE_TMPFS=1 or ORR_REQUIRE_SETPRIV=1 make a missing piece a failure).
#
# Idempotent and quiet on re-runs: apt runs only when a package is missing (as root, or through sudo).
#
#   scripts/test-setup.sh
set -euo pipefail
# shellcheck source=scripts/apt.sh
source "$(dirname "${BASH_SOURCE[0]}")/apt.sh"

packages=(faketime util-linux)
apt_install_missing test-setup "${packages[@]}" || {
    echo "test-setup: install libfaketime and util-linux by hand" >&2
    exit 1
}
lib="/usr/lib/$(uname -m)-linux-gnu/faketime/libfaketime.so.1"
if [ ! -f "$lib" ]; then
    echo "test-setup: $lib is missing after installing faketime" >&2
    exit 1
fi
