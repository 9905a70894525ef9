//! phongkit-conform's integration tests (the GPU, OpenGL, command-line and docs ones), one
//! binary with a module per subject (as naga and wgpu do), so wgpu, naga and the library
//! are linked once. Each module's header says what it checks; `docs/testing.md` has the
//! table. They run the `phongkit` binary, which needs the default feature `cli`.
#![cfg(feature = "cli")]

mod common;

mod atomic_writes;
mod bad_input;
mod browser;
mod caller_device;
mod cli_eval;
#[cfg(feature = "naga_oil")]
mod compose;
mod device_faults;
mod docs;
mod drivers;
mod examples;
mod export;
#[cfg(feature = "fuzzing")]
mod fuzz_regressions;
mod gl_includes;
mod gl_scene;
mod gpu_conformance;
mod layout;
mod library_fixtures;
mod oracle;
mod render;
mod specialisation;
mod variants;
mod web;
