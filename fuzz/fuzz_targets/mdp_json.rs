#![no_main]
//! Fuzz target: see `piano_fuzz::mdp_json`.
libfuzzer_sys::fuzz_target!(|data: &[u8]| piano_fuzz::mdp_json(data));
