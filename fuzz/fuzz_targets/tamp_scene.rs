#![no_main]
//! Fuzz target: see `piano_fuzz::tamp_scene`.
libfuzzer_sys::fuzz_target!(|data: &[u8]| piano_fuzz::tamp_scene(data));
