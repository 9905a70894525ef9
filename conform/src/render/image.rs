//! Images: linear colours in [0, 1], their 8-bit quantisation, PNG output (atomic) and the
//! CPU-vs-GPU difference map.

use std::path::Path;

use glam::Vec3;

use super::RenderError;

/// A rendered image: one linear colour per pixel, row by row from the top.
#[derive(Clone, Debug, PartialEq)]
pub struct Image {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `width * height` colours, each channel in [0, 1].
    pub pixels: Vec<Vec3>,
}

/// The 8-bit value of a channel: round(255 c) of c clamped to [0, 1] (the Vulkan
/// float-to-unorm rule).
pub fn to_8bit(c: f32) -> u8 {
    (c.clamp(0.0, 1.0) * 255.0).round() as u8
}

impl Image {
    /// The image as RGBA8 bytes (alpha 255), the PNG's pixels.
    pub fn to_rgba8(&self) -> Vec<u8> {
        self.pixels
            .iter()
            .flat_map(|c| [to_8bit(c.x), to_8bit(c.y), to_8bit(c.z), 255])
            .collect()
    }

    /// The image as PNG bytes (8-bit RGBA).
    pub fn png(&self) -> Result<Vec<u8>, RenderError> {
        encode_png(self.width, self.height, &self.to_rgba8())
    }

    /// Writes the image as a PNG, atomically (the old file or the new one, never a torn
    /// one).
    pub fn write_png(&self, path: &Path) -> Result<(), RenderError> {
        write_png(path, self.width, self.height, &self.to_rgba8())
    }

    /// The image as PNG bytes.
    pub fn encode_png(&self) -> Result<Vec<u8>, RenderError> {
        encode_png(self.width, self.height, &self.to_rgba8())
    }

    /// Compares two images of the same size: in 8-bit steps (the largest channel
    /// difference of each pixel) and in their floats, and draws the float difference as a
    /// heat map. Precondition: both have the same size.
    pub fn diff(&self, other: &Image) -> Diff {
        let steps = steps(&self.to_rgba8(), &other.to_rgba8());
        let floats: Vec<f32> = self
            .pixels
            .iter()
            .zip(&other.pixels)
            .map(|(a, b)| (*a - *b).abs().max_element())
            .collect();
        let sum: u64 = steps.iter().map(|&s| u64::from(s)).sum();
        Diff {
            max_steps: steps.iter().copied().max().unwrap_or(0),
            mean_steps: sum as f64 / steps.len().max(1) as f64,
            differing_pixels: steps.iter().filter(|&&s| s > 0).count(),
            max_abs: floats.iter().copied().fold(0.0, f32::max),
            differing_floats: floats.iter().filter(|&&d| d != 0.0).count(),
            heat_map: Image {
                width: self.width,
                height: self.height,
                pixels: floats.iter().map(|&d| heat(d)).collect(),
            },
        }
    }
}

/// Each pixel's largest colour-channel difference, in 8-bit steps, of two RGBA8 images
/// (alpha ignored). Precondition: both have the same length.
pub fn steps(a: &[u8], b: &[u8]) -> Vec<u8> {
    a.chunks_exact(4)
        .zip(b.chunks_exact(4))
        .map(|(p, q)| (0..3).map(|i| p[i].abs_diff(q[i])).max().unwrap_or(0))
        .collect()
}

/// Writes RGBA8 pixels as a PNG, atomically.
pub fn write_png(path: &Path, width: u32, height: u32, rgba: &[u8]) -> Result<(), RenderError> {
    let bytes = encode_png(width, height, rgba)?;
    crate::atomic::write(path, &bytes)
        .map_err(|e| RenderError::Write(format!("writing {}: {e}", path.display())))
}

/// Encodes RGBA8 pixels as a PNG.
pub fn encode_png(width: u32, height: u32, rgba: &[u8]) -> Result<Vec<u8>, RenderError> {
    let mut bytes = Vec::new();
    let mut encoder = png::Encoder::new(&mut bytes, width, height);
    encoder.set_color(png::ColorType::Rgba);
    encoder.set_depth(png::BitDepth::Eight);
    let err = |e: png::EncodingError| RenderError::Png(format!("encoding the PNG: {e}"));
    let mut writer = encoder.write_header().map_err(err)?;
    writer.write_image_data(rgba).map_err(err)?;
    writer.finish().map_err(err)?;
    Ok(bytes)
}

/// Decodes an 8-bit RGBA PNG (as [`Image::png`] writes) into its size and pixels.
pub fn decode_png(bytes: &[u8]) -> Result<(u32, u32, Vec<u8>), RenderError> {
    let err = |e: png::DecodingError| RenderError::Png(format!("decoding the PNG: {e}"));
    let mut reader = png::Decoder::new(std::io::Cursor::new(bytes))
        .read_info()
        .map_err(err)?;
    let size = reader
        .output_buffer_size()
        .ok_or_else(|| RenderError::Png("decoding the PNG: image too large".into()))?;
    let mut rgba = vec![0; size];
    let info = reader.next_frame(&mut rgba).map_err(err)?;
    if info.color_type != png::ColorType::Rgba || info.bit_depth != png::BitDepth::Eight {
        return Err(RenderError::Png(format!(
            "decoding the PNG: expected 8-bit RGBA, got {:?} {:?}",
            info.color_type, info.bit_depth
        )));
    }
    rgba.truncate(info.buffer_size());
    Ok((info.width, info.height, rgba))
}

/// How two images differ: in 8-bit steps (what a PNG shows) and in their floats.
#[derive(Clone, Debug, PartialEq)]
pub struct Diff {
    /// The largest difference of any channel of any pixel, in 8-bit steps.
    pub max_steps: u8,
    /// The mean over pixels of each pixel's largest channel difference, in 8-bit steps.
    pub mean_steps: f64,
    /// How many pixels differ in 8 bits.
    pub differing_pixels: usize,
    /// The largest difference of any channel of any pixel, before quantisation.
    pub max_abs: f32,
    /// How many pixels differ at all before quantisation.
    pub differing_floats: usize,
    /// Each pixel's largest float channel difference d on a log scale: black where the
    /// floats are equal, then dark red (d = 1e-8) through red and yellow (an 8-bit step,
    /// 3.9e-3, is yellow) to white (d >= 1).
    pub heat_map: Image,
}

/// The heat-map colour of a float difference `d`.
fn heat(d: f32) -> Vec3 {
    if d == 0.0 {
        return Vec3::ZERO;
    }
    let t = ((d.log10() + 8.0) / 8.0).clamp(0.05, 1.0);
    // black -> red -> yellow -> white, a third of the scale each.
    Vec3::new(
        (3.0 * t).min(1.0),
        (3.0 * t - 1.0).clamp(0.0, 1.0),
        (3.0 * t - 2.0).clamp(0.0, 1.0),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn image(pixels: Vec<Vec3>) -> Image {
        Image {
            width: pixels.len() as u32,
            height: 1,
            pixels,
        }
    }

    #[test]
    fn quantisation_rounds_and_clamps() {
        assert_eq!(to_8bit(-1.0), 0);
        assert_eq!(to_8bit(0.5), 128);
        assert_eq!(to_8bit(2.0), 255);
        assert_eq!(to_8bit(1.0 / 255.0 * 0.49), 0);
    }

    #[test]
    fn diff_counts_steps_and_the_heat_map_is_black_where_equal() {
        let a = image(vec![Vec3::ZERO, Vec3::splat(0.5), Vec3::ONE]);
        let b = image(vec![
            Vec3::ZERO,
            Vec3::new(0.5, 0.5 + 2.0 / 255.0, 0.5),
            Vec3::ZERO,
        ]);
        let d = a.diff(&b);
        assert_eq!(d.max_steps, 255);
        assert_eq!(d.differing_pixels, 2);
        assert!((d.mean_steps - 257.0 / 3.0).abs() < 1e-9);
        assert_eq!((d.max_abs, d.differing_floats), (1.0, 2));
        assert_eq!(d.heat_map.pixels[0], Vec3::ZERO);
        assert_eq!(d.heat_map.pixels[2], Vec3::ONE);
        // Two 8-bit steps (7.8e-3): yellow, not yet white.
        let p = d.heat_map.pixels[1];
        assert!(p.x == 1.0 && p.y == 1.0 && p.z < 0.5, "{p}");
        // A float difference too small for 8 bits still shows.
        let tiny = image(vec![Vec3::splat(0.5 + 1e-7)]).diff(&image(vec![Vec3::splat(0.5)]));
        assert_eq!(tiny.max_steps, 0);
        assert!(tiny.heat_map.pixels[0].x > 0.0 && tiny.heat_map.pixels[0].y == 0.0);
    }

    #[test]
    fn png_round_trips() {
        let a = image(vec![Vec3::new(1.0, 0.0, 0.5), Vec3::splat(0.25)]);
        let (w, h, rgba) = decode_png(&a.png().unwrap()).unwrap();
        assert_eq!((w, h), (2, 1));
        assert_eq!(rgba, a.to_rgba8());
    }
}
