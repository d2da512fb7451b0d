#![no_main]
//! Fuzz target: see `piano_fuzz::pddl`.
libfuzzer_sys::fuzz_target!(|data: &[u8]| piano_fuzz::pddl(data));
