//! The panel's "Lights and shadows" section: every point and directional
//! light of the scene edited in place (a directional light's direction as
//! the elevation and azimuth of the direction towards it, the sky's
//! convention, docs/design.md section 9.1), as [`LightEdit`]s that
//! [`apply`] checks and hands to the scene, which marks its lights dirty:
//! the renderer then redraws the shadow maps once, on the next frame.

use egui::{RichText, SliderClamping, Ui};
use glam::Vec3;
use ssdo_scene::{DirectionalLight, PointLight};

use super::scene_state::SceneState;

/// One light's new state, from the panel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LightEdit {
    Point(usize, PointLight),
    Directional(usize, DirectionalLight),
}

/// The unit direction towards a light at `elevation_deg` above the horizon
/// and compass `azimuth_deg` (0 towards −Z, 90 towards +X): the sky's sun
/// convention.
pub fn toward_light(elevation_deg: f32, azimuth_deg: f32) -> Vec3 {
    let (e, a) = (elevation_deg.to_radians(), azimuth_deg.to_radians());
    Vec3::new(e.cos() * a.sin(), e.sin(), -e.cos() * a.cos())
}

/// Elevation and azimuth (degrees, azimuth in [0, 360)) of the direction
/// towards a light that travels along `travel`.
pub fn elevation_azimuth(travel: Vec3) -> (f32, f32) {
    let to = -travel.normalize_or_zero();
    let elevation = to.y.clamp(-1.0, 1.0).asin().to_degrees();
    let azimuth = to.x.atan2(-to.z).to_degrees().rem_euclid(360.0);
    (elevation, azimuth)
}

/// Checks `edit` and puts it into the scene, whose lights then go to the
/// GPU (and the shadow maps are redrawn) before the next frame. A bad
/// value (a negative intensity, radius or angle, an angle over 90°, a light
/// that does not exist) changes nothing and is named.
pub fn apply(scene: &mut SceneState, edit: LightEdit) -> Result<(), String> {
    match edit {
        LightEdit::Point(i, l) => {
            if !(l.intensity >= 0.0 && l.radius >= 0.0 && l.position.is_finite()) {
                return Err(format!(
                    "point light {}: intensity and radius must be at least 0",
                    i + 1
                ));
            }
            let slot = scene
                .scene
                .lights
                .get_mut(i)
                .ok_or_else(|| format!("there is no point light {}", i + 1))?;
            if *slot != l {
                *slot = l;
                scene.lights_dirty = true;
            }
        }
        LightEdit::Directional(i, l) => {
            if !(l.intensity >= 0.0 && (0.0..=90.0).contains(&l.angle_deg)) {
                return Err(format!(
                    "directional light {}: intensity must be at least 0, the angle in [0, 90]",
                    i + 1
                ));
            }
            if l.direction.length_squared() < 1e-12 || !l.direction.is_finite() {
                return Err(format!("directional light {}: zero direction", i + 1));
            }
            let l = DirectionalLight {
                direction: l.direction.normalize(),
                ..l
            };
            let slot = scene
                .scene
                .directional_lights
                .get_mut(i)
                .ok_or_else(|| format!("there is no directional light {}", i + 1))?;
            if *slot != l {
                *slot = l;
                scene.lights_dirty = true;
            }
        }
    }
    Ok(())
}

fn number(ui: &mut Ui, value: &mut f32, range: std::ops::RangeInclusive<f32>, text: &str) -> bool {
    ui.add(
        egui::Slider::new(value, range)
            .clamping(SliderClamping::Edits)
            .text(text),
    )
    .changed()
}

/// The controls of every light in `points` and `directionals`; returns the
/// edits made this frame.
pub fn lights_section(
    ui: &mut Ui,
    points: &[PointLight],
    directionals: &[DirectionalLight],
    scene_size: f32,
) -> Vec<LightEdit> {
    let mut edits = Vec::new();
    if points.is_empty() && directionals.is_empty() {
        ui.label("the scene has no point or directional light");
    }
    let reach = scene_size.max(1e-3);
    for (i, light) in points.iter().enumerate() {
        let mut l = *light;
        let mut changed = false;
        ui.label(RichText::new(format!("point light {}", i + 1)).strong());
        ui.horizontal(|ui| {
            for (c, name) in [&mut l.position.x, &mut l.position.y, &mut l.position.z]
                .into_iter()
                .zip(["x", "y", "z"])
            {
                changed |= ui
                    .add(
                        egui::DragValue::new(c)
                            .speed(reach * 0.005)
                            .prefix(format!("{name} ")),
                    )
                    .changed();
            }
        });
        changed |= light_colour(ui, &mut l.color, &mut l.intensity, &mut l.shadows);
        changed |= number(ui, &mut l.radius, 0.0..=0.1 * reach, "radius (penumbra)");
        if changed {
            edits.push(LightEdit::Point(i, l));
        }
    }
    for (i, light) in directionals.iter().enumerate() {
        let mut l = *light;
        let (mut elevation, mut azimuth) = elevation_azimuth(l.direction);
        ui.label(RichText::new(format!("directional light {}", i + 1)).strong());
        let mut turned = number(ui, &mut elevation, -90.0..=90.0, "elevation (deg)");
        turned |= number(ui, &mut azimuth, 0.0..=360.0, "azimuth (deg)");
        if turned {
            l.direction = -toward_light(elevation, azimuth);
        }
        let mut changed = turned;
        changed |= light_colour(ui, &mut l.color, &mut l.intensity, &mut l.shadows);
        changed |= number(ui, &mut l.angle_deg, 0.0..=20.0, "angle (deg, penumbra)");
        if changed {
            edits.push(LightEdit::Directional(i, l));
        }
    }
    edits
}

/// Colour, intensity and the light's own shadows switch.
fn light_colour(ui: &mut Ui, color: &mut Vec3, intensity: &mut f32, shadows: &mut bool) -> bool {
    let mut rgb = color.to_array();
    let mut changed = false;
    ui.horizontal(|ui| {
        changed |= ui.color_edit_button_rgb(&mut rgb).changed();
        changed |= ui.checkbox(shadows, "shadows").changed();
    });
    *color = Vec3::from(rgb);
    changed |= number(ui, intensity, 0.0..=50.0, "intensity");
    changed
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::view::save::{EnvChoice, SceneSource};
    use ssdo_scene::{Camera, Environment, Scene};

    fn scene_state() -> SceneState {
        let scene = Scene {
            name: "lights".into(),
            camera: Camera {
                position: Vec3::new(0.0, 1.0, 3.0),
                look_at: Vec3::ZERO,
                up: Vec3::Y,
                fov_y_deg: 45.0,
                near: 0.05,
            },
            environment: Environment::uniform(Vec3::ONE),
            lights: vec![PointLight::new(Vec3::new(0.0, 2.0, 0.0), Vec3::ONE, 4.0)],
            directional_lights: vec![DirectionalLight::new(-Vec3::Y, Vec3::ONE, 2.0)],
            objects: vec![],
            parameters: vec![],
        };
        SceneState::new(
            scene,
            SceneSource::Builtin("lights".into()),
            EnvChoice::Uniform(Vec3::ONE),
        )
    }

    #[test]
    fn elevation_and_azimuth_follow_the_skys_convention_and_invert() {
        // Azimuth 90 is towards +X; elevation 90 straight up.
        assert!((toward_light(0.0, 90.0) - Vec3::X).length() < 1e-6);
        assert!((toward_light(0.0, 0.0) + Vec3::Z).length() < 1e-6);
        assert!((toward_light(90.0, 0.0) - Vec3::Y).length() < 1e-6);
        for (e, a) in [(30.0, 120.0), (-10.0, 300.0), (75.0, 5.0)] {
            let (e2, a2) = elevation_azimuth(-toward_light(e, a));
            assert!(
                (e2 - e).abs() < 1e-3 && (a2 - a).abs() < 1e-3,
                "{e} {a}: {e2} {a2}"
            );
        }
    }

    #[test]
    fn an_edit_changes_the_light_and_marks_the_lights_for_upload() {
        let mut s = scene_state();
        // The same light again: nothing to upload, the maps stay cached.
        let same = LightEdit::Point(0, s.scene.lights[0]);
        apply(&mut s, same).unwrap();
        assert!(!s.lights_dirty);
        let mut sun = s.scene.directional_lights[0];
        sun.direction = -toward_light(40.0, 90.0) * 3.0;
        sun.angle_deg = 4.0;
        apply(&mut s, LightEdit::Directional(0, sun)).unwrap();
        assert!(s.lights_dirty);
        let got = s.scene.directional_lights[0];
        assert!((got.direction + toward_light(40.0, 90.0)).length() < 1e-6);
        assert_eq!(got.angle_deg, 4.0);
    }

    #[test]
    fn bad_values_change_nothing() {
        let mut s = scene_state();
        let before = (s.scene.lights.clone(), s.scene.directional_lights.clone());
        let mut lamp = s.scene.lights[0];
        lamp.intensity = -1.0;
        assert!(apply(&mut s, LightEdit::Point(0, lamp)).is_err());
        let mut sun = s.scene.directional_lights[0];
        sun.direction = Vec3::ZERO;
        assert!(apply(&mut s, LightEdit::Directional(0, sun)).is_err());
        sun.direction = Vec3::Y;
        sun.angle_deg = 120.0;
        assert!(apply(&mut s, LightEdit::Directional(0, sun)).is_err());
        let first = s.scene.lights[0];
        assert!(apply(&mut s, LightEdit::Point(3, first)).is_err());
        assert!(!s.lights_dirty);
        assert_eq!(
            (s.scene.lights.clone(), s.scene.directional_lights.clone()),
            before
        );
    }
}
