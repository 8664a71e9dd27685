//! cargo-fuzz target `recognizer`: the body is `orr_daemon::fuzzing::recognizer` (see there what it checks).
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| orr_daemon::fuzzing::recognizer(data));
