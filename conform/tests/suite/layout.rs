//! The Rust GPU-layout mirrors match naga's layout of the WGSL structs byte for byte.

use std::mem::{offset_of, size_of};

use phongkit::layout::{
    GpuCase, GpuDirectionalLight, GpuMaterial, GpuPointLight, GpuRenderObject, GpuRenderParams,
    GpuResult, GpuSpotLight,
};

/// (member name, offset) for each member of the named WGSL struct, and its size.
fn naga_layout(struct_name: &str) -> (Vec<(String, u32)>, u32) {
    let source = if struct_name.starts_with("Render") {
        let features = phongkit::specialise::SceneFeatures::GENERIC;
        phongkit::specialise::scene_wgsl(&features, phongkit::specialise::Stage::Render)
    } else {
        format!(
            "{}{}",
            phongkit::WGSL,
            phongkit_conform::shaders::CONFORMANCE_WGSL
        )
    };
    let module = naga::front::wgsl::parse_str(&source).unwrap();
    let mut layouter = naga::proc::Layouter::default();
    layouter.update(module.to_ctx()).unwrap();
    let (handle, ty) = module
        .types
        .iter()
        .find(|(_, t)| t.name.as_deref() == Some(struct_name))
        .unwrap_or_else(|| panic!("{struct_name} not in wgsl/phong.wgsl"));
    let naga::TypeInner::Struct { members, span } = &ty.inner else {
        panic!("{struct_name} is not a struct")
    };
    assert_eq!(layouter[handle].size, *span);
    let members = members
        .iter()
        .map(|m| (m.name.clone().unwrap(), m.offset))
        .collect();
    (members, *span)
}

macro_rules! assert_layout {
    ($wgsl:literal, $rust:ty, [$($field:ident),*]) => {{
        let (members, size) = naga_layout($wgsl);
        let rust: Vec<(String, u32)> =
            vec![$((stringify!($field).to_string(), offset_of!($rust, $field) as u32)),*];
        assert_eq!(rust, members, "member offsets of {}", $wgsl);
        assert_eq!(size_of::<$rust>() as u32, size, "size of {}", $wgsl);
    }};
}

#[test]
fn material_layout() {
    assert_layout!(
        "PhongMaterial",
        GpuMaterial,
        [ambient, diffuse, specular, shininess]
    );
}

#[test]
fn directional_light_layout() {
    assert_layout!(
        "PhongDirectionalLight",
        GpuDirectionalLight,
        [direction, color, specular]
    );
}

#[test]
fn point_light_layout() {
    assert_layout!(
        "PhongPointLight",
        GpuPointLight,
        [position, color, specular, attenuation]
    );
}

#[test]
fn spot_light_layout() {
    assert_layout!(
        "PhongSpotLight",
        GpuSpotLight,
        [
            position,
            direction,
            color,
            specular,
            attenuation,
            cos_inner,
            cos_outer
        ]
    );
}

#[test]
fn conformance_case_layout() {
    assert_layout!(
        "ConformanceCase",
        GpuCase,
        [
            material,
            position,
            directional_offset,
            normal,
            directional_count,
            camera,
            point_offset,
            ambient_light,
            point_count,
            spot_offset,
            spot_count
        ]
    );
    assert_layout!("ConformanceResult", GpuResult, [unclamped, clamped]);
}

#[test]
fn scene_shader_layouts() {
    use phongkit::layout::{GpuFragment, GpuSceneUniform};
    use phongkit::specialise::{SceneFeatures, Stage, scene_wgsl};
    let module =
        naga::front::wgsl::parse_str(&scene_wgsl(&SceneFeatures::GENERIC, Stage::Compute)).unwrap();
    let mut layouter = naga::proc::Layouter::default();
    layouter.update(module.to_ctx()).unwrap();
    let find = |name: &str| {
        let (_, ty) = module
            .types
            .iter()
            .find(|(_, t)| t.name.as_deref() == Some(name))
            .unwrap();
        let naga::TypeInner::Struct { members, span } = &ty.inner else {
            panic!()
        };
        (
            members
                .iter()
                .map(|m| (m.name.clone().unwrap(), m.offset))
                .collect::<Vec<_>>(),
            *span,
        )
    };
    let (members, size) = find("PhongSceneUniform");
    let rust = vec![
        (
            "ambient_light".to_string(),
            offset_of!(GpuSceneUniform, ambient_light) as u32,
        ),
        (
            "directional_count".to_string(),
            offset_of!(GpuSceneUniform, directional_count) as u32,
        ),
        (
            "camera".to_string(),
            offset_of!(GpuSceneUniform, camera) as u32,
        ),
        (
            "point_count".to_string(),
            offset_of!(GpuSceneUniform, point_count) as u32,
        ),
        (
            "spot_count".to_string(),
            offset_of!(GpuSceneUniform, spot_count) as u32,
        ),
    ];
    assert_eq!(rust, members);
    // A uniform's size rounds up to 16 bytes.
    assert_eq!(
        size_of::<GpuSceneUniform>() as u32,
        size.next_multiple_of(16)
    );
    let (members, size) = find("PhongFragment");
    let rust = vec![
        (
            "position".to_string(),
            offset_of!(GpuFragment, position) as u32,
        ),
        ("normal".to_string(), offset_of!(GpuFragment, normal) as u32),
    ];
    assert_eq!(rust, members);
    assert_eq!(size_of::<GpuFragment>() as u32, size);
}

#[test]
fn render_layouts() {
    assert_layout!(
        "RenderParams",
        GpuRenderParams,
        [
            eye,
            object_count,
            forward,
            width,
            right,
            height,
            up,
            background
        ]
    );
    assert_layout!(
        "RenderObject",
        GpuRenderObject,
        [material, a, kind, b, radius]
    );
}
