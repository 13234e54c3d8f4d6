//! The panoramas `scripts/fetch-assets.sh` downloads, where it has run
//! (each test is skipped with a message where its file is missing): the
//! clear sky gives up its sun to `sun = auto`, Muir Wood, whose sunlight
//! is spread over a wide patch of sky, keeps all of its light.

use std::path::PathBuf;
use std::sync::Arc;

use ssdo_scene::Vec3;
use ssdo_scene::environment::sun::{texel_direction, texel_solid_angle};
use ssdo_scene::environment::{Environment, EnvironmentSource, HdrImage};
use ssdo_scene::loaders::load_environment;

/// The fetched panorama `name` as an environment and its image, or `None`
/// (with a message) where it has not been fetched.
fn fetched(name: &str) -> Option<(Environment, Arc<HdrImage>)> {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../assets/downloaded")
        .join(name);
    if !path.exists() {
        eprintln!(
            "skipped: {} is missing (run scripts/fetch-assets.sh)",
            path.display()
        );
        return None;
    }
    let source = load_environment(&path).unwrap();
    let EnvironmentSource::Equirect(img) = &source else {
        panic!("{name} is a panorama")
    };
    let img = img.clone();
    let env = Environment {
        source,
        sky: None,
        intensity: 1.0,
        description: name.into(),
    };
    Some((env, img))
}

fn luminance(c: Vec3) -> f32 {
    c.dot(Vec3::new(0.2126, 0.7152, 0.0722))
}

/// The brightest texel's direction, the panorama's power ∫ L dω and the
/// power within `radius_deg` of that direction (luminance), by a plain
/// scan of the texels.
fn peak_and_power(img: &HdrImage, radius_deg: f32) -> (Vec3, f32, f32) {
    let (w, h) = (img.width, img.height);
    let texels = || (0..h).flat_map(move |y| (0..w).map(move |x| (x, y)));
    let (px, py) = texels()
        .max_by(|a, b| luminance(img.texel(a.0, a.1)).total_cmp(&luminance(img.texel(b.0, b.1))))
        .unwrap();
    let peak = texel_direction(w, h, px, py);
    let cos_radius = radius_deg.to_radians().cos();
    let (mut total, mut near) = (0.0, 0.0);
    for (x, y) in texels() {
        let p = luminance(img.texel(x, y)) * texel_solid_angle(w, h, y);
        total += p;
        if texel_direction(w, h, x, y).dot(peak) >= cos_radius {
            near += p;
        }
    }
    (peak, total, near)
}

#[test]
fn the_clear_sky_gives_up_its_sun() {
    let Some((env, img)) = fetched("clear-sky.exr") else {
        return;
    };
    let (peak, total, near) = peak_and_power(&img, 8.0);
    let split = env.split_sun().expect("the clear sky has a sun");
    let towards = -split.light.direction;
    let off_deg = towards.dot(peak).clamp(-1.0, 1.0).acos().to_degrees();
    let sun = split.light.intensity * luminance(split.light.color);
    eprintln!(
        "peak {:.1} deg up; the sun {:.1} deg up, {off_deg:.2} deg from the peak, {:.3} of the \
         power (within 8 deg of the peak: {:.3}), {:.2} deg across",
        peak.y.asin().to_degrees(),
        towards.y.asin().to_degrees(),
        sun / total,
        near / total,
        split.light.angle_deg
    );
    assert!(
        off_deg < 1.0,
        "the sun lies {off_deg} deg from the brightest texel"
    );
    assert!(
        sun > 0.5 * total,
        "the sun carries {} of the power",
        sun / total
    );
    assert!(
        sun <= near * 1.001,
        "the sun {sun} takes more than lies near its peak, {near}"
    );
    assert!(split.light.angle_deg > 0.0 && split.light.angle_deg < 16.0);
}

#[test]
fn muir_wood_keeps_its_light() {
    let Some((env, img)) = fetched("muir-wood.exr") else {
        return;
    };
    let (_, total, near) = peak_and_power(&img, 8.0);
    eprintln!(
        "Muir Wood: {:.3} of the power within 8 deg of its brightest texel",
        near / total
    );
    assert!(
        env.split_sun().is_none(),
        "Muir Wood has no compact sun to take out"
    );
}
