//! cargo-fuzz target `ingest`: the body is `orr_daemon::fuzzing::ingest` (see there what it checks).
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| orr_daemon::fuzzing::ingest(data));
