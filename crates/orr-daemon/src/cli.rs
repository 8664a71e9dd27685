//! The command line (clap derive).

use std::path::PathBuf;

use clap::{Parser, Subcommand};

/// Object reference recognition from gaze and pointing, as a service over iceoryx2 shared memory.
///
/// Exit codes: 0 ok, 1 runtime failure (or a replay mismatch), 2 usage or config error.
/// Logging: RUST_LOG (tracing EnvFilter syntax), default `info`.
#[derive(Debug, Parser)]
#[command(name = "orr-daemon", bin_name = "orr-daemon", version, about, long_about)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run the service until SIGTERM or SIGINT.
    Run(RunArgs),
    /// Start the service and a simulated person referring to four objects in turn; print the referents.
    Demo(DemoArgs),
    /// Replay a recording through a fresh recogniser and compare every referent (exit 0 when all match).
    Replay(ReplayArgs),
    /// Recover a recording cut short by a crash or SIGKILL into a new, finished file (with summary and indexes).
    ///
    /// Copies every message up to the input's last whole chunk and prints how many were saved; exit 0.
    Recover(RecoverArgs),
    /// Show or check the configuration.
    #[command(subcommand)]
    Config(ConfigCommand),
    /// The wire contract.
    #[command(subcommand)]
    Msgs(MsgsCommand),
}

/// `run`.
#[derive(Debug, clap::Args)]
pub struct RunArgs {
    /// TOML file with `[daemon]` and `[recognizer]` tables (default: the recommended preset).
    #[arg(
        long,
        value_name = "FILE",
        help = "TOML file with [daemon] and [recognizer] tables (default: the recommended preset, configs/recommended.toml)"
    )]
    pub config: Option<PathBuf>,
    /// Prefix of the service names (overrides daemon.service_prefix).
    #[arg(long, value_name = "P")]
    pub service_prefix: Option<String>,
    /// Record inputs, ticks, referents, field and scene to this MCAP file (overrides daemon.record).
    #[arg(long, value_name = "FILE.mcap")]
    pub record: Option<PathBuf>,
    /// Serve the live view and the recogniser's parameters to the Foxglove app on ADDR (IP:PORT; port 0 picks
    /// a free one, the log says which). Without ADDR: 127.0.0.1:8765, loopback only. Anyone who can reach the
    /// port can change the parameters.
    #[arg(long, value_name = "ADDR", num_args = 0..=1, default_missing_value = crate::live::DEFAULT_ADDR)]
    pub foxglove: Option<std::net::SocketAddr>,
}

/// `demo`.
#[derive(Debug, clap::Args)]
pub struct DemoArgs {
    /// Seconds the simulated person refers to each object.
    #[arg(long, default_value_t = 5.0, value_name = "SECS", value_parser = parse_secs)]
    pub secs_per_object: f64,
    /// Seed of the simulated person.
    #[arg(long, default_value_t = 7)]
    pub seed: u64,
    /// The service's config file, as for `run` (default: the recommended preset); e.g. configs/accurate.toml.
    #[arg(long, value_name = "FILE")]
    pub config: Option<PathBuf>,
}

fn parse_secs(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(v) if v.is_finite() && (1.0..=60.0).contains(&v) => Ok(v),
        _ => Err(format!("must be a number of seconds in 1..=60, got {s:?}")),
    }
}

/// `replay`.
#[derive(Debug, clap::Args)]
pub struct ReplayArgs {
    /// The recording; for a rotated recording all its files in order, starting with the first.
    #[arg(required = true, value_name = "FILE.mcap")]
    pub files: Vec<PathBuf>,
}

/// `recover`.
#[derive(Debug, clap::Args)]
pub struct RecoverArgs {
    /// The recording that has no summary (or any MCAP file).
    #[arg(value_name = "IN.mcap")]
    pub input: PathBuf,
    /// The recovered file to write (must not be IN).
    #[arg(value_name = "OUT.mcap")]
    pub output: PathBuf,
}

/// `config ...`.
#[derive(Debug, Subcommand)]
pub enum ConfigCommand {
    /// Print the effective configuration as TOML (the embedded preset, or FILE with its defaults filled in).
    Show {
        /// A config file to show instead of the preset.
        #[arg(long, value_name = "FILE")]
        config: Option<PathBuf>,
    },
    /// Check a config file: prints the key and the reason of the first error and exits 2, or "ok".
    Check {
        /// The file.
        file: PathBuf,
    },
}

/// `msgs ...`.
#[derive(Debug, Subcommand)]
pub enum MsgsCommand {
    /// Print the memory layout of every wire type, the constants and the service settings as JSON.
    Layout,
}
