//! Pictures for people: labelled image grids (compare) with text drawn from
//! the Ubuntu font that egui ships.

use ab_glyph::{Font, FontRef, PxScale, ScaleFont};
use image::{Rgba, RgbaImage};

pub fn font() -> FontRef<'static> {
    FontRef::try_from_slice(epaint_default_fonts::UBUNTU_LIGHT).expect("the bundled font parses")
}

/// Draws `text` with its top-left at (x, y), `size` pixels tall.
pub fn draw_text(img: &mut RgbaImage, x: i32, y: i32, text: &str, size: f32, color: [u8; 3]) {
    let font = font();
    let scaled = font.as_scaled(PxScale::from(size));
    let mut pen = x as f32;
    let baseline = y as f32 + scaled.ascent();
    let mut previous = None;
    for ch in text.chars() {
        let id = scaled.glyph_id(ch);
        if let Some(p) = previous {
            pen += scaled.kern(p, id);
        }
        let glyph = id.with_scale_and_position(PxScale::from(size), ab_glyph::point(pen, baseline));
        pen += scaled.h_advance(id);
        previous = Some(id);
        if let Some(outline) = font.outline_glyph(glyph) {
            let b = outline.px_bounds();
            outline.draw(|gx, gy, coverage| {
                let (px, py) = (b.min.x as i32 + gx as i32, b.min.y as i32 + gy as i32);
                if px >= 0 && py >= 0 && (px as u32) < img.width() && (py as u32) < img.height() {
                    let dst = img.get_pixel_mut(px as u32, py as u32);
                    for (d, &c) in dst.0.iter_mut().zip(color.iter()).take(3) {
                        *d = (*d as f32 * (1.0 - coverage) + c as f32 * coverage) as u8;
                    }
                }
            });
        }
    }
}

/// A cell of a grid: an image and its caption.
pub struct Cell {
    pub image: RgbaImage,
    pub caption: String,
}

/// Lays cells out in rows under a title, each with its caption above it;
/// `None` leaves a cell empty.
pub fn grid(title: &str, rows: &[Vec<Option<Cell>>]) -> RgbaImage {
    let (cw, ch) = rows
        .iter()
        .flatten()
        .flatten()
        .map(|c| c.image.dimensions())
        .next()
        .unwrap_or((64, 64));
    let columns = rows.iter().map(|r| r.len()).max().unwrap_or(1) as u32;
    let (pad, caption_h, title_h) = (6u32, 22u32, 30u32);
    let width = columns * (cw + pad) + pad;
    let height = title_h + rows.len() as u32 * (ch + caption_h + pad) + pad;
    let mut img = RgbaImage::from_pixel(width, height, Rgba([24, 24, 28, 255]));
    draw_text(&mut img, pad as i32, 4, title, 22.0, [240, 240, 240]);
    for (r, row) in rows.iter().enumerate() {
        for (c, cell) in row.iter().enumerate() {
            let Some(cell) = cell else { continue };
            let x = pad + c as u32 * (cw + pad);
            let y = title_h + r as u32 * (ch + caption_h + pad);
            draw_text(
                &mut img,
                x as i32,
                y as i32 + 2,
                &cell.caption,
                16.0,
                [220, 220, 220],
            );
            image::imageops::overlay(&mut img, &cell.image, x as i64, (y + caption_h) as i64);
        }
    }
    img
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_is_drawn_where_asked() {
        let mut img = RgbaImage::from_pixel(120, 40, Rgba([0, 0, 0, 255]));
        draw_text(&mut img, 10, 5, "SSDO", 24.0, [255, 255, 255]);
        let lit = |x0: u32, x1: u32| {
            (x0..x1)
                .flat_map(|x| (0..40).map(move |y| (x, y)))
                .filter(|&(x, y)| img.get_pixel(x, y).0[0] > 128)
                .count()
        };
        assert!(lit(10, 80) > 50, "the word is drawn");
        assert_eq!(lit(0, 9), 0, "nothing left of the pen");
    }
}
