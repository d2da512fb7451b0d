#![no_main]
//! Fuzz target: see `piano_fuzz::visgraph_json`.
libfuzzer_sys::fuzz_target!(|data: &[u8]| piano_fuzz::visgraph_json(data));
