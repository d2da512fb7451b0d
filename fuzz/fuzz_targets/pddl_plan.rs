#![no_main]
//! Fuzz target: see `piano_fuzz::pddl_plan`.
libfuzzer_sys::fuzz_target!(|data: &[u8]| piano_fuzz::pddl_plan(data));
