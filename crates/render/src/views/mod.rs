//! What the occluder search sees beyond the displayed frame: the guard band
//! (docs/design.md section 9.3). The geometry and lighting passes render a
//! frame larger than the displayed one by `guard_band` of its width and
//! height beyond each edge, through the camera's projection widened so that
//! the displayed frame is the central part at the same pixel density; every
//! later pass shades the displayed part alone (a viewport), and the search
//! reads the whole, so an occluder just off screen still occludes and sends
//! light. The extra views, cameras placed around the main camera's focus
//! whose low-resolution G-buffers the search consults too, are
//! [`cameras`] (where they stand), [`extra`] (their targets and what the
//! search binds) and [`geometry`] (the `geometry-views` pass).

pub mod cameras;
pub mod extra;
pub(crate) mod geometry;

use glam::Mat4;

/// A rectangle of pixels of the rendered frame: the part that is displayed
/// (or, at half resolution, the texels that stand for it).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct DisplayRect {
    /// Its top-left pixel.
    pub x: u32,
    pub y: u32,
    pub width: u32,
    pub height: u32,
}

impl DisplayRect {
    /// The whole of a `width` x `height` image.
    pub fn whole(width: u32, height: u32) -> DisplayRect {
        DisplayRect {
            x: 0,
            y: 0,
            width,
            height,
        }
    }

    /// The texels of a half-resolution image (texel t stands for pixel 2t)
    /// whose pixels lie in this rectangle; `x` and `y` must be even.
    pub fn half(&self) -> DisplayRect {
        DisplayRect {
            x: self.x / 2,
            y: self.y / 2,
            width: self.width.div_ceil(2),
            height: self.height.div_ceil(2),
        }
    }

    /// Its first and last pixel (inclusive), as the shaders take them.
    pub fn min_max(&self) -> ([i32; 2], [i32; 2]) {
        (
            [self.x as i32, self.y as i32],
            [
                (self.x + self.width) as i32 - 1,
                (self.y + self.height) as i32 - 1,
            ],
        )
    }

    /// Whether it lies inside a `width` x `height` image and is not empty.
    pub fn fits(&self, width: u32, height: u32) -> bool {
        self.width > 0
            && self.height > 0
            && self.x.checked_add(self.width).is_some_and(|r| r <= width)
            && self.y.checked_add(self.height).is_some_and(|b| b <= height)
    }

    /// Pixel `(x, y)` of this rectangle as an index into the row-major
    /// image of width `image_width` it lies in.
    pub fn index_in(&self, image_width: u32, x: u32, y: u32) -> usize {
        ((self.y + y) as usize) * image_width as usize + (self.x + x) as usize
    }

    /// The part of a row-major image of width `image_width` it covers, row
    /// by row.
    pub fn crop<T: Copy>(&self, image: &[T], image_width: u32) -> Vec<T> {
        (0..self.height)
            .flat_map(|y| (0..self.width).map(move |x| (x, y)))
            .map(|(x, y)| image[self.index_in(image_width, x, y)])
            .collect()
    }
}

/// The guard band's pixels beyond each edge of a frame `length` pixels
/// long: `guard_band` of it, rounded up to a multiple of 8 so that the
/// displayed pixels keep their interleaved sample sets (a 4 x 4 pattern),
/// at full resolution and at half.
pub fn band_pixels(length: u32, guard_band: f32) -> u32 {
    let band = (guard_band.max(0.0) * length as f32 / 8.0).ceil();
    (band as u32).saturating_mul(8)
}

/// The rendered frame: its size and the displayed part inside it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FrameExtent {
    /// Width and height of the rendered frame (the G-buffer), pixels.
    pub width: u32,
    pub height: u32,
    /// The displayed frame inside it.
    pub display: DisplayRect,
}

impl FrameExtent {
    /// A `width` x `height` displayed frame with a guard band of
    /// `guard_band` of each side beyond each edge ([`band_pixels`]).
    pub fn new(width: u32, height: u32, guard_band: f32) -> FrameExtent {
        let (bx, by) = (
            band_pixels(width, guard_band),
            band_pixels(height, guard_band),
        );
        FrameExtent {
            width: width.saturating_add(bx.saturating_mul(2)),
            height: height.saturating_add(by.saturating_mul(2)),
            display: DisplayRect {
                x: bx,
                y: by,
                width,
                height,
            },
        }
    }

    /// The frame without a band: `display` is all of it.
    pub fn whole(width: u32, height: u32) -> FrameExtent {
        FrameExtent {
            width,
            height,
            display: DisplayRect::whole(width, height),
        }
    }

    /// The frame with its band narrowed (by multiples of 8 pixels) so that
    /// neither side exceeds `max` pixels; the display is kept.
    pub fn within(self, max: u32) -> FrameExtent {
        let d = self.display;
        let fit = |band: u32, length: u32| band.min(max.saturating_sub(length) / 16 * 8);
        let (bx, by) = (fit(d.x, d.width), fit(d.y, d.height));
        FrameExtent {
            width: d.width + 2 * bx,
            height: d.height + 2 * by,
            display: DisplayRect { x: bx, y: by, ..d },
        }
    }

    pub fn has_band(&self) -> bool {
        (self.width, self.height) != (self.display.width, self.display.height)
    }

    /// The projection of the rendered frame from the displayed frame's
    /// `clip_from_view`: the same rays through the displayed pixels, so the
    /// displayed frame is a crop of a wider frustum at the same pixel
    /// density. Displayed NDC x maps to rendered NDC sx·x + tx (y likewise,
    /// its pixel rows running downwards), which is this matrix applied to
    /// clip space (clip w unchanged).
    pub fn widen(&self, clip_from_view: Mat4) -> Mat4 {
        let d = &self.display;
        let (w, h) = (self.width as f32, self.height as f32);
        let sx = d.width as f32 / w;
        let sy = d.height as f32 / h;
        let tx = (2.0 * d.x as f32 + d.width as f32) / w - 1.0;
        let ty = 1.0 - (2.0 * d.y as f32 + d.height as f32) / h;
        let crop = Mat4::from_cols(
            glam::Vec4::new(sx, 0.0, 0.0, 0.0),
            glam::Vec4::new(0.0, sy, 0.0, 0.0),
            glam::Vec4::new(0.0, 0.0, 1.0, 0.0),
            glam::Vec4::new(tx, ty, 0.0, 1.0),
        );
        crop * clip_from_view
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::{Vec3, Vec4};

    #[test]
    fn the_band_is_a_multiple_of_eight_pixels_or_none() {
        assert_eq!(band_pixels(1280, 0.0), 0);
        assert_eq!(band_pixels(1280, 0.1), 128);
        assert_eq!(band_pixels(720, 0.1), 72);
        assert_eq!(band_pixels(100, 0.1), 16);
        assert_eq!(band_pixels(1, 0.01), 8);
        let e = FrameExtent::new(64, 48, 0.1);
        assert_eq!((e.width, e.height), (64 + 16, 48 + 16));
        assert_eq!(
            e.display,
            DisplayRect {
                x: 8,
                y: 8,
                width: 64,
                height: 48
            }
        );
        assert!(e.has_band() && !FrameExtent::new(64, 48, 0.0).has_band());
        // Narrowed to the adapter's largest texture, by whole 8-pixel steps.
        let n = FrameExtent::new(1000, 100, 0.5).within(1100);
        assert_eq!(
            (n.width, n.height, n.display.x, n.display.y),
            (1096, 212, 48, 56)
        );
        assert_eq!(FrameExtent::new(64, 48, 0.1).within(8192), e);
    }

    /// The pixel a view-space point lands on through a projection, in a
    /// `w` x `h` image.
    fn pixel(clip_from_view: Mat4, p: Vec3, w: f32, h: f32) -> (f32, f32) {
        let c = clip_from_view * p.extend(1.0);
        let ndc = c.truncate().truncate() / c.w;
        ((ndc.x * 0.5 + 0.5) * w, (0.5 - ndc.y * 0.5) * h)
    }

    #[test]
    fn the_widened_projection_puts_the_displayed_frame_at_its_offset() {
        let camera = ssdo_scene::Camera::default();
        let proj = camera.projection(64.0 / 48.0);
        for e in [
            FrameExtent::new(64, 48, 0.25),
            // an off-centre crop
            FrameExtent {
                width: 100,
                height: 70,
                display: DisplayRect {
                    x: 8,
                    y: 16,
                    width: 64,
                    height: 48,
                },
            },
        ] {
            let wide = e.widen(proj);
            for p in [
                Vec3::new(0.3, -0.2, -2.0),
                Vec3::new(-1.5, 1.1, -4.0),
                Vec3::new(4.0, 0.5, -1.0),
            ] {
                let (dx, dy) = pixel(proj, p, 64.0, 48.0);
                let (rx, ry) = pixel(wide, p, e.width as f32, e.height as f32);
                assert!(
                    (rx - dx - e.display.x as f32).abs() < 1e-3
                        && (ry - dy - e.display.y as f32).abs() < 1e-3,
                    "{p}: displayed ({dx}, {dy}), rendered ({rx}, {ry})"
                );
            }
            // Depth is untouched: the passes rebuild z the same way.
            assert_eq!(wide.row(2), proj.row(2));
            assert_eq!(wide.row(3), proj.row(3));
            assert_eq!(wide * Vec4::W, proj * Vec4::W);
        }
    }

    #[test]
    fn half_rectangles_cover_the_texels_of_their_pixels() {
        let r = DisplayRect {
            x: 8,
            y: 16,
            width: 5,
            height: 4,
        };
        assert_eq!(
            r.half(),
            DisplayRect {
                x: 4,
                y: 8,
                width: 3,
                height: 2
            }
        );
        assert_eq!(r.min_max(), ([8, 16], [12, 19]));
        assert!(r.fits(13, 20) && !r.fits(12, 20));
        let image: Vec<u32> = (0..14 * 21).collect();
        let c = r.crop(&image, 14);
        assert_eq!(c.len(), 20);
        assert_eq!((c[0], c[19]), (16 * 14 + 8, 19 * 14 + 12));
    }
}
