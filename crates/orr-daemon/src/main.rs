//! The `orr-daemon` binary: parses the command line, sets up logging, dispatches.
//!
//! The end-to-end tests build this same file into their copy of the binary (tests/src/bin/orr-daemon-e2e.rs),
//! hence `pub fn main`.

use std::io::IsTerminal as _;
use std::process::ExitCode;

use clap::Parser as _;
use orr_daemon::cli::Cli;
use tracing_subscriber::EnvFilter;

/// The entry point.
pub fn main() -> ExitCode {
    let cli = Cli::parse();
    tracing_subscriber::fmt()
        .with_env_filter(EnvFilter::try_from_default_env().unwrap_or_else(|_| EnvFilter::new("info")))
        .with_writer(std::io::stderr)
        .with_ansi(std::io::stderr().is_terminal())
        .init();
    iceoryx2::prelude::set_log_level_from_env_or(iceoryx2::prelude::LogLevel::Error);
    match orr_daemon::commands::dispatch(cli.command) {
        Ok(()) => ExitCode::SUCCESS,
        Err(orr_daemon::commands::Failure::Negative) => ExitCode::from(1),
        Err(e) => {
            eprintln!("orr-daemon: {e}");
            e.exit_code()
        }
    }
}
