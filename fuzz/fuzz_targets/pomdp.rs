#![no_main]
//! Fuzz target: see `piano_fuzz::pomdp`.
libfuzzer_sys::fuzz_target!(|data: &[u8]| piano_fuzz::pomdp(data));
