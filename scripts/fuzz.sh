#!/usr/bin/env bash
# Runs every cargo-fuzz target in fuzz/ for a bounded time and keeps what it finds.
#
#   scripts/fuzz.sh [SECONDS] [TARGET...]     (default: 60 s each, all targets: ingest config recognizer)
#
# - Installs cargo-fuzz if it is missing (`cargo install cargo-fuzz --locked`).
# - cargo fuzz needs nightly compiler flags (-Zsanitizer=address, coverage instrumentation). Only the stable
#   toolchain exists here and none can be fetched, so the script sets RUSTC_BOOTSTRAP=1, which lets stable
#   rustc accept them. Set FUZZ_TOOLCHAIN=nightly to run `cargo +nightly fuzz` instead where nightly exists.
# - The fuzzer starts from the checked-in seeds (fuzz/corpus/<target>/) and the past crashes
#   (fuzz/regressions/<target>/), writes the inputs it discovers to fuzz/work/<target>/ (not checked in),
#   and every crash, timeout or out-of-memory input it finds is copied into fuzz/regressions/<target>/.
#   The test suite replays fuzz/corpus and fuzz/regressions without the fuzzer
#   (cargo test -p orr-tests --test e2e fuzz_regressions), so a copied crash fails the tests until it is fixed.
# - Exit status: 0 when no target found anything, 1 otherwise. A per-target log is in fuzz/work/<target>.log.
set -euo pipefail

secs="${1:-60}"
shift || true
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
    targets=(ingest config recognizer)
fi

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root/fuzz"

if ! cargo fuzz --version >/dev/null 2>&1; then
    echo "fuzz.sh: installing cargo-fuzz" >&2
    cargo install cargo-fuzz --locked
fi

toolchain=()
if [ -n "${FUZZ_TOOLCHAIN:-}" ]; then
    toolchain=("+$FUZZ_TOOLCHAIN")
else
    export RUSTC_BOOTSTRAP=1
fi

found=0
for t in "${targets[@]}"; do
    mkdir -p "work/$t" "artifacts/$t" "corpus/$t" "regressions/$t"
    log="work/$t.log"
    echo "fuzz.sh: $t for ${secs} s (log: fuzz/$log)" >&2
    set +e
    # -max_total_time bounds the run; -timeout flags an input that takes > 10 s; -rss_limit_mb an OOM.
    cargo "${toolchain[@]}" fuzz run "$t" "work/$t" "corpus/$t" "regressions/$t" -- \
        -max_total_time="$secs" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
        -artifact_prefix="artifacts/$t/" >"$log" 2>&1
    rc=$?
    set -e
    grep -E "^(stat::number_of_executed_units|stat::peak_rss_mb|Done [0-9]+ runs)" "$log" >&2 || true
    new=0
    for f in "artifacts/$t"/*; do
        [ -e "$f" ] || continue
        base="$(basename "$f")"
        if [ ! -e "regressions/$t/$base" ]; then
            cp "$f" "regressions/$t/$base"
            echo "fuzz.sh: $t found $base -> fuzz/regressions/$t/$base" >&2
            new=$((new + 1))
        fi
    done
    if [ "$rc" -ne 0 ] || [ "$new" -gt 0 ]; then
        echo "fuzz.sh: $t ended with status $rc and $new new finding(s); see fuzz/$log" >&2
        found=1
    else
        echo "fuzz.sh: $t: nothing found" >&2
    fi
done
exit "$found"
