//! TOML text through `scene_file::parse`, as if it were `scene.toml` in the
//! fuzz working folder: mesh and environment paths it names resolve there
//! (`cube.off`, `tri.obj`, `sky.hdr`, `albedo.png` exist).
#![no_main]

use libfuzzer_sys::fuzz_target;
use ssdo_fuzz::{check_environment, check_error, check_objects, workdir};

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let path = workdir().join("scene.toml");
    match ssdo_scene::scene_file::parse(text, &path) {
        Ok(scene) => {
            // A scene without objects is valid (its environment alone).
            if !scene.objects.is_empty() {
                check_objects(&scene.objects);
            }
            check_environment(&scene.environment.source);
            assert!(scene.environment.intensity.is_finite() && scene.environment.intensity >= 0.0);
            assert!(scene.camera.validate().is_ok());
            for l in &scene.lights {
                assert!(l.position.is_finite() && l.color.is_finite() && l.intensity.is_finite());
            }
        }
        // The error may name a file the scene refers to instead.
        Err(e) => check_error(&e, None),
    }
});
