//! A renderer composing the library with naga_oil (`#import phongkit::phong`). Plain
//! prepending, where only the `phong_`/`Phong` prefix keeps names apart, is checked in
//! `wgsl_library`.

use crate::common::{USER_COMPUTE_BODY, USER_COMPUTE_IMPORTS, user_compute_matches};
use glam::Vec3;
use phongkit::variant::Variant;

#[test]
fn a_naga_oil_composed_shader_runs_on_lavapipe_like_the_reference() {
    use naga_oil::compose::{Composer, NagaModuleDescriptor};

    for variant in [Variant::Precise, Variant::Stable, Variant::Fast] {
        let mut composer = Composer::default();
        phongkit::compose::add_to(&mut composer, variant).unwrap();
        let module = composer
            .make_naga_module(NagaModuleDescriptor {
                source: &format!("#import {USER_COMPUTE_IMPORTS}\n{USER_COMPUTE_BODY}"),
                file_path: "user_compute.wgsl",
                ..Default::default()
            })
            .unwrap_or_else(|e| panic!("{variant:?}: {}", e.emit_to_string(&composer)));
        let info = naga::valid::Validator::new(
            naga::valid::ValidationFlags::all(),
            naga::valid::Capabilities::empty(),
        )
        .validate(&module)
        .unwrap();
        let wgsl =
            naga::back::wgsl::write_string(&module, &info, naga::back::wgsl::WriterFlags::empty())
                .unwrap();
        // On lavapipe, on the buffers phongkit's own scene shaders get.
        user_compute_matches(
            wgsl,
            |lights, f| {
                variant
                    .shade_unclamped(lights, f)
                    .clamp(Vec3::ZERO, Vec3::ONE)
            },
            &format!("{variant:?}"),
        );
    }
}

#[test]
fn every_variant_composes_under_the_import_path() {
    use naga_oil::compose::Composer;
    for variant in Variant::ALL {
        if variant == Variant::F16 {
            // `enable f16;` is not a directive naga_oil 0.23 accepts inside a module.
            continue;
        }
        let mut composer = Composer::default();
        phongkit::compose::add_to(&mut composer, variant)
            .unwrap_or_else(|e| panic!("{variant:?}: {}", e.emit_to_string(&composer)));
        assert!(composer.contains_module(phongkit::compose::IMPORT_PATH));
    }
}
