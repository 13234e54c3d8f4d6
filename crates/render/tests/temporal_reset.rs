//! The temporal history resets on a change of settings: the frame after a
//! radius change is that radius's own frame, not a blend of old and new;
//! while the settings stay, frames do blend.

use ssdo_render::{Gpu, Headless, Settings, Timing, View};

fn direct(
    frame: &mut Headless,
    gpu: &Gpu,
    scene: &ssdo_scene::Scene,
    s: &Settings,
) -> Vec<[f32; 4]> {
    frame.renderer.set_settings(gpu, s);
    frame.render(gpu, &scene.camera, View::Direct, Timing::Off);
    frame.read_hdr(gpu)
}

fn max_difference(a: &[[f32; 4]], b: &[[f32; 4]]) -> f32 {
    a.iter()
        .zip(b)
        .flat_map(|(x, y)| (0..3).map(move |c| (x[c] - y[c]).abs()))
        .fold(0.0, f32::max)
}

#[test]
fn a_radius_change_gives_the_new_result_not_a_blend() {
    let gpu = Gpu::headless().expect("an adapter");
    let scene = ssdo_scene::builtin::by_name("default").expect("the default scene");
    let (w, h) = (64, 48);
    let old = Settings {
        samples: 8,
        ..Settings::default()
    };
    let mut frame = Headless::new(&gpu, &scene, &old, w, h).unwrap();
    for f in 0..4 {
        direct(&mut frame, &gpu, &scene, &Settings { frame: f, ..old });
    }
    let new = Settings {
        radius: 0.3,
        frame: 4,
        ..old
    };
    let after_change = direct(&mut frame, &gpu, &scene, &new);
    let mut fresh = Headless::new(&gpu, &scene, &new, w, h).unwrap();
    let alone = direct(&mut fresh, &gpu, &scene, &new);
    assert_eq!(max_difference(&after_change, &alone), 0.0);

    // Without a change the next frame blends with the history: it differs
    // from that frame alone (so the equality above can fail).
    let next = Settings { frame: 5, ..new };
    let blended = direct(&mut frame, &gpu, &scene, &next);
    let mut fresh = Headless::new(&gpu, &scene, &next, w, h).unwrap();
    let next_alone = direct(&mut fresh, &gpu, &scene, &next);
    assert!(max_difference(&blended, &next_alone) > 1e-3);
}
