//! `ssdo view` in a real window: it opens, renders, screenshots and exits;
//! its scene view matches `ssdo render`; resizes and a minimise (0 x 0) do
//! not upset it.
//!
//! These tests need a display. Without DISPLAY or WAYLAND_DISPLAY they print
//! a note and pass; on a headless machine run them under Xvfb (24-bit, as
//! xvfb-run's default 1280x1024x24 screen is): `xvfb-run -a cargo test -p ssdo
//! --release --test view_window`, with WGPU_BACKEND=vulkan for lavapipe.

mod common;

use common::TestDir;
use std::path::Path;
use std::process::{Command, Output};

fn has_display() -> bool {
    let set = |v: &str| std::env::var_os(v).is_some_and(|s| !s.is_empty());
    if set("DISPLAY") || set("WAYLAND_DISPLAY") {
        return true;
    }
    eprintln!("note: skipped, no DISPLAY or WAYLAND_DISPLAY (run under Xvfb to test the window)");
    false
}

fn ssdo(args: &[&str], dir: &Path) -> Output {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_ssdo"));
    if std::env::var_os("XDG_RUNTIME_DIR").is_none() {
        cmd.env("XDG_RUNTIME_DIR", std::env::temp_dir());
    }
    cmd.args(args).current_dir(dir).output().expect("run ssdo")
}

fn temp_dir(name: &str) -> TestDir {
    TestDir::new("view", name)
}

fn succeed(out: &Output, what: &str) -> String {
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    assert!(out.status.success(), "{what} failed: {err}");
    err
}

fn rgb8(path: &Path) -> image::RgbImage {
    image::open(path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .to_rgb8()
}

/// Mean FLIP of `test` against `reference`, both `size`, is below 0.05.
fn assert_flip_close(reference: &Path, test: &Path, size: (u32, u32)) -> image::RgbImage {
    let (r, t) = (rgb8(reference), rgb8(test));
    assert_eq!(r.dimensions(), size, "{}", reference.display());
    assert_eq!(t.dimensions(), size, "{}", test.display());
    let flip = nv_flip::flip(
        nv_flip::FlipImageRgb8::with_data(size.0, size.1, r.as_raw()),
        nv_flip::FlipImageRgb8::with_data(size.0, size.1, t.as_raw()),
        nv_flip::DEFAULT_PIXELS_PER_DEGREE,
    );
    let mean = nv_flip::FlipPool::from_image(&flip).mean();
    assert!(
        mean < 0.05,
        "mean FLIP {mean} between {} and {}",
        test.display(),
        reference.display()
    );
    t
}

#[test]
fn the_viewer_screenshot_matches_ssdo_render() {
    if !has_display() {
        return;
    }
    let dir = temp_dir("flip");
    let size = ["--width", "160", "--height", "120"];
    let mut args = vec!["view", "default", "--frames", "3"];
    args.extend(size);
    args.extend(["--screenshot", "view.png", "--screenshot-ui", "ui.png"]);
    let log = succeed(&ssdo(&args, &dir), "ssdo view");
    assert!(log.contains("3 frames, mean"), "no frame report: {log}");
    let mut args = vec!["render", "default", "-o", "render.png"];
    args.extend(size);
    succeed(&ssdo(&args, &dir), "ssdo render");

    let view = assert_flip_close(&dir.join("render.png"), &dir.join("view.png"), (160, 120));

    // The screenshot with the panel differs from the scene alone.
    let ui = rgb8(&dir.join("ui.png"));
    assert_eq!(ui.dimensions(), (160, 120));
    assert_ne!(
        ui.as_raw(),
        view.as_raw(),
        "the panel is not in the UI screenshot"
    );
}

#[test]
fn resizing_and_minimising_during_the_run_do_not_crash_it() {
    if !has_display() {
        return;
    }
    let dir = temp_dir("resize");
    let out = ssdo(
        &[
            "view",
            "--width",
            "160",
            "--height",
            "120",
            "--method",
            "ssao",
            "--frames",
            "14",
            "--test-resize-script",
            "2:200x150,4:0x0,7:1x1,9:96x64",
            "--screenshot",
            "after.png",
        ],
        &dir,
    );
    let log = succeed(&out, "ssdo view with resizes");
    assert!(log.contains("14 frames"), "{log}");
    let img = rgb8(&dir.join("after.png"));
    assert_eq!(
        img.dimensions(),
        (96, 64),
        "the last size is not the window's"
    );
}

const ROOM: &str = r#"
[camera]
position = [2.5, 2.0, 3.5]
look_at = [0.0, 0.5, 0.0]

[environment]
uniform = [0.9, 0.95, 1.0]

[[lights]]
type = "point"
position = [1.0, 3.0, 1.0]
intensity = 8.0

[[objects]]
shape = "plane"
size = [6.0, 6.0]

[[objects]]
shape = "box"
size = [1.0, 1.0, 1.0]
translate = [0.0, 0.5, 0.0]
albedo = [0.8, 0.3, 0.2]

[[objects]]
shape = "sphere"
radius = 0.4
translate = [1.1, 0.4, 0.3]
"#;

#[test]
fn dropped_files_open_and_bad_ones_are_reported_without_a_crash() {
    if !has_display() {
        return;
    }
    let dir = temp_dir("drop");
    std::fs::write(dir.join("room.toml"), ROOM).unwrap();
    std::fs::write(dir.join("bad.toml"), "[camera\nposition = 1").unwrap();
    std::fs::write(dir.join("notes.txt"), "hello").unwrap();
    let mut args = vec![
        "view", "cornell", "--width", "160", "--height", "120", "--frames", "2",
    ];
    for f in [
        "notes.txt",
        "missing.obj",
        "bad.toml",
        "nothere.hdr",
        "room.toml",
    ] {
        args.extend(["--test-drop", f]);
    }
    args.extend(["--screenshot", "view.png"]);
    let log = succeed(&ssdo(&args, &dir), "ssdo view with dropped files");
    for name in ["notes.txt", "missing.obj", "bad.toml", "nothere.hdr"] {
        assert!(
            log.lines()
                .any(|l| l.starts_with("ssdo view: ") && l.contains(name)),
            "no message about {name}: {log}"
        );
    }
    // The last drop opened the room: the screenshot is that scene.
    succeed(
        &ssdo(
            &[
                "render",
                "room.toml",
                "--width",
                "160",
                "--height",
                "120",
                "-o",
                "render.png",
            ],
            &dir,
        ),
        "ssdo render room.toml",
    );
    assert_flip_close(&dir.join("render.png"), &dir.join("view.png"), (160, 120));
}

#[test]
fn a_dropped_panorama_lights_the_scene_as_render_env_does() {
    // The environment's GPU form is made on the loading thread and handed
    // to the window's renderer: the frame after it must be what `render
    // --env` makes of the same file.
    if !has_display() {
        return;
    }
    let dir = temp_dir("drop-env");
    let (w, h) = (128usize, 64usize);
    let pixels: Vec<image::Rgb<f32>> = (0..w * h)
        .map(|i| {
            let (u, v) = ((i % w) as f32 / w as f32, (i / w) as f32 / h as f32);
            image::Rgb([0.2 + 1.5 * u, 1.2 * (1.0 - v), 0.4 + 0.8 * v * u])
        })
        .collect();
    let file = std::fs::File::create(dir.join("sky.hdr")).unwrap();
    image::codecs::hdr::HdrEncoder::new(std::io::BufWriter::new(file))
        .encode(&pixels, w, h)
        .unwrap();
    let size = ["--width", "160", "--height", "120"];
    let mut args = vec!["view", "default"];
    args.extend(size);
    args.extend([
        "--frames",
        "2",
        "--test-drop",
        "sky.hdr",
        "--screenshot",
        "view.png",
    ]);
    succeed(&ssdo(&args, &dir), "ssdo view with a dropped panorama");
    let mut args = vec!["render", "default", "--env", "sky.hdr", "-o", "render.png"];
    args.extend(size);
    succeed(&ssdo(&args, &dir), "ssdo render --env sky.hdr");
    let mut args = vec!["render", "default", "-o", "default.png"];
    args.extend(size);
    succeed(&ssdo(&args, &dir), "ssdo render default");
    assert_flip_close(&dir.join("render.png"), &dir.join("view.png"), (160, 120));
    // And the panorama did change the picture.
    let (a, b) = (rgb8(&dir.join("default.png")), rgb8(&dir.join("view.png")));
    let changed = a
        .as_raw()
        .iter()
        .zip(b.as_raw())
        .filter(|(x, y)| x.abs_diff(**y) > 20)
        .count();
    assert!(
        changed > a.as_raw().len() / 4,
        "only {changed} channels changed"
    );
}

#[test]
fn an_opened_scene_shows_with_its_own_settings_not_the_ones_started_with() {
    if !has_display() {
        return;
    }
    let dir = temp_dir("open-settings");
    // The file's own table applies; what the window was started with does
    // not carry over (it would give a much darker image).
    std::fs::write(
        dir.join("room.toml"),
        format!("{ROOM}\n[ssdo]\nsamples = 8\nbounce = 2.0\n"),
    )
    .unwrap();
    let size = ["--width", "160", "--height", "120"];
    let mut args = vec![
        "view",
        "default",
        "--frames",
        "2",
        "--method",
        "none",
        "--set",
        "exposure=0.25",
        "--test-drop",
        "room.toml",
        "--screenshot",
        "view.png",
    ];
    args.extend(size);
    succeed(&ssdo(&args, &dir), "ssdo view, then open room.toml");
    let mut args = vec!["render", "room.toml", "-o", "render.png"];
    args.extend(size);
    succeed(&ssdo(&args, &dir), "ssdo render room.toml");
    assert_flip_close(&dir.join("render.png"), &dir.join("view.png"), (160, 120));
}

#[test]
fn a_scene_saved_by_the_viewer_renders_like_what_it_showed() {
    if !has_display() {
        return;
    }
    let dir = temp_dir("save");
    let size = ["--width", "128", "--height", "96"];
    let tuned = [
        "--method",
        "ssao",
        "--samples",
        "8",
        "--set",
        "exposure=0.5",
        "--set",
        "blur=false",
    ];
    let mut args = vec![
        "view",
        "default",
        "--frames",
        "1",
        "--save-scene",
        "tuned.toml",
    ];
    args.extend(size);
    args.extend(tuned);
    args.extend(["--screenshot", "view.png"]);
    succeed(&ssdo(&args, &dir), "ssdo view --save-scene");
    let text = std::fs::read_to_string(dir.join("tuned.toml")).unwrap();
    assert!(
        text.contains("method = \"ssao\"") && text.contains("samples = 8"),
        "{text}"
    );
    // The saved file alone gives the image the viewer showed.
    let mut args = vec!["render", "tuned.toml", "-o", "render.png"];
    args.extend(size);
    succeed(&ssdo(&args, &dir), "ssdo render tuned.toml");
    assert_flip_close(&dir.join("render.png"), &dir.join("view.png"), (128, 96));
    // And the built-in with the same options, too.
    let mut args = vec!["render", "default", "-o", "direct.png"];
    args.extend(size);
    args.extend(tuned);
    succeed(&ssdo(&args, &dir), "ssdo render default");
    assert_flip_close(&dir.join("direct.png"), &dir.join("render.png"), (128, 96));
}

#[test]
fn bad_input_is_one_line_and_a_failure_before_any_window() {
    let dir = temp_dir("bad");
    for (args, needle) in [
        (
            &["view", "missing.toml", "--frames", "1"][..],
            "missing.toml",
        ),
        (
            &["view", "--view", "diffuse", "--frames", "1"][..],
            "unknown view",
        ),
        (&["view", "--width", "0", "--frames", "1"][..], "size"),
        (
            &["view", "--frames", "1", "--screenshot", "a.jpg"][..],
            "png",
        ),
        (
            &["view", "--frames", "1", "--screenshot", "no/dir/a.png"][..],
            "does not exist",
        ),
        (
            &["view", "--set", "radiuss=2", "--frames", "1"][..],
            "unknown parameter",
        ),
    ] {
        let out = ssdo(args, &dir);
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{args:?} succeeded");
        assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
    }
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0);
}

#[test]
fn a_lost_device_ends_the_run_with_one_line_and_no_screenshot() {
    if !has_display() {
        return;
    }
    let dir = temp_dir("lost");
    let out = ssdo(
        &[
            "view",
            "--width",
            "160",
            "--height",
            "120",
            "--frames",
            "8",
            "--test-lose-device",
            "3",
            "--screenshot",
            "never.png",
        ],
        &dir,
    );
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "a lost device is a failure");
    assert!(!stderr.contains("panicked"), "{stderr}");
    let last = stderr.lines().last().unwrap_or("");
    assert!(last.contains("GPU device was lost"), "{stderr}");
    assert!(!dir.join("never.png").exists());
}
