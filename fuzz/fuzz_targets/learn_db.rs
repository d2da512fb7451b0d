#![no_main]
//! Fuzz target: see `piano_fuzz::learn_db`.
libfuzzer_sys::fuzz_target!(|data: &[u8]| piano_fuzz::learn_db(data));
