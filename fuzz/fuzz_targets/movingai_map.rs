#![no_main]
//! Fuzz target: see `piano_fuzz::movingai_map`.
libfuzzer_sys::fuzz_target!(|data: &[u8]| piano_fuzz::movingai_map(data));
