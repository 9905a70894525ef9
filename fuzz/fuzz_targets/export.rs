//! Fuzz target `export`: the body is `phongkit::fuzzing::export` (see its table), which
//! `tests/fuzz_regressions.rs` also replays on stable.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| phongkit::fuzzing::export(data));
