//! Command line.

use std::path::PathBuf;

use clap::{Parser, Subcommand};

/// The paper's experiment in simulation: the field against the baselines.
#[derive(Debug, Parser)]
#[command(name = "orr-eval", version, about)]
pub struct Cli {
    /// What to run.
    #[command(subcommand)]
    pub command: Command,
}

/// Subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Every method on the four conditions of Table II: tables on stdout, CSV and PNG into --out.
    Run(RunArgs),
    /// Sensitivity of the field to its parameters and of every method to the noise level.
    Sweep(RunArgs),
}

/// Options of both subcommands.
#[derive(Debug, clap::Args)]
pub struct RunArgs {
    /// Trials per condition (default: 1000 for run, 200 for sweep).
    #[arg(long)]
    pub trials: Option<usize>,
    /// Seed of the trials (default: 1 for run, 2 for sweep, so the preset is chosen on other trials than reported).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Folder for the CSV, Markdown and PNG files.
    #[arg(long, default_value = "docs/eval")]
    pub out: PathBuf,
    /// Skip the PNG plots.
    #[arg(long)]
    pub no_plots: bool,
}
