#![no_main]
//! Fuzz target: see `piano_fuzz::pomdp_gz`.
libfuzzer_sys::fuzz_target!(|data: &[u8]| piano_fuzz::pomdp_gz(data));
