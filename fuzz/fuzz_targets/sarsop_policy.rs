#![no_main]
//! Fuzz target: see `piano_fuzz::sarsop_policy`.
libfuzzer_sys::fuzz_target!(|data: &[u8]| piano_fuzz::sarsop_policy(data));
