//! Integration tests of orr-core: one binary, one module per concern.
#![allow(clippy::unwrap_used)] // Test helpers unwrap by design: a failure is a test failure.

mod config;
mod geometry;
mod maps;
mod reconfigure;
mod scenarios;
mod subnormals;

/// The accurate preset as shipped (`configs/accurate.toml`), parsed.
fn accurate_preset() -> orr_core::RecognizerConfig {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../configs/accurate.toml")).unwrap();
    orr_core::RecognizerConfig::from_toml_str(&text).unwrap()
}
