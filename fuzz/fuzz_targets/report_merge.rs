//! Fuzz target `report_merge`: the body is `phongkit_conform::fuzzing::report_merge` (see its table), which
//! `conform/tests/fuzz_regressions.rs` also replays on stable Rust.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| phongkit_conform::fuzzing::report_merge(data));
