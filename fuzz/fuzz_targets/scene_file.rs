//! Fuzz target `scene_file`: the body is `phongkit_conform::fuzzing::scene_file` (see its table), which
//! `tests/fuzz_regressions.rs` also replays on stable.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| phongkit_conform::fuzzing::scene_file(data));
