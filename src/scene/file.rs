//! Scene files: JSON or TOML, parsed strictly (unknown fields are errors) and validated.
//!
//! Schema (every list optional; `ambient_light` and `camera` default to zero):
//!
//! ```json
//! { "ambient_light": [r,g,b], "camera": [x,y,z],
//!   "material": { "ambient": [..], "diffuse": [..], "specular": [..], "shininess": 32 },
//!   "directional_lights": [ { "direction": [..], "color": [..], "specular": [..] } ],
//!   "point_lights": [ { "position": [..], "color": [..], "specular": [..], "attenuation": [1,0,0] } ],
//!   "spot_lights": [ { "position": [..], "direction": [..], "color": [..], "specular": [..],
//!                      "attenuation": [..], "inner_cutoff_deg": 12.5, "outer_cutoff_deg": 17.5 } ],
//!   "fragments": [ { "position": [..], "normal": [..], "material": { ..partial override.. } } ],
//!   "objects": [ { "sphere": { "center": [..], "radius": 1 }, "material": { ..override.. } },
//!                { "plane": { "point": [..], "normal": [..] }, "material": { .. } } ],
//!   "background": [r,g,b] }
//! ```
//!
//! For `phongkit render` the camera may instead be an object:
//! `{ "position": [..], "look_at": [..], "up": [0,1,0], "fov_deg": 45 }` (`look_at` defaults
//! to the origin, `up` to +y, `fov_deg` to 45, the vertical field of view). `objects` are
//! what the renderer ray-casts; each has exactly one of `sphere` or `plane`. `background`
//! (default black) is the colour of pixels that hit nothing.
//!
//! A fragment's `material` overrides the scene's field by field. `diffuse` must come from
//! one of them; `ambient` defaults to the resulting diffuse, `specular` to 0, `shininess`
//! to 32. A light's `specular` defaults to its `color`; `attenuation` to (1, 0, 0).

use std::io::Read as _;
use std::path::Path;

use glam::Vec3;
use serde::Deserialize;

use super::validate::{self as check, SceneError};
use super::{
    DirectionalLight, Fragment, Lights, Material, Object, PointLight, Scene, Shape, SpotLight, View,
};

/// The syntax of a scene file.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// JSON (the default, and what `-` on stdin is).
    Json,
    /// TOML (chosen by the `.toml` extension).
    Toml,
}

impl Format {
    /// TOML for a `.toml` path, JSON otherwise.
    pub fn from_path(path: &Path) -> Format {
        match path.extension().and_then(|e| e.to_str()) {
            Some(ext) if ext.eq_ignore_ascii_case("toml") => Format::Toml,
            _ => Format::Json,
        }
    }
}

type V3 = [f32; 3];

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct MaterialFile {
    ambient: Option<V3>,
    diffuse: Option<V3>,
    specular: Option<V3>,
    shininess: Option<f32>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct DirectionalFile {
    direction: V3,
    color: V3,
    specular: Option<V3>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PointFile {
    position: V3,
    color: V3,
    specular: Option<V3>,
    attenuation: Option<V3>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SpotFile {
    position: V3,
    direction: V3,
    color: V3,
    specular: Option<V3>,
    attenuation: Option<V3>,
    inner_cutoff_deg: f32,
    outer_cutoff_deg: f32,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FragmentFile {
    position: V3,
    normal: V3,
    #[serde(default)]
    material: MaterialFile,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SphereFile {
    center: V3,
    radius: f32,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PlaneFile {
    point: V3,
    normal: V3,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ObjectFile {
    sphere: Option<SphereFile>,
    plane: Option<PlaneFile>,
    #[serde(default)]
    material: MaterialFile,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ViewFile {
    position: V3,
    look_at: Option<V3>,
    up: Option<V3>,
    fov_deg: Option<f32>,
}

/// `camera`: a position, or a position with an orientation.
enum CameraFile {
    Position(V3),
    View(ViewFile),
}

/// By shape, not `untagged`: an array is a position, a table the view, whose own errors
/// (an unknown key, a missing `position`) then name the field.
impl<'de> Deserialize<'de> for CameraFile {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<CameraFile, D::Error> {
        struct Shape;
        impl<'de> serde::de::Visitor<'de> for Shape {
            type Value = CameraFile;

            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str("a position [x, y, z] or {position, look_at, up, fov_deg}")
            }

            fn visit_seq<A: serde::de::SeqAccess<'de>>(
                self,
                seq: A,
            ) -> Result<CameraFile, A::Error> {
                V3::deserialize(serde::de::value::SeqAccessDeserializer::new(seq))
                    .map(CameraFile::Position)
            }

            fn visit_map<A: serde::de::MapAccess<'de>>(
                self,
                map: A,
            ) -> Result<CameraFile, A::Error> {
                ViewFile::deserialize(serde::de::value::MapAccessDeserializer::new(map))
                    .map(CameraFile::View)
            }
        }
        d.deserialize_any(Shape)
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SceneFile {
    ambient_light: Option<V3>,
    camera: Option<CameraFile>,
    #[serde(default)]
    material: MaterialFile,
    #[serde(default)]
    directional_lights: Vec<DirectionalFile>,
    #[serde(default)]
    point_lights: Vec<PointFile>,
    #[serde(default)]
    spot_lights: Vec<SpotFile>,
    #[serde(default)]
    fragments: Vec<FragmentFile>,
    #[serde(default)]
    objects: Vec<ObjectFile>,
    background: Option<V3>,
}

/// Reads a scene file (`-` is JSON on standard input), parses and validates it.
pub fn read(path: &str) -> Result<Scene, SceneError> {
    let io_error = |e: std::io::Error| SceneError::Io {
        file: path.to_string(),
        source: std::sync::Arc::new(e),
    };
    let (text, format) = if path == "-" {
        (
            read_limited(std::io::stdin()).map_err(io_error)?,
            Format::Json,
        )
    } else {
        let file = std::fs::File::open(path).map_err(io_error)?;
        (
            read_limited(file).map_err(io_error)?,
            Format::from_path(Path::new(path)),
        )
    };
    parse(&text, format)
}

/// The largest scene file read: 16 MiB (a scene of a few thousand lights and objects is
/// well under 1 MiB; `/dev/zero` must not exhaust memory).
pub const MAX_SCENE_BYTES: u64 = 16 << 20;

/// Reads at most [`MAX_SCENE_BYTES`] of UTF-8 text, refusing anything longer (scene files,
/// and the conformance reports `phongkit conform merge` reads).
pub fn read_limited(reader: impl std::io::Read) -> std::io::Result<String> {
    let mut text = String::new();
    reader.take(MAX_SCENE_BYTES + 1).read_to_string(&mut text)?;
    if text.len() as u64 > MAX_SCENE_BYTES {
        return Err(std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!("longer than the limit of {MAX_SCENE_BYTES} bytes"),
        ));
    }
    Ok(text)
}

/// Parses and validates a scene from text.
///
/// ```
/// use phongkit::scene::file::{Format, parse};
///
/// let scene = parse(
///     r#"{"point_lights": [{"position": [4, 5, 0], "color": [0.8, 0.8, 0.5]}],
///         "fragments": [{"position": [1, 2, 0], "normal": [0, 1, 0],
///                        "material": {"diffuse": [0.1, 0.8, 0.3]}}]}"#,
///     Format::Json,
/// )
/// .unwrap();
/// assert_eq!(scene.fragments[0].material.ambient, scene.fragments[0].material.diffuse);
/// // Every error names its field, on one line.
/// let e = parse(r#"{"point_lights": [{"position": [0, 1, 0], "color": [-1, 0, 0]}]}"#, Format::Json);
/// assert!(e.unwrap_err().to_string().starts_with("point_lights[0].color"));
/// // TOML too, with the `toml` feature.
/// let toml = parse("[[point_lights]]\nposition = [0, 1, 0]\ncolor = [-1, 0, 0]", Format::Toml);
/// if cfg!(feature = "toml") {
///     assert!(toml.unwrap_err().to_string().starts_with("point_lights[0].color"));
/// } else {
///     assert!(toml.unwrap_err().to_string().contains("`toml` feature"));
/// }
/// ```
pub fn parse(text: &str, format: Format) -> Result<Scene, SceneError> {
    // A UTF-8 byte-order mark, which some editors write, is accepted in either format.
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let file: SceneFile = match format {
        Format::Json => parse_json(text)?,
        Format::Toml => parse_toml(text)?,
    };
    resolve(file)
}

/// The field path an error names, where it locates something: the root (".") or a
/// blank key (`{"": 1}`, `{" ": 1}`) does not, and the line and column are used instead.
fn field(path: &serde_path_to_error::Path) -> Option<String> {
    let at = path.to_string();
    (at != "." && !at.trim().is_empty()).then_some(at)
}

fn parse_json(text: &str) -> Result<SceneFile, SceneError> {
    let mut de = serde_json::Deserializer::from_str(text);
    let file = serde_path_to_error::deserialize(&mut de).map_err(|e| {
        let (at, message) = match field(e.path()) {
            Some(at) => (at, e.inner().to_string()),
            None => json_location(e.inner()),
        };
        SceneError::Syntax { at, message }
    })?;
    de.end().map_err(|e| {
        let (at, message) = json_location(&e);
        SceneError::Syntax { at, message }
    })?;
    Ok(file)
}

/// A JSON error's line and column, and its message without them (serde_json's message
/// ends with `at line L column C`, which the location then says; after a field path it
/// stays).
fn json_location(e: &serde_json::Error) -> (String, String) {
    let message = e.to_string();
    let suffix = format!(" at line {} column {}", e.line(), e.column());
    let message = message
        .strip_suffix(&suffix)
        .unwrap_or(&message)
        .to_string();
    (format!("line {}, column {}", e.line(), e.column()), message)
}

#[cfg(feature = "toml")]
fn line_column(text: &str, offset: usize) -> String {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let column = before.len() - before.rfind('\n').map_or(0, |i| i + 1) + 1;
    format!("line {line}, column {column}")
}

/// Without the `toml` feature a TOML scene is refused with the way to get it.
#[cfg(not(feature = "toml"))]
fn parse_toml(_text: &str) -> Result<SceneFile, SceneError> {
    Err(SceneError::Syntax {
        at: "toml".into(),
        message: "TOML scene files need phongkit's `toml` feature (JSON needs none)".into(),
    })
}

#[cfg(feature = "toml")]
fn parse_toml(text: &str) -> Result<SceneFile, SceneError> {
    let toml_error = |e: &toml::de::Error| {
        let at = e
            .span()
            .map_or_else(|| "toml".to_string(), |s| line_column(text, s.start));
        let mut message = e.message().replace('\n', " ");
        // toml says "duplicate key" and points at it: name it.
        if let (true, Some(span)) = (message.starts_with("duplicate key"), e.span())
            && let Some(key) = text.get(span).map(str::trim).filter(|k| !k.is_empty())
        {
            message = format!("{message} `{key}`");
        }
        (at, message)
    };
    let de = toml::Deserializer::parse(text).map_err(|e| {
        let (at, message) = toml_error(&e);
        SceneError::Syntax { at, message }
    })?;
    serde_path_to_error::deserialize(de).map_err(|e| {
        let (at, message) = toml_error(e.inner());
        SceneError::Syntax {
            at: field(e.path()).unwrap_or(at),
            message,
        }
    })
}

fn v3(a: V3) -> Vec3 {
    Vec3::from_array(a)
}

/// Merges a fragment's override into the scene's material, checking each given field at
/// the path where it was written.
fn merge(scene: &MaterialFile, own: &MaterialFile, path: &str) -> Result<Material, SceneError> {
    let pick = |name: &str, own: Option<V3>, scene: Option<V3>| -> (String, Option<Vec3>) {
        match own {
            Some(v) => (format!("{path}.{name}"), Some(v3(v))),
            None => (format!("material.{name}"), scene.map(v3)),
        }
    };
    let (diffuse_path, diffuse) = pick("diffuse", own.diffuse, scene.diffuse);
    let diffuse = diffuse.ok_or_else(|| SceneError::Invalid {
        path: format!("{path}.diffuse"),
        problem: "missing: give `diffuse` in the fragment's or the scene's material".into(),
    })?;
    check::color(&diffuse_path, diffuse)?;
    let (ambient_path, ambient) = pick("ambient", own.ambient, scene.ambient);
    let ambient = ambient.unwrap_or(diffuse);
    check::color(&ambient_path, ambient)?;
    let (specular_path, specular) = pick("specular", own.specular, scene.specular);
    let specular = specular.unwrap_or(Vec3::ZERO);
    check::color(&specular_path, specular)?;
    let (shininess_path, shininess) = match own.shininess {
        Some(s) => (format!("{path}.shininess"), s),
        None => (
            "material.shininess".to_string(),
            scene.shininess.unwrap_or(Material::DEFAULT_SHININESS),
        ),
    };
    check::shininess(&shininess_path, shininess)?;
    Ok(Material {
        ambient,
        diffuse,
        specular,
        shininess,
    })
}

const DEFAULT_ATTENUATION: V3 = [1.0, 0.0, 0.0];

/// Checks every field the scene-level material gives, whether or not a fragment or an
/// object uses it: a file is valid or not whatever command reads it.
fn check_scene_material(m: &MaterialFile) -> Result<(), SceneError> {
    for (name, value) in [
        ("ambient", m.ambient),
        ("diffuse", m.diffuse),
        ("specular", m.specular),
    ] {
        if let Some(v) = value {
            check::color(&format!("material.{name}"), v3(v))?;
        }
    }
    if let Some(s) = m.shininess {
        check::shininess("material.shininess", s)?;
    }
    Ok(())
}

fn resolve(file: SceneFile) -> Result<Scene, SceneError> {
    check_scene_material(&file.material)?;
    let directional = file
        .directional_lights
        .iter()
        .map(|l| DirectionalLight {
            direction: v3(l.direction),
            color: v3(l.color),
            specular: v3(l.specular.unwrap_or(l.color)),
        })
        .collect();
    let point = file
        .point_lights
        .iter()
        .map(|l| PointLight {
            position: v3(l.position),
            color: v3(l.color),
            specular: v3(l.specular.unwrap_or(l.color)),
            attenuation: v3(l.attenuation.unwrap_or(DEFAULT_ATTENUATION)),
        })
        .collect();
    let mut spot = Vec::with_capacity(file.spot_lights.len());
    for (i, l) in file.spot_lights.iter().enumerate() {
        check::cutoffs_deg(
            &format!("spot_lights[{i}]"),
            l.inner_cutoff_deg,
            l.outer_cutoff_deg,
        )?;
        let (cos_inner, cos_outer) =
            SpotLight::cutoff_cosines(l.inner_cutoff_deg.into(), l.outer_cutoff_deg.into());
        spot.push(SpotLight {
            position: v3(l.position),
            direction: v3(l.direction),
            color: v3(l.color),
            specular: v3(l.specular.unwrap_or(l.color)),
            attenuation: v3(l.attenuation.unwrap_or(DEFAULT_ATTENUATION)),
            cos_inner,
            cos_outer,
        });
    }
    let mut fragments = Vec::with_capacity(file.fragments.len());
    for (i, f) in file.fragments.iter().enumerate() {
        fragments.push(Fragment {
            position: v3(f.position),
            normal: v3(f.normal),
            material: merge(
                &file.material,
                &f.material,
                &format!("fragments[{i}].material"),
            )?,
        });
    }
    let mut objects = Vec::with_capacity(file.objects.len());
    for (i, o) in file.objects.iter().enumerate() {
        let path = format!("objects[{i}]");
        let shape = match (&o.sphere, &o.plane) {
            (Some(s), None) => Shape::Sphere {
                center: v3(s.center),
                radius: s.radius,
            },
            (None, Some(p)) => Shape::Plane {
                point: v3(p.point),
                normal: v3(p.normal),
            },
            _ => {
                return Err(SceneError::Invalid {
                    path,
                    problem: "give exactly one of `sphere` or `plane`".into(),
                });
            }
        };
        objects.push(Object {
            shape,
            material: merge(&file.material, &o.material, &format!("{path}.material"))?,
        });
    }
    let default_view = View::default();
    let view_given = matches!(file.camera, Some(CameraFile::View(_)));
    let (camera, view) = match file.camera {
        None => (Vec3::ZERO, default_view),
        Some(CameraFile::Position(p)) => (v3(p), default_view),
        Some(CameraFile::View(v)) => (
            v3(v.position),
            View {
                look_at: v.look_at.map_or(default_view.look_at, v3),
                up: v.up.map_or(default_view.up, v3),
                fov_deg: v.fov_deg.unwrap_or(default_view.fov_deg),
            },
        ),
    };
    // A view the file gives is checked by every command, not only by `render`.
    if view_given {
        check::view(camera, &view)?;
    }
    let background = v3(file.background.unwrap_or([0.0; 3]));
    check::color("background", background)?;
    let scene = Scene {
        lights: Lights {
            ambient_light: v3(file.ambient_light.unwrap_or([0.0; 3])),
            camera,
            directional,
            point,
            spot,
        },
        fragments,
        objects,
        view,
        background,
    };
    scene.validate()?;
    Ok(scene)
}
