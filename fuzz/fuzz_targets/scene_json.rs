#![no_main]
//! Fuzz target: see `piano_fuzz::scene_json`.
libfuzzer_sys::fuzz_target!(|data: &[u8]| piano_fuzz::scene_json(data));
