# Sourced by the setup scripts (ros-setup.sh, perception-setup.sh, test-setup.sh): Debian packages installed
# only when missing.
#
# apt_install_missing WHO PACKAGE...
#   Installs the packages that dpkg does not list as installed, as root or through sudo, quietly; apt runs
#   only when one is missing. WHO prefixes the messages. Returns non-zero, having installed nothing, when a
#   package is missing and there is no apt-get (the caller says what that means), or when apt-get fails.
apt_install_missing() {
    local who=$1
    shift
    local missing=() p
    for p in "$@"; do
        dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q '^install ok installed$' || missing+=("$p")
    done
    [ "${#missing[@]}" -gt 0 ] || return 0
    if ! command -v apt-get >/dev/null; then
        echo "$who: missing ${missing[*]} and no apt-get" >&2
        return 1
    fi
    local sudo=()
    [ "$(id -u)" -eq 0 ] || sudo=(sudo)
    echo "$who: installing ${missing[*]}"
    export DEBIAN_FRONTEND=noninteractive
    "${sudo[@]}" apt-get update -qq >/dev/null &&
        "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
}
