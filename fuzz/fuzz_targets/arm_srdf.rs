#![no_main]
//! Fuzz target: see `piano_fuzz::arm_srdf`.
libfuzzer_sys::fuzz_target!(|data: &[u8]| piano_fuzz::arm_srdf(data));
