//! Host-side scene types: materials, the three light types, fragments and scenes.
//!
//! These are plain glam types in f32, the precision the GPU shades in. A scene read
//! from a file ([`file::parse`]) is validated; a scene built in code should be checked
//! with [`Scene::validate`] before it is shaded, because the evaluators document their
//! results only for the validated domain ([`limits`]).

pub mod file;
pub(crate) mod validate;

use glam::Vec3;

pub use validate::{SceneError, limits, one_line};

/// Surface reflection coefficients (k_a, k_d, k_s) and the Phong exponent.
///
/// Ten f32 in this order (`repr(C)`, no padding), so a slice of them can be cast with
/// bytemuck.
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
#[repr(C)]
pub struct Material {
    /// k_a, per channel.
    pub ambient: Vec3,
    /// k_d, per channel.
    pub diffuse: Vec3,
    /// k_s, per channel.
    pub specular: Vec3,
    /// The Phong exponent; must be > 0.
    pub shininess: f32,
}

impl Material {
    /// The default shininess of the model.
    pub const DEFAULT_SHININESS: f32 = 32.0;

    /// A diffuse-only material whose ambient coefficient is its diffuse colour.
    pub fn diffuse(diffuse: Vec3) -> Self {
        Self {
            ambient: diffuse,
            diffuse,
            specular: Vec3::ZERO,
            shininess: Self::DEFAULT_SHININESS,
        }
    }
}

/// A light infinitely far away.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DirectionalLight {
    /// The direction the light travels, from the light into the scene.
    pub direction: Vec3,
    /// Diffuse intensity i_d.
    pub color: Vec3,
    /// Specular intensity i_s.
    pub specular: Vec3,
}

/// A light at a point, attenuated with distance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointLight {
    /// Where the light is.
    pub position: Vec3,
    /// Diffuse intensity i_d.
    pub color: Vec3,
    /// Specular intensity i_s.
    pub specular: Vec3,
    /// (constant, linear, quadratic) coefficients: 1 / (c + l d + q d^2).
    pub attenuation: Vec3,
}

/// A point light restricted to a cone.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpotLight {
    /// Where the light is.
    pub position: Vec3,
    /// Where the spot points.
    pub direction: Vec3,
    /// Diffuse intensity i_d.
    pub color: Vec3,
    /// Specular intensity i_s.
    pub specular: Vec3,
    /// (constant, linear, quadratic) attenuation coefficients.
    pub attenuation: Vec3,
    /// Cosine of the inner cut-off angle; at least `cos_outer`.
    pub cos_inner: f32,
    /// Cosine of the outer cut-off angle.
    pub cos_outer: f32,
}

impl SpotLight {
    /// The cosines of cut-off angles given in degrees, rounded once from f64 to f32.
    /// Precondition: `0 <= inner_deg <= outer_deg <= 180`.
    pub fn cutoff_cosines(inner_deg: f64, outer_deg: f64) -> (f32, f32) {
        (cos_deg(inner_deg), cos_deg(outer_deg))
    }
}

/// cos of an angle in degrees, exact at the multiples of 90 degrees the scene files use
/// for hard axis-aligned cones (f64's cos(pi/2) is 6e-17, not 0).
fn cos_deg(deg: f64) -> f32 {
    match deg {
        0.0 => 1.0,
        90.0 => 0.0,
        180.0 => -1.0,
        _ => deg.to_radians().cos() as f32,
    }
}

/// A point to shade: where it is, its (not necessarily unit) normal, and its material.
///
/// Sixteen f32 in this order (`repr(C)`, no padding): the CPU lanes read 24 fragments
/// at a time as rows of sixteen floats.
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
#[repr(C)]
pub struct Fragment {
    /// World-space position.
    pub position: Vec3,
    /// Surface normal; normalised by the evaluators (a zero normal gives ambient only).
    pub normal: Vec3,
    /// The material, with the fragment's overrides already applied.
    pub material: Material,
}

/// One light, whatever its type.
#[derive(Clone, Copy, Debug)]
pub enum LightRef<'a> {
    /// A directional light.
    Directional(&'a DirectionalLight),
    /// A point light.
    Point(&'a PointLight),
    /// A spot light.
    Spot(&'a SpotLight),
}

/// Everything that lights the fragments: ambient light, camera and lights.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Lights {
    /// i_a, the scene's ambient light.
    pub ambient_light: Vec3,
    /// The camera (eye) position; V = normalize(camera - position).
    pub camera: Vec3,
    /// Directional lights, shaded in this order.
    pub directional: Vec<DirectionalLight>,
    /// Point lights, shaded after the directional ones.
    pub point: Vec<PointLight>,
    /// Spot lights, shaded last.
    pub spot: Vec<SpotLight>,
}

impl Lights {
    /// Every light in shading order (directional, point, spot).
    pub fn iter(&self) -> impl Iterator<Item = LightRef<'_>> {
        self.directional
            .iter()
            .map(LightRef::Directional)
            .chain(self.point.iter().map(LightRef::Point))
            .chain(self.spot.iter().map(LightRef::Spot))
    }

    /// How many lights of all types there are.
    pub fn count(&self) -> usize {
        self.directional.len() + self.point.len() + self.spot.len()
    }
}

/// Where the camera looks, for rendering (`phongkit render`, in `phongkit-conform`); its position is
/// [`Lights::camera`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct View {
    /// The point at the centre of the image; must differ from the camera position.
    pub look_at: Vec3,
    /// Which way is up in the image; must not be parallel to the view direction.
    pub up: Vec3,
    /// The vertical field of view in degrees, in (0, 180).
    pub fov_deg: f32,
}

impl Default for View {
    /// Looking at the origin with +y up and a 45 degree field of view.
    fn default() -> Self {
        Self {
            look_at: Vec3::ZERO,
            up: Vec3::Y,
            fov_deg: 45.0,
        }
    }
}

/// A surface the renderer ray-casts analytically.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Shape {
    /// A sphere; `radius > 0`.
    Sphere {
        /// Its centre.
        center: Vec3,
        /// Its radius.
        radius: f32,
    },
    /// An infinite plane through `point`, lit on the side its (non-zero) `normal` faces.
    Plane {
        /// A point on the plane.
        point: Vec3,
        /// Its normal.
        normal: Vec3,
    },
}

/// A shape with its material, as rendered by `phongkit render`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Object {
    /// The geometry.
    pub shape: Shape,
    /// The material, with the object's overrides of the scene material applied.
    pub material: Material,
}

/// A scene: the lights and the fragments to shade with them, and, for rendering, the
/// objects and where the camera looks.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Scene {
    /// Ambient light, camera and lights.
    pub lights: Lights,
    /// The fragments, shaded in order.
    pub fragments: Vec<Fragment>,
    /// The objects `phongkit render` ray-casts (fragments are ignored there).
    pub objects: Vec<Object>,
    /// The camera's orientation for rendering.
    pub view: View,
    /// The colour of pixels that hit no object (each channel in [0, 1] shows as is).
    pub background: Vec3,
}

impl Scene {
    /// Checks every value against the model's domain; the error names the field path.
    pub fn validate(&self) -> Result<(), SceneError> {
        validate::scene(self)
    }

    /// Checks, beyond [`Scene::validate`], what rendering needs: at least one object, a
    /// `look_at` away from the camera, an `up` not parallel to the view and a field of
    /// view in (0, 180) degrees.
    pub fn validate_for_render(&self) -> Result<(), SceneError> {
        validate::scene(self)?;
        validate::renderable(self)
    }
}
