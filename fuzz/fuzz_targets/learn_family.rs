#![no_main]
//! Fuzz target: see `piano_fuzz::learn_family`.
libfuzzer_sys::fuzz_target!(|data: &[u8]| piano_fuzz::learn_family(data));
