#![no_main]
//! Fuzz target: see `piano_fuzz::mbm_problems`.
libfuzzer_sys::fuzz_target!(|data: &[u8]| piano_fuzz::mbm_problems(data));
