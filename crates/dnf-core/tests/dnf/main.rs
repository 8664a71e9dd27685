//! Integration tests of dnf-core: one binary, one module per concern.
#![allow(clippy::unwrap_used)] // Test helpers unwrap by design: a failure is a test failure.

mod common;
mod dynamics;
mod oracle;
mod properties;
mod readouts;
mod rejects;
mod retune;
