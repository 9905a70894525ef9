//! The CPU side of the renderer: mirrors `wgsl/render.wgsl` operation by operation
//! (`render_ray`, `render_hit_sphere`, `render_hit_plane`, `render_fragment_main`) and
//! shades each hit with the variant's reference mirror, so it shades the points the GPU
//! shades.

use glam::{Vec2, Vec3};

use super::{Camera, Image};
use phongkit::scene::{Fragment, Object, Scene, Shape};
use phongkit::variant::Variant;

/// Mirrors `RENDER_MISS`: no hit.
pub const MISS: f32 = 3.0e38;
/// Mirrors `RENDER_NEAR`: hits closer than this to the eye are ignored.
pub const NEAR: f32 = 1.0e-4;

/// Mirrors `render_ray`: the unit ray through the pixel centre `pixel` (y down).
pub fn ray(camera: &Camera, pixel: Vec2) -> Vec3 {
    let x = 2.0 * pixel.x / camera.width as f32 - 1.0;
    let y = 1.0 - 2.0 * pixel.y / camera.height as f32;
    let r = camera.forward + x * camera.right + y * camera.up;
    r / r.length()
}

/// Mirrors `render_hit_sphere`: distance along the unit ray `d` from `o`, or [`MISS`].
pub fn hit_sphere(o: Vec3, d: Vec3, center: Vec3, radius: f32) -> f32 {
    let oc = o - center;
    let b = oc.dot(d);
    let c = oc.dot(oc) - radius * radius;
    let disc = b * b - c;
    if disc < 0.0 {
        return MISS;
    }
    let s = disc.sqrt();
    let near = -b - s;
    if near > NEAR {
        return near;
    }
    let far = -b + s;
    if far > NEAR {
        return far;
    }
    MISS
}

/// Mirrors `render_hit_plane`: distance along the unit ray `d` from `o`, or [`MISS`].
pub fn hit_plane(o: Vec3, d: Vec3, point: Vec3, normal: Vec3) -> f32 {
    let denom = normal.dot(d);
    if denom == 0.0 {
        return MISS;
    }
    let t = (point - o).dot(normal) / denom;
    if t > NEAR { t } else { MISS }
}

/// The point the ray through `pixel` hits first, as a fragment to shade, or `None`.
/// Mirrors the object loop of `render_fragment_main`.
pub fn hit(camera: &Camera, objects: &[Object], pixel: Vec2) -> Option<Fragment> {
    let d = ray(camera, pixel);
    let mut best = MISS;
    let mut nearest = None;
    for object in objects {
        let t = match object.shape {
            Shape::Sphere { center, radius } => hit_sphere(camera.eye, d, center, radius),
            Shape::Plane { point, normal } => hit_plane(camera.eye, d, point, normal),
        };
        if t < best {
            best = t;
            nearest = Some(object);
        }
    }
    let object = nearest?;
    let position = camera.eye + best * d;
    let normal = match object.shape {
        Shape::Sphere { center, .. } => position - center,
        Shape::Plane { normal, .. } => normal,
    };
    Some(Fragment {
        position,
        normal,
        material: object.material,
    })
}

/// Renders the scene on the CPU: every pixel centre ray-cast and shaded by `variant`'s
/// f32 mirror, clamped. Rows run on every core.
pub fn render(scene: &Scene, camera: &Camera, variant: Variant) -> Image {
    let (width, height) = (camera.width as usize, camera.height as usize);
    let mut pixels = vec![Vec3::ZERO; width * height];
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let rows_per_chunk = height.div_ceil(threads).max(1);
    std::thread::scope(|s| {
        for (chunk, rows) in pixels.chunks_mut(rows_per_chunk * width).enumerate() {
            s.spawn(move || {
                for (i, out) in rows.iter_mut().enumerate() {
                    let x = i % width;
                    let y = chunk * rows_per_chunk + i / width;
                    let pixel = Vec2::new(x as f32 + 0.5, y as f32 + 0.5);
                    *out = match hit(camera, &scene.objects, pixel) {
                        Some(f) => variant
                            .shade_unclamped(&scene.lights, &f)
                            .clamp(Vec3::ZERO, Vec3::ONE),
                        None => scene.background,
                    };
                }
            });
        }
    });
    Image {
        width: camera.width,
        height: camera.height,
        pixels,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spheres_are_hit_from_outside_and_inside_and_missed_beside() {
        let o = Vec3::new(0.0, 0.0, 5.0);
        let d = Vec3::new(0.0, 0.0, -1.0);
        assert_eq!(hit_sphere(o, d, Vec3::ZERO, 1.0), 4.0);
        assert_eq!(hit_sphere(Vec3::ZERO, d, Vec3::ZERO, 1.0), 1.0);
        assert_eq!(hit_sphere(o, d, Vec3::new(3.0, 0.0, 0.0), 1.0), MISS);
        assert_eq!(hit_sphere(o, -d, Vec3::ZERO, 1.0), MISS, "behind the eye");
    }

    #[test]
    fn planes_are_hit_in_front_only() {
        let o = Vec3::new(0.0, 2.0, 0.0);
        let down = Vec3::new(0.0, -1.0, 0.0);
        assert_eq!(hit_plane(o, down, Vec3::ZERO, Vec3::Y), 2.0);
        assert_eq!(hit_plane(o, -down, Vec3::ZERO, Vec3::Y), MISS);
        assert_eq!(hit_plane(o, Vec3::X, Vec3::ZERO, Vec3::Y), MISS, "parallel");
    }
}
