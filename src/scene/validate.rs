//! The domain of the model: which scene values the evaluators and shaders are defined for.

use std::sync::Arc;

use glam::Vec3;

use super::{DirectionalLight, Material, Object, PointLight, Scene, Shape, SpotLight, View};

/// The largest magnitudes a scene may hold. Inside them no intermediate of
/// `wgsl/phong.wgsl` overflows into a NaN (positions and normals stay below the square
/// root of f32::MAX; colours, exponents and coefficients are bounded so products stay
/// finite or overflow only to +inf, which the clamp maps to 1).
pub mod limits {
    /// Largest |component| of a position, camera, direction or normal.
    pub const MAX_COORDINATE: f32 = 1e18;
    /// Largest component of a colour or material coefficient.
    pub const MAX_COLOR: f32 = 1e6;
    /// Largest Phong exponent.
    pub const MAX_SHININESS: f32 = 1e6;
    /// Largest attenuation coefficient.
    pub const MAX_ATTENUATION: f32 = 1e6;
}

/// A scene that cannot be read or lies outside the model's domain. Every message is one
/// line (control characters in a path or key are escaped).
#[derive(Debug, Clone, thiserror::Error)]
pub enum SceneError {
    /// The file could not be read.
    #[error("cannot read scene {}: {}", one_line(.file), one_line(&.source.to_string()))]
    Io {
        /// The file.
        file: String,
        /// What the operating system said.
        source: Arc<std::io::Error>,
    },
    /// The text is not a scene: bad syntax, an unknown field, a wrong type or length.
    #[error("{}: {}", one_line(.at), one_line(.message))]
    Syntax {
        /// Where: a field path, or the line and column.
        at: String,
        /// What the parser said.
        message: String,
    },
    /// A value outside the model's domain.
    #[error("{}: {}", one_line(.path), one_line(.problem))]
    Invalid {
        /// The field path, e.g. `point_lights[1].attenuation`.
        path: String,
        /// What is wrong with it.
        problem: String,
    },
}

/// `text` with control characters escaped (`\n` for a newline in a key, say), so an
/// error stays on one line whatever the file holds.
pub fn one_line(text: &str) -> String {
    text.chars()
        .map(|c| {
            if c.is_control() {
                c.escape_default().to_string()
            } else {
                c.to_string()
            }
        })
        .collect()
}

fn invalid(path: &str, problem: String) -> SceneError {
    SceneError::Invalid {
        path: path.to_string(),
        problem,
    }
}

fn check_finite(path: &str, v: Vec3) -> Result<(), SceneError> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(invalid(path, format!("must be finite, got {v}")))
    }
}

/// A position, camera, direction or normal.
pub(crate) fn coordinate(path: &str, v: Vec3) -> Result<(), SceneError> {
    check_finite(path, v)?;
    if v.abs().max_element() > limits::MAX_COORDINATE {
        return Err(invalid(
            path,
            format!("components must lie within +-{:e}", limits::MAX_COORDINATE),
        ));
    }
    Ok(())
}

/// A colour or material coefficient.
pub(crate) fn color(path: &str, v: Vec3) -> Result<(), SceneError> {
    check_finite(path, v)?;
    if v.min_element() < 0.0 || v.max_element() > limits::MAX_COLOR {
        return Err(invalid(
            path,
            format!(
                "components must lie in [0, {:e}], got {v}",
                limits::MAX_COLOR
            ),
        ));
    }
    Ok(())
}

/// A Phong exponent.
pub(crate) fn shininess(path: &str, s: f32) -> Result<(), SceneError> {
    if !(s.is_finite() && s > 0.0 && s <= limits::MAX_SHININESS) {
        return Err(invalid(
            path,
            format!(
                "must be > 0 and at most {:e}, got {s}",
                limits::MAX_SHININESS
            ),
        ));
    }
    Ok(())
}

/// Attenuation coefficients (c, l, q).
pub(crate) fn attenuation(path: &str, v: Vec3) -> Result<(), SceneError> {
    check_finite(path, v)?;
    if v.min_element() < 0.0 || v.max_element() > limits::MAX_ATTENUATION || v == Vec3::ZERO {
        return Err(invalid(
            path,
            format!(
                "coefficients must lie in [0, {:e}] and not all be zero, got {v}",
                limits::MAX_ATTENUATION
            ),
        ));
    }
    Ok(())
}

/// Spot cut-off angles in degrees.
pub(crate) fn cutoffs_deg(path: &str, inner: f32, outer: f32) -> Result<(), SceneError> {
    for (name, deg) in [("inner_cutoff_deg", inner), ("outer_cutoff_deg", outer)] {
        if !(deg.is_finite() && (0.0..=180.0).contains(&deg)) {
            return Err(invalid(
                &format!("{path}.{name}"),
                format!("must lie in [0, 180], got {deg}"),
            ));
        }
    }
    if inner > outer {
        return Err(invalid(
            &format!("{path}.inner_cutoff_deg"),
            format!("must not exceed outer_cutoff_deg ({inner} > {outer})"),
        ));
    }
    Ok(())
}

pub(crate) fn material(path: &str, m: &Material) -> Result<(), SceneError> {
    color(&format!("{path}.ambient"), m.ambient)?;
    color(&format!("{path}.diffuse"), m.diffuse)?;
    color(&format!("{path}.specular"), m.specular)?;
    shininess(&format!("{path}.shininess"), m.shininess)
}

fn directional(path: &str, l: &DirectionalLight) -> Result<(), SceneError> {
    coordinate(&format!("{path}.direction"), l.direction)?;
    color(&format!("{path}.color"), l.color)?;
    color(&format!("{path}.specular"), l.specular)
}

fn point(path: &str, l: &PointLight) -> Result<(), SceneError> {
    coordinate(&format!("{path}.position"), l.position)?;
    color(&format!("{path}.color"), l.color)?;
    color(&format!("{path}.specular"), l.specular)?;
    attenuation(&format!("{path}.attenuation"), l.attenuation)
}

fn spot(path: &str, l: &SpotLight) -> Result<(), SceneError> {
    coordinate(&format!("{path}.position"), l.position)?;
    coordinate(&format!("{path}.direction"), l.direction)?;
    color(&format!("{path}.color"), l.color)?;
    color(&format!("{path}.specular"), l.specular)?;
    attenuation(&format!("{path}.attenuation"), l.attenuation)?;
    let cosines_ok = (-1.0..=1.0).contains(&l.cos_inner)
        && (-1.0..=1.0).contains(&l.cos_outer)
        && l.cos_inner >= l.cos_outer;
    if !cosines_ok {
        return Err(invalid(
            &format!("{path}.cos_inner"),
            format!(
                "cut-off cosines must satisfy 1 >= cos_inner >= cos_outer >= -1, got {} and {}",
                l.cos_inner, l.cos_outer
            ),
        ));
    }
    Ok(())
}

/// The whole scene, with paths named as in the scene file.
pub(crate) fn scene(s: &Scene) -> Result<(), SceneError> {
    color("ambient_light", s.lights.ambient_light)?;
    coordinate("camera", s.lights.camera)?;
    for (i, l) in s.lights.directional.iter().enumerate() {
        directional(&format!("directional_lights[{i}]"), l)?;
    }
    for (i, l) in s.lights.point.iter().enumerate() {
        point(&format!("point_lights[{i}]"), l)?;
    }
    for (i, l) in s.lights.spot.iter().enumerate() {
        spot(&format!("spot_lights[{i}]"), l)?;
    }
    for (i, f) in s.fragments.iter().enumerate() {
        coordinate(&format!("fragments[{i}].position"), f.position)?;
        coordinate(&format!("fragments[{i}].normal"), f.normal)?;
        material(&format!("fragments[{i}].material"), &f.material)?;
    }
    for (i, o) in s.objects.iter().enumerate() {
        object(&format!("objects[{i}]"), o)?;
    }
    Ok(())
}

/// What rendering needs beyond [`scene`]: objects and a usable camera orientation.
pub(crate) fn renderable(s: &Scene) -> Result<(), SceneError> {
    if s.objects.is_empty() {
        return Err(invalid(
            "objects",
            "rendering needs at least one sphere or plane".into(),
        ));
    }
    view(s.lights.camera, &s.view)
}

/// A renderable object: finite geometry of positive size.
fn object(path: &str, o: &Object) -> Result<(), SceneError> {
    match o.shape {
        Shape::Sphere { center, radius } => {
            coordinate(&format!("{path}.center"), center)?;
            if !(radius.is_finite() && radius > 0.0 && radius <= limits::MAX_COORDINATE) {
                return Err(invalid(
                    &format!("{path}.radius"),
                    format!(
                        "must be > 0 and at most {:e}, got {radius}",
                        limits::MAX_COORDINATE
                    ),
                ));
            }
        }
        Shape::Plane { point, normal } => {
            coordinate(&format!("{path}.point"), point)?;
            coordinate(&format!("{path}.normal"), normal)?;
            if normal.length() < MIN_DIRECTION {
                return Err(invalid(
                    &format!("{path}.normal"),
                    "must not be zero".into(),
                ));
            }
        }
    }
    material(&format!("{path}.material"), &o.material)
}

/// The shortest direction a view or a plane may have: below it normalising loses the
/// direction (the library's guard in `phong_safe_normalize` is 1.08e-19).
const MIN_DIRECTION: f32 = 1e-6;

/// The camera orientation: a defined view direction, an up vector not parallel to it
/// and a field of view in (0, 180) degrees.
pub(crate) fn view(camera: Vec3, v: &View) -> Result<(), SceneError> {
    coordinate("camera.look_at", v.look_at)?;
    coordinate("camera.up", v.up)?;
    let forward = v.look_at - camera;
    if forward.length() < MIN_DIRECTION {
        return Err(invalid(
            "camera.look_at",
            "must differ from camera.position".into(),
        ));
    }
    if v.up == Vec3::ZERO || forward.normalize().cross(v.up.normalize()).length() < MIN_DIRECTION {
        return Err(invalid(
            "camera.up",
            "must be non-zero and not parallel to look_at - position".into(),
        ));
    }
    if !(v.fov_deg.is_finite() && v.fov_deg > 0.0 && v.fov_deg < 180.0) {
        return Err(invalid(
            "camera.fov_deg",
            format!("must lie in (0, 180), got {}", v.fov_deg),
        ));
    }
    Ok(())
}
