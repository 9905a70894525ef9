//! Fuzz target `export`: the body is `phongkit_conform::fuzzing::export` (see its table), which
//! `tests/fuzz_regressions.rs` also replays on stable.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| phongkit_conform::fuzzing::export(data));
