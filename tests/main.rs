//! The library's integration tests, one binary with a module per subject: everything here
//! runs on the CPU (no GPU, no external tool), so a plain `cargo test` at the top runs it.
//! The GPU and command-line tests are `phongkit-conform`'s (conform/tests); the table of
//! both is in `docs/testing.md`.

mod golden;
mod properties;
mod wgsl_library;
