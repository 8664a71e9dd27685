//! The daemon binary the end-to-end tests run: `crates/orr-daemon/src/main.rs` itself, compiled by cargo as
//! a binary of this package, so that `cargo test -p orr-tests` always builds it from the current source
//! before the tests start (cargo builds a package's binaries for its integration tests; it cannot do so for
//! another package's). A stale `target/debug/orr-daemon` can therefore never be what a test ran.

#[path = "../../../crates/orr-daemon/src/main.rs"]
mod daemon_main;

fn main() -> std::process::ExitCode {
    daemon_main::main()
}
