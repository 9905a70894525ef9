//! Byte-exact mirrors of the WGSL structs of `wgsl/phong.wgsl`, for uniform and storage
//! buffers. WGSL aligns `vec3f` to 16 bytes, so each `[f32; 3]` that is not followed by a
//! scalar carries an explicit padding float. `tests/layout.rs` checks every offset and
//! size against naga's layouter.
//!
//! ```
//! use glam::vec3;
//! use phongkit::layout::{GpuMaterial, GpuPointLight};
//! use phongkit::scene::{Material, PointLight};
//!
//! let m = GpuMaterial::from(&Material::diffuse(vec3(0.1, 0.8, 0.3)));
//! assert_eq!(std::mem::size_of::<GpuMaterial>(), 48); // WGSL's PhongMaterial
//! let bytes: &[u8] = bytemuck::bytes_of(&m); // ready for a uniform buffer
//! assert_eq!(bytes.len(), 48);
//! let light = PointLight {
//!     position: vec3(4.0, 5.0, 0.0),
//!     color: vec3(0.8, 0.8, 0.5),
//!     specular: vec3(0.8, 0.8, 0.5),
//!     attenuation: vec3(1.0, 0.0, 0.0),
//! };
//! assert_eq!(std::mem::size_of_val(&GpuPointLight::from(&light)), 64);
//! ```

use bytemuck::{Pod, Zeroable};

use crate::scene::{
    DirectionalLight, Fragment, Lights, Material, Object, PointLight, Shape, SpotLight,
};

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

/// Mirror of `ConformanceCase` of `conform/src/gpu/conformance.wgsl` (128 bytes): one fragment to
/// shade, with the ranges of its lights in the three light arrays.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct GpuCase {
    /// The fragment's material.
    pub material: GpuMaterial,
    /// Fragment position.
    pub position: [f32; 3],
    /// First directional light of this case.
    pub directional_offset: u32,
    /// Fragment normal.
    pub normal: [f32; 3],
    /// Number of directional lights.
    pub directional_count: u32,
    /// Camera position.
    pub camera: [f32; 3],
    /// First point light of this case.
    pub point_offset: u32,
    /// Ambient light.
    pub ambient_light: [f32; 3],
    /// Number of point lights.
    pub point_count: u32,
    /// First spot light of this case.
    pub spot_offset: u32,
    /// Number of spot lights.
    pub spot_count: u32,
    /// Padding to the struct's 16-byte alignment.
    pub _pad: [u32; 2],
}

/// Mirror of `ConformanceResult` (32 bytes): the colour before and after the clamp.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct GpuResult {
    /// xyz: the colour before `phong_saturate`; w unused.
    pub unclamped: [f32; 4],
    /// xyz: the final colour; w unused.
    pub clamped: [f32; 4],
}

impl GpuCase {
    /// The case of `fragment` lit by `lights`, whose lights start at `offsets`
    /// (directional, point, spot) in the batch's light arrays.
    pub fn new(fragment: &Fragment, lights: &Lights, offsets: [u32; 3]) -> Self {
        Self {
            material: GpuMaterial::from(&fragment.material),
            position: fragment.position.to_array(),
            directional_offset: offsets[0],
            normal: fragment.normal.to_array(),
            directional_count: lights.directional.len() as u32,
            camera: lights.camera.to_array(),
            point_offset: offsets[1],
            ambient_light: lights.ambient_light.to_array(),
            point_count: lights.point.len() as u32,
            spot_offset: offsets[2],
            spot_count: lights.spot.len() as u32,
            _pad: [0; 2],
        }
    }
}

/// Cases in the conformance kernel's layout: each [`GpuCase`] names its lights by offset
/// and count into the three light arrays. Plain data, read by every path to a driver
/// (`phongkit-conform`'s wgpu and raw-OpenGL backends alike).
///
/// ```
/// use glam::Vec3;
/// use phongkit::layout::Batch;
/// use phongkit::scene::{Fragment, Lights, Material, PointLight};
///
/// let lights = Lights {
///     point: vec![PointLight { position: Vec3::Y, color: Vec3::ONE, specular: Vec3::ONE, attenuation: Vec3::X }],
///     ..Lights::default()
/// };
/// let f = Fragment { position: Vec3::ZERO, normal: Vec3::Y, material: Material::diffuse(Vec3::ONE) };
/// // Two cases with lights of their own, then a scene's fragments sharing its lights.
/// let cases = Batch::from_cases([(&f, &lights), (&f, &lights)]);
/// assert_eq!((cases.cases.len(), cases.point.len()), (2, 2));
/// let scene = Batch::from_fragments(&lights, &[f, f, f]);
/// assert_eq!((scene.cases.len(), scene.point.len()), (3, 1));
/// ```
#[derive(Clone, Debug, Default)]
pub struct Batch {
    /// One entry per case.
    pub cases: Vec<GpuCase>,
    /// Directional lights of all cases.
    pub directional: Vec<GpuDirectionalLight>,
    /// Point lights of all cases.
    pub point: Vec<GpuPointLight>,
    /// Spot lights of all cases.
    pub spot: Vec<GpuSpotLight>,
}

impl Batch {
    /// Appends `lights` to the light arrays and returns their offsets.
    pub fn push_lights(&mut self, lights: &Lights) -> [u32; 3] {
        let offsets = [
            self.directional.len() as u32,
            self.point.len() as u32,
            self.spot.len() as u32,
        ];
        self.directional
            .extend(lights.directional.iter().map(GpuDirectionalLight::from));
        self.point
            .extend(lights.point.iter().map(GpuPointLight::from));
        self.spot.extend(lights.spot.iter().map(GpuSpotLight::from));
        offsets
    }

    /// The fragments of a scene as cases that share the scene's lights.
    pub fn from_fragments(lights: &Lights, fragments: &[Fragment]) -> Batch {
        let mut batch = Batch::default();
        let offsets = batch.push_lights(lights);
        batch.cases = fragments
            .iter()
            .map(|f| GpuCase::new(f, lights, offsets))
            .collect();
        batch
    }

    /// Cases of a fragment and lights of its own each: every case's lights go to the
    /// three arrays in case order.
    pub fn from_cases<'a>(cases: impl IntoIterator<Item = (&'a Fragment, &'a Lights)>) -> Batch {
        let mut batch = Batch::default();
        batch.push_cases(cases);
        batch
    }

    /// Appends cases as [`Batch::from_cases`] makes them (a batch built in parts is the
    /// batch of all the parts' cases).
    pub fn push_cases<'a>(&mut self, cases: impl IntoIterator<Item = (&'a Fragment, &'a Lights)>) {
        for (fragment, lights) in cases {
            let offsets = self.push_lights(lights);
            self.cases.push(GpuCase::new(fragment, lights, offsets));
        }
    }
}

/// Mirror of `PhongSceneUniform` of the scene shaders (48 bytes): ambient light, camera
/// and the runtime light counts.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct GpuSceneUniform {
    /// Ambient light.
    pub ambient_light: [f32; 3],
    /// Directional lights in use (for "up to" counts).
    pub directional_count: u32,
    /// Camera position.
    pub camera: [f32; 3],
    /// Point lights in use.
    pub point_count: u32,
    /// Spot lights in use.
    pub spot_count: u32,
    /// Padding to the uniform's 16-byte size multiple.
    pub _pad: [u32; 3],
}

impl From<&Lights> for GpuSceneUniform {
    fn from(l: &Lights) -> Self {
        Self {
            ambient_light: l.ambient_light.to_array(),
            directional_count: l.directional.len() as u32,
            camera: l.camera.to_array(),
            point_count: l.point.len() as u32,
            spot_count: l.spot.len() as u32,
            _pad: [0; 3],
        }
    }
}

/// Mirror of `PhongFragment` of the compute scene shader (32 bytes).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct GpuFragment {
    /// World position.
    pub position: [f32; 3],
    /// Padding.
    pub _pad0: f32,
    /// Normal.
    pub normal: [f32; 3],
    /// Padding to the struct's 16-byte alignment.
    pub _pad1: f32,
}

impl From<&Fragment> for GpuFragment {
    fn from(f: &Fragment) -> Self {
        Self {
            position: f.position.to_array(),
            normal: f.normal.to_array(),
            ..Self::default()
        }
    }
}

/// Mirror of `RenderParams` of `wgsl/render.wgsl` (80 bytes): the camera basis, the
/// image size, the object count and the background.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct GpuRenderParams {
    /// Camera position.
    pub eye: [f32; 3],
    /// Number of objects.
    pub object_count: u32,
    /// Unit view direction.
    pub forward: [f32; 3],
    /// Image width in pixels.
    pub width: f32,
    /// Unit right vector times tan(fov / 2) * aspect.
    pub right: [f32; 3],
    /// Image height in pixels.
    pub height: f32,
    /// Unit up vector times tan(fov / 2).
    pub up: [f32; 3],
    /// Padding.
    pub _pad0: f32,
    /// Colour of pixels that hit nothing.
    pub background: [f32; 3],
    /// Padding to the struct's 16-byte alignment.
    pub _pad1: f32,
}

/// Mirror of `RenderObject` of `wgsl/render.wgsl` (80 bytes): a sphere or a plane with
/// its material.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct GpuRenderObject {
    /// The material.
    pub material: GpuMaterial,
    /// Sphere centre, or a point on the plane.
    pub a: [f32; 3],
    /// 0 for a sphere, 1 for a plane.
    pub kind: u32,
    /// The plane's normal (unused for a sphere).
    pub b: [f32; 3],
    /// The sphere's radius (unused for a plane).
    pub radius: f32,
}

impl From<&Object> for GpuRenderObject {
    fn from(o: &Object) -> Self {
        let (a, kind, b, radius) = match o.shape {
            Shape::Sphere { center, radius } => (center, 0, glam::Vec3::ZERO, radius),
            Shape::Plane { point, normal } => (point, 1, normal, 0.0),
        };
        Self {
            material: GpuMaterial::from(&o.material),
            a: a.to_array(),
            kind,
            b: b.to_array(),
            radius,
        }
    }
}
