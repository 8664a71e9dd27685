#!/usr/bin/env bash
# Idle CPU and resident memory of orr-daemon: start it (release build) on a unique service prefix with no
# publishers, let it settle, measure utime+stime over a window from /proc/<pid>/stat and VmRSS from
# /proc/<pid>/status, stop it with SIGTERM. Target (issue #7): under 1 % of one core, under 30 MB.
#
#   cargo build --release -p orr-daemon
#   benches/idle_daemon.sh [seconds]        # default 10
#
# Environment: ORR_DAEMON_BIN overrides the binary (default target/release/orr-daemon).
# Exit status: 0 when both targets are met, 1 when one is missed, 2 when the daemon cannot be run.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bin="${ORR_DAEMON_BIN:-$root/target/release/orr-daemon}"
window="${1:-10}"
[ -x "$bin" ] || { echo "idle_daemon: $bin missing (cargo build --release -p orr-daemon)" >&2; exit 2; }

prefix="orr-bench-idle-$$"
log="$(mktemp -t orr-idle-XXXXXX.log)"
RUST_LOG=warn "$bin" run --service-prefix "$prefix" >/dev/null 2>"$log" &
pid=$!
stop() {
    if kill -0 "$pid" 2>/dev/null; then
        kill -TERM "$pid"
        wait "$pid" 2>/dev/null || true
    fi
}
trap stop EXIT

cpu_ticks() { # utime + stime; fields after the ")" that ends the command name
    local stat
    stat="$(cat "/proc/$pid/stat")"
    stat="${stat##*) }"
    # shellcheck disable=SC2086
    set -- $stat
    echo $(( ${12} + ${13} ))
}

sleep 2 # start-up (service creation, first ticks) is not idle
kill -0 "$pid" 2>/dev/null || { echo "idle_daemon: the daemon exited; its log:" >&2; cat "$log" >&2; exit 2; }
hz="$(getconf CLK_TCK)"
t0="$(cpu_ticks)"; s0="$(date +%s.%N)"
sleep "$window"
t1="$(cpu_ticks)"; s1="$(date +%s.%N)"
rss_kb="$(awk '/^VmRSS:/ {print $2}' "/proc/$pid/status")"
hwm_kb="$(awk '/^VmHWM:/ {print $2}' "/proc/$pid/status")"
stop
trap - EXIT

read -r pct mb hwm ok <<<"$(awk -v t0="$t0" -v t1="$t1" -v s0="$s0" -v s1="$s1" -v hz="$hz" -v rss="$rss_kb" -v hwm="$hwm_kb" \
    'BEGIN { pct = (t1 - t0) / hz / (s1 - s0) * 100; mb = rss / 1024; printf "%.2f %.1f %.1f %d\n", pct, mb, hwm / 1024, (pct < 1 && mb < 30) }')"
echo "idle orr-daemon over ${window} s: cpu ${pct} % of one core ($((t1 - t0)) ticks at ${hz} Hz), VmRSS ${mb} MB (peak ${hwm} MB)"
echo "targets: cpu < 1 %, rss < 30 MB: $([ "$ok" = 1 ] && echo met || echo MISSED)"
rm -f "$log"
[ "$ok" = 1 ]
