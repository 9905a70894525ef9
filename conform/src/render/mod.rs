//! `phongkit render`: scenes of spheres and planes ray-cast per pixel, shaded by the
//! library on the GPU (`wgsl/render.wgsl` through a wgpu render pipeline, see
//! [`gpu`]) and by the reference on the CPU ([`raycast`], its mirror), and
//! the difference between the two ([`image::Diff`]).
//!
//! Both sides start from the same [`Camera`] basis, computed once on the host, so they
//! cast the same rays; they may still disagree where the GPU rounds differently (at a
//! sphere's silhouette a hit can become a miss), which is what the difference map shows.

pub mod gpu;
pub mod image;
pub mod raycast;

use glam::Vec3;

use crate::gpu::GpuError;
use phongkit::layout::GpuRenderParams;
use phongkit::scene::{Scene, SceneError};

pub use image::{Diff, Image};

/// The largest image side `phongkit render` accepts (wgpu's default
/// `max_texture_dimension_2d`; lavapipe allows as much).
pub const MAX_SIDE: u32 = 8192;

/// The most pixels `phongkit render` accepts: 4096 x 4096. A render peaks at about 64
/// bytes a pixel (the float image, the GPU texture and its read-back, the RGBA8 copy and
/// the PNG), so about 1.1 GiB at this bound.
pub const MAX_PIXELS: u64 = 4096 * 4096;

/// A render that could not be made.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    /// The scene cannot be rendered (names the field).
    #[error(transparent)]
    Scene(#[from] SceneError),
    /// The image size is out of range.
    #[error("image size: {0}")]
    Size(String),
    /// A GPU step failed.
    #[error(transparent)]
    Gpu(#[from] GpuError),
    /// A PNG could not be encoded or decoded.
    #[error("{0}")]
    Png(String),
    /// An image file could not be written (names the path).
    #[error("{0}")]
    Write(String),
}

/// The camera's ray basis for a `width` x `height` image: a ray through the pixel centre
/// (x, y) points along `forward + ndc_x * right + ndc_y * up`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// The camera position.
    pub eye: Vec3,
    /// Unit view direction.
    pub forward: Vec3,
    /// Unit right vector times tan(fov / 2) * width / height.
    pub right: Vec3,
    /// Unit up vector times tan(fov / 2).
    pub up: Vec3,
    /// Image width in pixels.
    pub width: u32,
    /// Image height in pixels.
    pub height: u32,
}

impl Camera {
    /// The camera of a scene for an image size. Fails when the scene is not renderable
    /// ([`Scene::validate_for_render`]) or a side is 0 or above [`MAX_SIDE`].
    pub fn new(scene: &Scene, width: u32, height: u32) -> Result<Camera, RenderError> {
        check_size(width, height)?;
        scene.validate_for_render().map_err(RenderError::Scene)?;
        let eye = scene.lights.camera;
        let view = &scene.view;
        let forward = (view.look_at - eye).normalize();
        let right = forward.cross(view.up).normalize();
        let up = right.cross(forward);
        let h = (view.fov_deg.to_radians() / 2.0).tan();
        let aspect = width as f32 / height as f32;
        Ok(Camera {
            eye,
            forward,
            right: right * (h * aspect),
            up: up * h,
            width,
            height,
        })
    }

    /// The render stage's uniform (`RenderParams`) for this camera.
    pub fn params(&self, scene: &Scene) -> GpuRenderParams {
        GpuRenderParams {
            eye: self.eye.to_array(),
            object_count: scene.objects.len() as u32,
            forward: self.forward.to_array(),
            width: self.width as f32,
            right: self.right.to_array(),
            height: self.height as f32,
            up: self.up.to_array(),
            background: scene.background.to_array(),
            ..GpuRenderParams::default()
        }
    }
}

fn check_size(width: u32, height: u32) -> Result<(), RenderError> {
    if width == 0 || height == 0 || width > MAX_SIDE || height > MAX_SIDE {
        return Err(RenderError::Size(format!(
            "each side must lie in 1..={MAX_SIDE}, got {width}x{height}"
        )));
    }
    if u64::from(width) * u64::from(height) > MAX_PIXELS {
        return Err(RenderError::Size(format!(
            "at most {MAX_PIXELS} pixels (4096x4096; about 64 bytes each while rendering), got {width}x{height}"
        )));
    }
    Ok(())
}

/// Parses `WxH` (e.g. `640x480`).
pub fn parse_size(text: &str) -> Result<(u32, u32), RenderError> {
    let bad = || {
        RenderError::Size(format!(
            "expected WIDTHxHEIGHT such as 640x480, got `{text}`"
        ))
    };
    let (w, h) = text.split_once(['x', 'X']).ok_or_else(bad)?;
    let w: u32 = w.trim().parse().map_err(|_| bad())?;
    let h: u32 = h.trim().parse().map_err(|_| bad())?;
    check_size(w, h)?;
    Ok((w, h))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_parse_and_bad_ones_say_what_is_wrong_without_a_flag() {
        assert_eq!(parse_size("640x480").unwrap(), (640, 480));
        for bad in ["640", "0x10", "10x0", "axb", "9000x10", "-1x5"] {
            let e = parse_size(bad).unwrap_err().to_string();
            // The library names no flag: `phongkit render` adds `--size`.
            assert!(
                e.starts_with("image size:") && !e.contains("--"),
                "{bad}: {e}"
            );
        }
    }
}
