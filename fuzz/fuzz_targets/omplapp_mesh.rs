#![no_main]
//! Fuzz target: see `piano_fuzz::omplapp_mesh`.
libfuzzer_sys::fuzz_target!(|data: &[u8]| piano_fuzz::omplapp_mesh(data));
