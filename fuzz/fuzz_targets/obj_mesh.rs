#![no_main]
//! Fuzz target: see `piano_fuzz::obj_mesh`.
libfuzzer_sys::fuzz_target!(|data: &[u8]| piano_fuzz::obj_mesh(data));
