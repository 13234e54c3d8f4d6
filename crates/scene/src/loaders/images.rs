//! Images: environment panoramas and cube faces (Radiance HDR, OpenEXR,
//! sRGB PNG / JPEG) as linear float images, and RGBA8 textures for meshes.
//! Dimensions are read from the header and checked against
//! [`crate::limits`] before any pixel is decoded.

use std::io::Cursor;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use image::{DynamicImage, ImageDecoder, ImageFormat, ImageReader, Limits};
use rayon::prelude::*;

use super::{guard, one_line, read_file};
use crate::SceneError;
use crate::environment::{CUBE_FACE_NAMES, EnvironmentSource, HdrImage};
use crate::limits::{MAX_IMAGE_DIMENSION, MAX_IMAGE_PIXELS};
use crate::mesh::Texture;

/// Extensions a cube face may have, lower case.
const FACE_EXTENSIONS: [&str; 5] = ["png", "jpg", "jpeg", "hdr", "exr"];

/// Checks an image's size from its header: not empty, each side at most
/// [`MAX_IMAGE_DIMENSION`], at most `pixel_budget` pixels.
fn check_dimensions(
    path: &Path,
    width: u64,
    height: u64,
    pixel_budget: u64,
) -> Result<(), SceneError> {
    if width == 0 || height == 0 {
        return Err(SceneError::invalid(
            path,
            format!("the image is empty ({width}x{height})"),
        ));
    }
    let max = u64::from(MAX_IMAGE_DIMENSION);
    if width > max || height > max {
        return Err(SceneError::too_large(
            path,
            format!("the image is {width}x{height}, over the limit of {max} pixels a side"),
        ));
    }
    let pixels = width.saturating_mul(height);
    if pixels > pixel_budget {
        return Err(SceneError::too_large(
            path,
            format!(
                "the image is {width}x{height} = {pixels} pixels, over the limit of {pixel_budget}"
            ),
        ));
    }
    Ok(())
}

/// The most pixels `len` bytes of `format` can encode, far above what real
/// files reach: a header that claims more belongs to a truncated or forged
/// file, refused before a decoder spends seconds filling the missing rest.
/// Deflate (PNG) expands at most about 1032:1, and a 1-bit PNG holds 8
/// pixels a byte; a JPEG spends at least one bit on every 8x8 block even
/// when progressive; Radiance RLE repeats a byte at most 127 times.
fn most_pixels_in(format: ImageFormat, len: usize) -> u64 {
    let per_byte = match format {
        ImageFormat::Png => 8 * 1040,
        ImageFormat::Jpeg => 64 * 8,
        ImageFormat::Hdr => 4 * 127,
        _ => return u64::MAX,
    };
    (len as u64).saturating_mul(per_byte)
}

/// Radiance may be any non-negative finite number; anything else becomes 0.
fn clean(v: f32) -> f32 {
    if v.is_finite() && v > 0.0 { v } else { 0.0 }
}

/// The sRGB transfer function, decoded, for a value in [0, 1].
fn srgb_decode(c: f32) -> f32 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// Opens an encoded image held in memory, checks that it is one of `formats`
/// (`forced` skips the content sniffing) and its size, and decodes it.
fn decode_image(
    path: &Path,
    bytes: &[u8],
    formats: &[ImageFormat],
    forced: Option<ImageFormat>,
    pixel_budget: u64,
) -> Result<DynamicImage, SceneError> {
    let names: Vec<&str> = formats
        .iter()
        .map(|f| f.extensions_str().first().copied().unwrap_or("?"))
        .collect();
    let mut reader = ImageReader::new(Cursor::new(bytes));
    match forced {
        Some(f) => reader.set_format(f),
        None => {
            reader = reader
                .with_guessed_format()
                .map_err(|e| SceneError::io(path, e))?;
        }
    }
    let format = match reader.format() {
        Some(f) if formats.contains(&f) => f,
        _ => {
            return Err(SceneError::parse(
                path,
                format!("not a {} image", names.join(" or ")),
            ));
        }
    };
    // The decoded image has at most `pixel_budget` pixels of at most 16 bytes
    // (RGBA, 32-bit float); leave room for the decoders' own buffers.
    let mut limits = Limits::default();
    limits.max_alloc = Some(pixel_budget.saturating_mul(32).max(64 << 20));
    reader.limits(limits);
    guard(path, "image decoder", || {
        let bad = |e: image::ImageError| {
            SceneError::parse(path, one_line(format!("cannot decode the image: {e}")))
        };
        let decoder = reader.into_decoder().map_err(bad)?;
        let (w, h) = decoder.dimensions();
        check_dimensions(path, u64::from(w), u64::from(h), pixel_budget)?;
        let most = most_pixels_in(format, bytes.len());
        if u64::from(w) * u64::from(h) > most {
            return Err(SceneError::invalid(
                path,
                format!(
                    "the header claims {w}x{h} pixels, more than {} bytes can hold (truncated?)",
                    bytes.len()
                ),
            ));
        }
        DynamicImage::from_decoder(decoder).map_err(bad)
    })
}

/// A float RGB image from any decoded image, each sample through `f`.
/// 8-bit images (every JPEG, most PNGs) go through a 256-entry table of `f`,
/// straight from their bytes; others through 32-bit floats. Rows in parallel.
fn to_hdr_image(image: &DynamicImage, f: impl Fn(f32) -> f32 + Sync) -> HdrImage {
    let (width, height) = (image.width(), image.height());
    let mut pixels = vec![[0.0f32; 3]; width as usize * height as usize];
    let row = width as usize;
    let eight_bit = |bytes: &[u8], channels: usize, pixels: &mut [[f32; 3]]| {
        let table: [f32; 256] = std::array::from_fn(|v| clean(f(v as f32 / 255.0)));
        pixels
            .par_chunks_mut(row)
            .zip(bytes.par_chunks(row * channels))
            .for_each(|(out, src)| {
                for (p, s) in out.iter_mut().zip(src.chunks_exact(channels)) {
                    *p = if channels >= 3 {
                        [
                            table[s[0] as usize],
                            table[s[1] as usize],
                            table[s[2] as usize],
                        ]
                    } else {
                        [table[s[0] as usize]; 3]
                    };
                }
            });
    };
    match image {
        DynamicImage::ImageRgb8(i) => eight_bit(i.as_raw(), 3, &mut pixels),
        DynamicImage::ImageRgba8(i) => eight_bit(i.as_raw(), 4, &mut pixels),
        DynamicImage::ImageLuma8(i) => eight_bit(i.as_raw(), 1, &mut pixels),
        DynamicImage::ImageLumaA8(i) => eight_bit(i.as_raw(), 2, &mut pixels),
        DynamicImage::ImageRgb32F(i) => pixels
            .par_chunks_mut(row)
            .zip(i.as_raw().par_chunks(row * 3))
            .for_each(|(out, src)| {
                for (p, s) in out.iter_mut().zip(src.chunks_exact(3)) {
                    *p = [clean(f(s[0])), clean(f(s[1])), clean(f(s[2]))];
                }
            }),
        other => {
            let rgb = other.to_rgb32f();
            pixels
                .par_chunks_mut(row)
                .zip(rgb.as_raw().par_chunks(row * 3))
                .for_each(|(out, src)| {
                    for (p, s) in out.iter_mut().zip(src.chunks_exact(3)) {
                        *p = [clean(f(s[0])), clean(f(s[1])), clean(f(s[2]))];
                    }
                });
        }
    }
    HdrImage {
        width,
        height,
        pixels,
    }
}

/// A Radiance `.hdr` image as linear RGB.
pub(crate) fn decode_hdr(
    path: &Path,
    bytes: &[u8],
    pixel_budget: u64,
) -> Result<HdrImage, SceneError> {
    let image = decode_image(
        path,
        bytes,
        &[ImageFormat::Hdr],
        Some(ImageFormat::Hdr),
        pixel_budget,
    )?;
    Ok(to_hdr_image(&image, |v| v))
}

/// An sRGB-encoded PNG or JPEG image, decoded to linear RGB.
pub(crate) fn decode_ldr(
    path: &Path,
    bytes: &[u8],
    pixel_budget: u64,
) -> Result<HdrImage, SceneError> {
    let image = decode_image(
        path,
        bytes,
        &[ImageFormat::Png, ImageFormat::Jpeg],
        None,
        pixel_budget,
    )?;
    Ok(to_hdr_image(&image, srgb_decode))
}

/// A PNG or JPEG texture as RGBA8, colour channels left sRGB-encoded, of
/// at most `pixel_budget` (and [`MAX_IMAGE_PIXELS`]) pixels.
pub(crate) fn decode_texture(
    path: &Path,
    bytes: &[u8],
    pixel_budget: u64,
) -> Result<Texture, SceneError> {
    let image = decode_image(
        path,
        bytes,
        &[ImageFormat::Png, ImageFormat::Jpeg],
        None,
        pixel_budget.min(MAX_IMAGE_PIXELS),
    )?;
    let rgba = image.into_rgba8();
    let (width, height) = rgba.dimensions();
    Ok(Texture {
        width,
        height,
        rgba8: rgba.into_raw(),
    })
}

/// Names an EXR compression the `exr` crate cannot decode, if this is one.
fn undecodable_compression(c: exr::compression::Compression) -> Option<&'static str> {
    use exr::compression::Compression;
    match c {
        Compression::HTJ2K32 => Some("HTJ2K32"),
        Compression::HTJ2K256 => Some("HTJ2K256"),
        _ => None,
    }
}

/// The pixels of the first layer of an EXR file with R, G and B channels,
/// as linear RGB. Every layer's compression and data window are checked
/// from the header before any pixel is read.
pub(crate) fn decode_exr(
    path: &Path,
    bytes: &[u8],
    pixel_budget: u64,
) -> Result<HdrImage, SceneError> {
    use exr::prelude::*;

    guard(path, "OpenEXR decoder", || {
        let meta =
            exr::meta::MetaData::read_from_buffered(Cursor::new(bytes), false).map_err(|e| {
                SceneError::parse(path, one_line(format!("not a readable OpenEXR file: {e}")))
            })?;
        if meta.headers.is_empty() {
            return Err(SceneError::parse(path, "the OpenEXR file has no layers"));
        }
        for (i, header) in meta.headers.iter().enumerate() {
            if header.deep {
                return Err(SceneError::invalid(
                    path,
                    format!("layer {i} holds deep data, which is not supported"),
                ));
            }
            if let Some(name) = undecodable_compression(header.compression) {
                return Err(SceneError::invalid(
                    path,
                    format!(
                        "layer {i} uses {name} compression, which cannot be decoded here \
                         (save it with ZIP, PIZ or no compression)"
                    ),
                ));
            }
            let size = header.layer_size;
            check_dimensions(
                path,
                size.width() as u64,
                size.height() as u64,
                pixel_budget,
            )?;
        }

        struct Pixels {
            width: usize,
            data: Vec<[f32; 3]>,
        }
        let image = read()
            .no_deep_data()
            .largest_resolution_level()
            .rgb_channels(
                |size: Vec2<usize>, _| Pixels {
                    width: size.width(),
                    data: vec![[0.0; 3]; size.width() * size.height()],
                },
                |pixels: &mut Pixels, at: Vec2<usize>, (r, g, b): (f32, f32, f32)| {
                    if let Some(p) = pixels.data.get_mut(at.y() * pixels.width + at.x()) {
                        *p = [clean(r), clean(g), clean(b)];
                    }
                },
            )
            .first_valid_layer()
            .all_attributes()
            .from_buffered(Cursor::new(bytes))
            .map_err(|e| {
                SceneError::parse(path, one_line(format!("cannot read an RGB layer: {e}")))
            })?;
        let size = image.layer_data.size;
        let (width, height) = (
            u32::try_from(size.width()).unwrap_or(u32::MAX),
            u32::try_from(size.height()).unwrap_or(u32::MAX),
        );
        let data = image.layer_data.channel_data.pixels.data;
        if data.len() != size.width() * size.height() {
            return Err(SceneError::parse(
                path,
                "the layer's pixel count does not match its size",
            ));
        }
        Ok(HdrImage {
            width,
            height,
            pixels: data,
        })
    })
}

/// A folder of six cube faces named after [`CUBE_FACE_NAMES`], returned in
/// that layer order. Faces must be square and all of one size.
pub(crate) fn load_cube_folder(dir: &Path) -> Result<EnvironmentSource, SceneError> {
    let entries = std::fs::read_dir(dir).map_err(|e| SceneError::io(dir, e))?;
    let mut found: [Vec<PathBuf>; 6] = Default::default();
    for entry in entries {
        let entry = entry.map_err(|e| SceneError::io(dir, e))?;
        let path = entry.path();
        let (Some(stem), Some(ext)) = (
            path.file_stem().and_then(|s| s.to_str()),
            path.extension().and_then(|s| s.to_str()),
        ) else {
            continue;
        };
        let (stem, ext) = (stem.to_ascii_lowercase(), ext.to_ascii_lowercase());
        if !FACE_EXTENSIONS.contains(&ext.as_str()) {
            continue;
        }
        if let Some(i) = CUBE_FACE_NAMES.iter().position(|n| *n == stem) {
            found[i].push(path);
        }
    }

    let mut files = Vec::with_capacity(6);
    for (name, paths) in CUBE_FACE_NAMES.iter().zip(found.iter_mut()) {
        paths.sort();
        match paths.as_slice() {
            [one] => files.push(one.clone()),
            [] => {
                return Err(SceneError::invalid(
                    dir,
                    format!(
                        "no image for cube face '{name}' (expected {name}.png, .jpg, .jpeg, .hdr or .exr; \
                         faces: {})",
                        CUBE_FACE_NAMES.join(", ")
                    ),
                ));
            }
            several => {
                let names: Vec<String> = several
                    .iter()
                    .filter_map(|p| p.file_name().and_then(|n| n.to_str()).map(str::to_string))
                    .collect();
                return Err(SceneError::invalid(
                    dir,
                    format!(
                        "several images for cube face '{name}': {}",
                        names.join(", ")
                    ),
                ));
            }
        }
    }

    decode_cube_faces(dir, &files, &mut |file| read_file(file))
}

/// Decodes six cube faces, in the order of [`CUBE_FACE_NAMES`], reading each
/// file's bytes through `read` only when its turn comes (so that at most one
/// encoded face is held at a time). The format follows each file's extension.
pub(crate) fn decode_cube_faces(
    dir: &Path,
    files: &[PathBuf],
    read: &mut dyn FnMut(&Path) -> Result<Vec<u8>, SceneError>,
) -> Result<EnvironmentSource, SceneError> {
    if files.len() != CUBE_FACE_NAMES.len() {
        return Err(SceneError::invalid(dir, "expected six cube faces"));
    }
    // The six faces together get the budget of one panorama.
    let mut budget = MAX_IMAGE_PIXELS;
    let mut faces: Vec<HdrImage> = Vec::with_capacity(6);
    for (name, file) in CUBE_FACE_NAMES.iter().zip(files) {
        let bytes = read(file)?;
        let face = match super::extension(file).as_str() {
            "hdr" => decode_hdr(file, &bytes, budget)?,
            "exr" => decode_exr(file, &bytes, budget)?,
            _ => decode_ldr(file, &bytes, budget)?,
        };
        if face.width != face.height {
            return Err(SceneError::invalid(
                file,
                format!(
                    "cube face '{name}' is {}x{}, not square",
                    face.width, face.height
                ),
            ));
        }
        if let Some(first) = faces.first()
            && first.width != face.width
        {
            return Err(SceneError::invalid(
                file,
                format!(
                    "cube face '{name}' is {}x{} but face '{}' is {}x{}; all six must be the same size",
                    face.width, face.height, CUBE_FACE_NAMES[0], first.width, first.height
                ),
            ));
        }
        budget = budget.saturating_sub(u64::from(face.width) * u64::from(face.height));
        faces.push(face);
    }
    let faces: [HdrImage; 6] = faces
        .try_into()
        .map_err(|_| SceneError::invalid(dir, "expected six cube faces"))?;
    Ok(EnvironmentSource::CubeFaces(Arc::new(faces)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dimension_checks() {
        let p = Path::new("a.hdr");
        assert!(check_dimensions(p, 4, 2, 100).is_ok());
        assert!(check_dimensions(p, 0, 2, 100).is_err());
        assert!(check_dimensions(p, 100_000, 100_000, u64::MAX).is_err());
        assert!(check_dimensions(p, 20, 10, 100).is_err());
    }

    #[test]
    fn textures_are_held_to_the_budget_they_are_given() {
        let img = image::RgbaImage::from_pixel(8, 4, image::Rgba([1, 2, 3, 255]));
        let mut png = std::io::Cursor::new(Vec::new());
        img.write_to(&mut png, ImageFormat::Png).unwrap();
        let png = png.into_inner();
        let p = Path::new("t.png");
        let t = decode_texture(p, &png, 32).unwrap();
        assert_eq!((t.width, t.height, t.rgba8.len()), (8, 4, 128));
        let msg = decode_texture(p, &png, 31).unwrap_err().to_string();
        assert!(msg.contains("t.png") && msg.contains("limit"), "{msg}");
    }

    #[test]
    fn a_small_file_claiming_a_huge_image_is_refused_before_decoding() {
        let img = image::RgbImage::from_pixel(16, 16, image::Rgb([90, 60, 30]));
        let mut jpeg = std::io::Cursor::new(Vec::new());
        img.write_to(&mut jpeg, ImageFormat::Jpeg).unwrap();
        let mut jpeg = jpeg.into_inner();
        // Rewrite the frame header (SOF0: FF C0, length, precision, height,
        // width) to claim 4000 x 4000 pixels.
        let sof = jpeg.windows(2).position(|w| w == [0xff, 0xc0]).unwrap();
        jpeg[sof + 5..sof + 9].copy_from_slice(&[0x0f, 0xa0, 0x0f, 0xa0]);
        let p = Path::new("face.jpg");
        let msg = decode_texture(p, &jpeg, MAX_IMAGE_PIXELS)
            .unwrap_err()
            .to_string();
        assert!(
            msg.contains("4000x4000") && msg.contains("can hold"),
            "{msg}"
        );
        // Its true 16 x 16 pixels are well within what its bytes can hold.
        assert!(most_pixels_in(ImageFormat::Jpeg, jpeg.len()) >= 256);
    }

    #[test]
    fn srgb_decode_matches_the_texture_table() {
        for v in [0u8, 10, 128, 200, 255] {
            let a = srgb_decode(f32::from(v) / 255.0);
            let b = crate::mesh::srgb_to_linear(v);
            assert!((a - b).abs() < 1e-6, "{v}: {a} vs {b}");
        }
    }

    #[test]
    fn eight_bit_images_decode_through_the_table_as_through_floats() {
        let img = image::RgbImage::from_fn(256, 3, |x, y| {
            image::Rgb([x as u8, (x as u8).wrapping_mul(7), (x + y) as u8])
        });
        let fast = to_hdr_image(&DynamicImage::ImageRgb8(img.clone()), srgb_decode);
        let slow = DynamicImage::ImageRgb8(img).to_rgb32f();
        for (p, q) in fast.pixels.iter().zip(slow.pixels()) {
            for c in 0..3 {
                assert!((p[c] - srgb_decode(q.0[c])).abs() < 1e-7, "{p:?} vs {q:?}");
            }
        }
        let grey = image::GrayImage::from_fn(4, 2, |x, _| image::Luma([x as u8 * 60]));
        let g = to_hdr_image(&DynamicImage::ImageLuma8(grey), srgb_decode);
        assert_eq!(g.texel(3, 1).x, srgb_decode(180.0 / 255.0));
        assert_eq!(g.texel(3, 1).x, g.texel(3, 1).z);
    }

    #[test]
    fn clean_zeroes_what_is_not_radiance() {
        assert_eq!(clean(f32::NAN), 0.0);
        assert_eq!(clean(f32::INFINITY), 0.0);
        assert_eq!(clean(-1.0), 0.0);
        assert_eq!(clean(2.5), 2.5);
    }
}
