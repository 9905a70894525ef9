#![warn(missing_docs)]
//! phongkit-conform: the GPU half of [`phongkit`]. It runs phongkit's WGSL (or
//! your own shader built on it) on a wgpu device or raw OpenGL and judges every result
//! against phongkit's reference with interval bounds.
//!
//! Every GPU entry point takes the caller's device: build a [`gpu::Gpu`] from your own
//! `wgpu::Device` and `wgpu::Queue` ([`gpu::Gpu::from_device`]), or open lavapipe, as the
//! `phongkit` command does ([`gpu::Gpu::lavapipe`]).
//!
//! | module | what |
//! |---|---|
//! | [`shaders`], [`backend`] | the conformance kernel's WGSL and GLSL sources; the backends by name |
//! | [`gpu`] | the wgpu glue: devices, the conformance kernel as wgpu pipelines, scene kernels |
//! | [`gl`] | raw OpenGL on Mesa (EGL, no window): the committed GLSL includes compiled by the driver itself |
//! | [`runner`] | a batch on every backend, wgpu and OpenGL alike |
//! | [`conformance`] | cases, verdicts, reports and their merge; a whole run on a device |
//! | [`render`] | the ray-cast render pipeline and its CPU mirror (`phongkit render`) |
//! | [`mod@bench`] | benchmark workloads and the harnesses behind `phongkit bench` and `phongkit stress` |
//! | [`browser`] | the `browser` backend: Tint in headless Chromium, served from 127.0.0.1 |
//! | [`demo`] | the live demo's assets (`web/demo`) |
//! | [`atomic`] | output files written atomically |
//! | `cli` | the `phongkit` command as a function (feature `cli`, on by default) |
//! | `fuzzing` | the fuzz targets' bodies (feature `fuzzing`) |
//!
//! Layers point down only: `cli` uses the others; `conformance`, `render` and `bench`
//! use [`runner`] and [`gpu`]; [`runner`] uses [`gpu`] and [`gl`], which never import each
//! other: they share [`phongkit::layout::Batch`]'s plain data, [`shaders`] and the
//! [`backend`] names.

pub mod atomic;
pub mod backend;
pub mod bench;
pub mod browser;
#[cfg(feature = "cli")]
pub mod cli;
pub mod conformance;
pub mod demo;
#[cfg(feature = "fuzzing")]
pub mod fuzzing;
pub mod gl;
pub mod gpu;
pub mod render;
pub mod runner;
pub mod shaders;

// The pages' Rust blocks are doctests (conform/tests/suite/docs.rs runs their other blocks).
#[cfg(doctest)]
#[doc = include_str!("../../README.md")]
struct ReadmeDoctests;

#[cfg(doctest)]
#[doc = include_str!("../../docs/specialisation.md")]
struct SpecialisationDoctests;

#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ConformReadmeDoctests;
