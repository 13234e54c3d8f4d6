//! Rendering a view for measurement against the reference, shared by
//! `compare` and `tune`: the linear image read back, and the pixels both the
//! rasteriser and the reference see geometry in, over which errors count.

use ssdo_render::{Gpu, Headless, Timing, View};
use ssdo_scene::Camera;

/// `view` of `camera` rendered with the frame's settings, as linear RGB,
/// one entry per pixel, row by row.
pub fn render_rgb(frame: &mut Headless, gpu: &Gpu, camera: &Camera, view: View) -> Vec<[f32; 3]> {
    frame.render(gpu, camera, view, Timing::Off);
    read_rgb(frame, gpu)
}

/// The last frame's view as linear RGB, one entry per pixel, row by row.
pub fn read_rgb(frame: &Headless, gpu: &Gpu) -> Vec<[f32; 3]> {
    frame
        .read_hdr(gpu)
        .iter()
        .map(|p| [p[0], p[1], p[2]])
        .collect()
}

/// Which pixels of `camera`'s frame hold geometry (no settings change it).
pub fn gpu_geometry(frame: &mut Headless, gpu: &Gpu, camera: &Camera) -> Vec<bool> {
    frame.render(gpu, camera, View::Depth, Timing::Off);
    let t = frame.renderer.targets();
    ssdo_render::readback::read_depth_region(gpu, &t.gbuffer.depth.texture, t.display)
        .iter()
        .map(|d| *d != ssdo_render::CLEAR_DEPTH)
        .collect()
}

/// The pixels with geometry in both images: the primary hits of the
/// rasteriser and the tracer can differ at a silhouette's edge.
pub fn mask(gpu_geometry: &[bool], reference_geometry: &[bool]) -> Vec<bool> {
    gpu_geometry
        .iter()
        .zip(reference_geometry)
        .map(|(a, b)| *a && *b)
        .collect()
}

/// Pixel-wise sum of two images.
pub fn add(a: &[[f32; 3]], b: &[[f32; 3]]) -> Vec<[f32; 3]> {
    a.iter()
        .zip(b)
        .map(|(x, y)| std::array::from_fn(|c| x[c] + y[c]))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_mask_is_geometry_in_both_and_images_add_per_pixel() {
        assert_eq!(
            mask(&[true, true, false, false], &[true, false, true, false]),
            [true, false, false, false]
        );
        assert_eq!(
            add(&[[1.0, 2.0, 3.0], [0.5; 3]], &[[0.25, 0.0, -1.0], [0.5; 3]]),
            [[1.25, 2.0, 2.0], [1.0; 3]]
        );
    }
}
