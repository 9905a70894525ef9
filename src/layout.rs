//! Byte-exact mirrors of the WGSL structs of `wgsl/phong.wgsl`, for uniform and storage
//! buffers. WGSL aligns `vec3f` to 16 bytes, so each `[f32; 3]` that is not followed by a
//! scalar carries an explicit padding float. `tests/layout.rs` checks every offset and
//! size against naga's layouter.

use bytemuck::{Pod, Zeroable};

use crate::scene::{DirectionalLight, Material, PointLight, SpotLight};

/// Mirror of `PhongMaterial` (48 bytes).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct GpuMaterial {
    /// k_a.
    pub ambient: [f32; 3],
    /// Padding to the next vec3f.
    pub _pad0: f32,
    /// k_d.
    pub diffuse: [f32; 3],
    /// Padding to the next vec3f.
    pub _pad1: f32,
    /// k_s.
    pub specular: [f32; 3],
    /// The Phong exponent.
    pub shininess: f32,
}

/// Mirror of `PhongDirectionalLight` (48 bytes).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct GpuDirectionalLight {
    /// Direction of travel.
    pub direction: [f32; 3],
    /// Padding.
    pub _pad0: f32,
    /// i_d.
    pub color: [f32; 3],
    /// Padding.
    pub _pad1: f32,
    /// i_s.
    pub specular: [f32; 3],
    /// Padding to the struct's 16-byte alignment.
    pub _pad2: f32,
}

/// Mirror of `PhongPointLight` (64 bytes).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct GpuPointLight {
    /// Position.
    pub position: [f32; 3],
    /// Padding.
    pub _pad0: f32,
    /// i_d.
    pub color: [f32; 3],
    /// Padding.
    pub _pad1: f32,
    /// i_s.
    pub specular: [f32; 3],
    /// Padding.
    pub _pad2: f32,
    /// (c, l, q).
    pub attenuation: [f32; 3],
    /// Padding to the struct's 16-byte alignment.
    pub _pad3: f32,
}

/// Mirror of `PhongSpotLight` (96 bytes).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct GpuSpotLight {
    /// Position.
    pub position: [f32; 3],
    /// Padding.
    pub _pad0: f32,
    /// Aim.
    pub direction: [f32; 3],
    /// Padding.
    pub _pad1: f32,
    /// i_d.
    pub color: [f32; 3],
    /// Padding.
    pub _pad2: f32,
    /// i_s.
    pub specular: [f32; 3],
    /// Padding.
    pub _pad3: f32,
    /// (c, l, q).
    pub attenuation: [f32; 3],
    /// Cosine of the inner cut-off.
    pub cos_inner: f32,
    /// Cosine of the outer cut-off.
    pub cos_outer: f32,
    /// Padding to the struct's 16-byte alignment.
    pub _pad4: [f32; 3],
}

impl From<&Material> for GpuMaterial {
    fn from(m: &Material) -> Self {
        Self {
            ambient: m.ambient.to_array(),
            diffuse: m.diffuse.to_array(),
            specular: m.specular.to_array(),
            shininess: m.shininess,
            ..Self::default()
        }
    }
}

impl From<&DirectionalLight> for GpuDirectionalLight {
    fn from(l: &DirectionalLight) -> Self {
        Self {
            direction: l.direction.to_array(),
            color: l.color.to_array(),
            specular: l.specular.to_array(),
            ..Self::default()
        }
    }
}

impl From<&PointLight> for GpuPointLight {
    fn from(l: &PointLight) -> Self {
        Self {
            position: l.position.to_array(),
            color: l.color.to_array(),
            specular: l.specular.to_array(),
            attenuation: l.attenuation.to_array(),
            ..Self::default()
        }
    }
}

impl From<&SpotLight> for GpuSpotLight {
    fn from(l: &SpotLight) -> Self {
        Self {
            position: l.position.to_array(),
            direction: l.direction.to_array(),
            color: l.color.to_array(),
            specular: l.specular.to_array(),
            attenuation: l.attenuation.to_array(),
            cos_inner: l.cos_inner,
            cos_outer: l.cos_outer,
            ..Self::default()
        }
    }
}
