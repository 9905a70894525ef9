//! The bytes a scene shader's read-only bindings hold, in the documented layout
//! (`generate.rs`), for any host: wgpu (`phongkit_conform::gpu::scene_buffers`), raw OpenGL or
//! Vulkan. The light arrays are padded to the shader's array length `N`.

use crate::layout::{
    GpuDirectionalLight, GpuMaterial, GpuPointLight, GpuSceneUniform, GpuSpotLight,
};
use crate::scene::{Lights, Material};

use super::features::{LightCount, SceneFeatures};
use super::generate::{COUNTS_BINDING, Stage, array_len, counts_in_storage, lights_in_one_block};

/// One binding's contents.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct BindingData {
    /// The binding number in group 0 (and the GLSL block's binding).
    pub binding: u32,
    /// The GLSL block name a GL host binds it by
    /// ([`crate::export::interface`]: `PhongSceneBlock`, ...).
    pub block: &'static str,
    /// The bytes (std140 and std430 alike: every struct is a multiple of 16 bytes).
    pub bytes: Vec<u8>,
}

/// `lights` as an array of `N` (the shader's length; unused entries zero).
fn padded<T: bytemuck::Pod + Default>(count: LightCount, mut v: Vec<T>) -> Vec<u8> {
    v.resize((array_len(count) as usize).max(v.len()), T::default());
    bytemuck::cast_slice(&v).to_vec()
}

/// The bindings every stage of a scene shader reads: 0 (the scene uniform: ambient light,
/// camera, counts) and the light arrays the features have, at 2, 3 and 4 (one binding per
/// light type), or in the compute stage one block at 2 holding them all in that order
/// ([`super::lights_in_one_block`]), and there, with "up to" counts, binding 0's bytes again
/// at [`COUNTS_BINDING`] ([`super::counts_in_storage`]).
///
/// ```
/// use glam::Vec3;
/// use phongkit::scene::{DirectionalLight, Lights, PointLight};
/// use phongkit::specialise::{SceneFeatures, Stage, light_bindings};
///
/// let lights = Lights {
///     directional: vec![DirectionalLight { direction: -Vec3::Y, color: Vec3::ONE, specular: Vec3::ONE }],
///     point: vec![PointLight { position: Vec3::Y, color: Vec3::ONE, specular: Vec3::ONE, attenuation: Vec3::X }; 4],
///     ..Lights::default()
/// };
/// let features = SceneFeatures::of_lights(&lights, true);
/// let fragment = light_bindings(&features, Stage::Fragment, &lights);
/// assert_eq!(fragment.iter().map(|b| b.binding).collect::<Vec<_>>(), [0, 2, 3]);
/// assert_eq!(fragment[2].block, "PhongPointLightsBlock");
/// assert_eq!(fragment[2].bytes.len(), 4 * 64);
/// let compute = light_bindings(&features, Stage::Compute, &lights);
/// assert_eq!(compute.iter().map(|b| b.binding).collect::<Vec<_>>(), [0, 2]);
/// assert_eq!(compute[1].block, "PhongLightsBlock");
/// assert_eq!(compute[1].bytes, [fragment[1].bytes.clone(), fragment[2].bytes.clone()].concat());
/// ```
pub fn light_bindings(features: &SceneFeatures, stage: Stage, lights: &Lights) -> Vec<BindingData> {
    let f = features;
    let scene = BindingData {
        binding: 0,
        block: "PhongSceneBlock",
        bytes: bytemuck::bytes_of(&GpuSceneUniform::from(lights)).to_vec(),
    };
    let arrays = [
        (f.directional, 2, "PhongDirectionalLightsBlock", {
            let v: Vec<GpuDirectionalLight> = lights.directional.iter().map(Into::into).collect();
            padded(f.directional, v)
        }),
        (f.point, 3, "PhongPointLightsBlock", {
            let v: Vec<GpuPointLight> = lights.point.iter().map(Into::into).collect();
            padded(f.point, v)
        }),
        (f.spot, 4, "PhongSpotLightsBlock", {
            let v: Vec<GpuSpotLight> = lights.spot.iter().map(Into::into).collect();
            padded(f.spot, v)
        }),
    ];
    let present = arrays.into_iter().filter(|(count, ..)| count.present());
    let counts = counts_in_storage(f, stage).then(|| BindingData {
        binding: COUNTS_BINDING,
        block: "PhongSceneCountsBlock",
        bytes: scene.bytes.clone(),
    });
    let mut out = vec![scene];
    out.extend(counts);
    if lights_in_one_block(stage) {
        let bytes: Vec<u8> = present.flat_map(|(.., bytes)| bytes).collect();
        if !bytes.is_empty() {
            out.push(BindingData {
                binding: 2,
                block: "PhongLightsBlock",
                bytes,
            });
        }
    } else {
        out.extend(present.map(|(_, binding, block, bytes)| BindingData {
            binding,
            block,
            bytes,
        }));
    }
    out
}

/// Binding 1: the material.
pub fn material_binding(material: &Material) -> BindingData {
    BindingData {
        binding: 1,
        block: "PhongMaterialBlock",
        bytes: bytemuck::bytes_of(&GpuMaterial::from(material)).to_vec(),
    }
}

/// Binding 11, which the vertex stage reads: the column-major `view_projection` matrix
/// (64 bytes, `PhongTransformBlock`). Positions and normals arrive in world space: fold the
/// model matrix in on the host (or transform the vertices first).
///
/// ```
/// use glam::{Mat4, Vec3};
/// use phongkit::specialise::transform_binding;
///
/// // Your camera's matrices (glam's look_at_rh and perspective_rh, say).
/// let view = Mat4::from_translation(Vec3::new(0.0, -3.0, -6.0));
/// let projection = Mat4::from_scale(Vec3::new(0.75, 1.0, -0.01));
/// let b = transform_binding(projection * view);
/// assert_eq!((b.binding, b.block, b.bytes.len()), (11, "PhongTransformBlock", 64));
/// // Column-major, as WGSL's mat4x4f and GLSL's mat4 read it: the translation is last.
/// assert_eq!(&b.bytes[48..52], &0.0f32.to_le_bytes());
/// assert_eq!(&b.bytes[52..56], &(-3.0f32).to_le_bytes());
/// ```
pub fn transform_binding(view_projection: glam::Mat4) -> BindingData {
    BindingData {
        binding: 11,
        block: "PhongTransformBlock",
        bytes: bytemuck::cast_slice(&view_projection.to_cols_array()).to_vec(),
    }
}

/// Bindings 7 and 8 (range culling's storage buffers: the range of each point and spot
/// light in x), for the light types the features have; none without range culling.
pub fn range_bindings(
    features: &SceneFeatures,
    lights: &Lights,
    material: &Material,
) -> Vec<BindingData> {
    if !features.light_range {
        return Vec::new();
    }
    let (point, spot) = super::range::light_ranges(lights, material);
    let f = features;
    [
        (f.point, 7, "PhongPointRangesBlock", point),
        (f.spot, 8, "PhongSpotRangesBlock", spot),
    ]
    .into_iter()
    .filter(|(count, ..)| count.present())
    .map(|(count, binding, block, ranges)| BindingData {
        binding,
        block,
        bytes: padded(
            count,
            ranges.into_iter().map(|x| [x, 0.0, 0.0, 0.0]).collect(),
        ),
    })
    .collect()
}
