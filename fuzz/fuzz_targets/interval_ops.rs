//! Fuzz target `interval_ops`: the body is `phongkit_conform::fuzzing::interval_ops` (see its table), which
//! `tests/fuzz_regressions.rs` also replays on stable.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| phongkit_conform::fuzzing::interval_ops(data));
