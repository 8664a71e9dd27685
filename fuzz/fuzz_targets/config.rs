//! cargo-fuzz target `config`: the body is `orr_tests::fuzzing::config` (see there what it checks).
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| orr_tests::fuzzing::config(data));
