//! cargo-fuzz target `recognizer`: the body is `orr_tests::fuzzing::recognizer` (see there what it checks).
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| orr_tests::fuzzing::recognizer(data));
