//! Fuzz target `shards`: the body is `phongkit_conform::fuzzing::shards` (see its table), which
//! `conform/tests/fuzz_regressions.rs` also replays on stable Rust.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| phongkit_conform::fuzzing::shards(data));
