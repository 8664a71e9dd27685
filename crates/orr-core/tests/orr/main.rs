//! Integration tests of orr-core: one binary, one module per concern.
#![allow(clippy::unwrap_used)] // Test helpers unwrap by design: a failure is a test failure.

mod config;
mod geometry;
mod maps;
mod reconfigure;
mod scenarios;
