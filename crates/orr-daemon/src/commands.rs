//! The subcommands' entry points and their exit codes.

use std::process::ExitCode;

use crate::cli::{Command, ConfigCommand, DemoArgs, MsgsCommand, RecoverArgs, RunArgs};
use crate::config::{Config, ConfigError};

/// How a subcommand failed.
#[derive(Debug, thiserror::Error)]
pub enum Failure {
    /// A usage or config error: exit code 2.
    #[error("{0}")]
    Config(#[from] ConfigError),
    /// A runtime failure: exit code 1.
    #[error("{0:#}")]
    Runtime(#[from] anyhow::Error),
    /// Ran, but the result is negative (a replay mismatch): exit code 1, already reported.
    #[error("failed")]
    Negative,
}

impl Failure {
    /// The process exit code.
    pub fn exit_code(&self) -> ExitCode {
        match self {
            Failure::Config(_) => ExitCode::from(2),
            Failure::Runtime(_) | Failure::Negative => ExitCode::from(1),
        }
    }
}

/// Runs a parsed command.
///
/// # Errors
/// See [`Failure`].
pub fn dispatch(command: Command) -> Result<(), Failure> {
    match command {
        Command::Run(args) => run(&args),
        Command::Demo(DemoArgs { secs_per_object, seed, config }) => {
            if let Some(path) = &config {
                Config::from_file(path)?;
            }
            Ok(crate::demo::run(&crate::demo::DemoOptions { secs_per_object, seed, config })?)
        }
        Command::Replay(args) => {
            if crate::replay::command(&args.files)? {
                Ok(())
            } else {
                Err(Failure::Negative)
            }
        }
        Command::Recover(args) => recover(&args),
        Command::Config(ConfigCommand::Show { config }) => {
            let config = match config {
                Some(path) => Config::from_file(&path)?,
                None => Config::default(),
            };
            print!("{}", config.to_toml_string());
            Ok(())
        }
        Command::Config(ConfigCommand::Check { file }) => {
            Config::from_file(&file)?;
            println!("{}: ok", file.display());
            Ok(())
        }
        Command::Msgs(MsgsCommand::Layout) => {
            print!("{}", orr_msgs::layout_json());
            Ok(())
        }
    }
}

/// The `run` subcommand: the config (file or preset) with the command line's overrides, then the service
/// (SIGHUP reads the same file again, with the same overrides).
fn run(args: &RunArgs) -> Result<(), Failure> {
    let reload = crate::reconfigure::Reload {
        path: args.config.clone().unwrap_or_default(),
        service_prefix: args.service_prefix.clone(),
        record: args.record.clone(),
    };
    let mut config = match &args.config {
        Some(path) => Config::from_file(path)?,
        None => Config::default(),
    };
    reload.apply_overrides(&mut config);
    config.validate()?;
    let options =
        crate::service::RunOptions { foxglove: args.foxglove, reload: args.config.is_some().then_some(reload) };
    Ok(crate::service::run(&config, &options)?)
}

/// The `recover` subcommand: prints what was saved.
fn recover(args: &RecoverArgs) -> Result<(), Failure> {
    let report = crate::record::recover(&args.input, &args.output)?;
    let topics: Vec<String> = report.by_topic.iter().map(|(t, n)| format!("{t} {n}")).collect();
    println!(
        "recovered {} messages and {} metadata records from {} into {} ({})",
        report.messages,
        report.metadata,
        args.input.display(),
        args.output.display(),
        if topics.is_empty() { "no messages".to_owned() } else { topics.join(", ") }
    );
    match (&report.cut_short, report.input_complete) {
        (Some(e), _) => println!("the input was cut short ({e}); everything before its last whole chunk was saved"),
        (None, false) => println!("the input had no summary; every message was saved"),
        (None, true) => println!("the input was complete; every message was saved"),
    }
    Ok(())
}
