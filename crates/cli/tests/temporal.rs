//! Temporal accumulation as a user runs it (`render --accumulate K
//! --orbit DEG`): a still converges, an orbit leaves no ghosts, uncovered
//! floor forgets the object that hid it, a settings change is not blended;
//! `bench` times the pass with the camera still and moving.

mod common;

use common::TestDir;
use std::path::Path;
use std::process::Command;

use ssdo_scene::Camera;

const SIZE: usize = 128;

fn ssdo(args: &[&str], dir: &Path) {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_ssdo"));
    if std::env::var_os("XDG_RUNTIME_DIR").is_none() {
        cmd.env("XDG_RUNTIME_DIR", std::env::temp_dir());
    }
    let size = SIZE.to_string();
    let out = cmd
        .args(args)
        .args(["--width", &size, "--height", &size])
        .current_dir(dir)
        .output()
        .expect("run ssdo");
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

fn temp_dir(name: &str) -> TestDir {
    TestDir::new("temporal", name)
}

/// Renders `view` with `args` into an EXR and reads it back as linear RGB.
fn render(dir: &Path, name: &str, view: &str, args: &[&str]) -> Vec<[f32; 3]> {
    let file = format!("{name}.exr");
    ssdo(
        &[&["render"], args, &["--view", view, "-o", &file]].concat(),
        dir,
    );
    let exr = exr::prelude::read_first_rgba_layer_from_file(
        dir.join(&file),
        |res, _| vec![[0.0f32; 3]; res.width() * res.height()],
        |px: &mut Vec<[f32; 3]>, p, (r, g, b, _a): (f32, f32, f32, f32)| {
            px[p.y() * SIZE + p.x()] = [r, g, b]
        },
    )
    .unwrap();
    exr.layer_data.channel_data.pixels
}

fn rmse(a: &[[f32; 3]], b: &[[f32; 3]]) -> f64 {
    let sum: f64 = a
        .iter()
        .zip(b)
        .map(|(x, y)| (0..3).map(|c| ((x[c] - y[c]) as f64).powi(2)).sum::<f64>())
        .sum();
    (sum / (3 * a.len()) as f64).sqrt()
}

fn flip(a: &[[f32; 3]], b: &[[f32; 3]]) -> f64 {
    let srgb = |img: &[[f32; 3]]| -> Vec<u8> {
        img.iter()
            .flat_map(|p| ssdo_render::display_srgb8(*p, 0.0))
            .collect()
    };
    let (w, h) = (SIZE as u32, SIZE as u32);
    let r = nv_flip::FlipImageRgb8::with_data(w, h, &srgb(a));
    let t = nv_flip::FlipImageRgb8::with_data(w, h, &srgb(b));
    let map = nv_flip::flip(r, t, nv_flip::DEFAULT_PIXELS_PER_DEGREE).to_vec();
    map.iter().map(|&x| x as f64).sum::<f64>() / map.len() as f64
}

fn luminance(p: [f32; 3]) -> f32 {
    0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2]
}

/// The 99th percentile of |a − b| (luminance) over the pixels of `keep`.
fn p99(a: &[[f32; 3]], b: &[[f32; 3]], keep: &[bool]) -> f32 {
    let mut d: Vec<f32> = a
        .iter()
        .zip(b)
        .zip(keep)
        .filter(|(_, k)| **k)
        .map(|((x, y), _)| (luminance(*x) - luminance(*y)).abs())
        .collect();
    d.sort_by(f32::total_cmp);
    d[(d.len() - 1) * 99 / 100]
}

#[test]
fn a_still_converges_towards_many_samples() {
    let dir = temp_dir("converge");
    let base = ["default", "--set", "lookup=sh"];
    let truth = render(
        &dir,
        "truth",
        "direct",
        &[&base[..], &["--samples", "256"]].concat(),
    );
    let single = render(
        &dir,
        "single",
        "direct",
        &[&base[..], &["--samples", "8"]].concat(),
    );
    let accumulated = render(
        &dir,
        "acc",
        "direct",
        &[&base[..], &["--samples", "8", "--accumulate", "32"]].concat(),
    );
    let (e1, e32) = (rmse(&single, &truth), rmse(&accumulated, &truth));
    eprintln!(
        "RMSE: one frame {e1:.5}, 32 frames {e32:.5} ({:.2}x)",
        e1 / e32
    );
    assert!(
        e32 * 3.0 <= e1,
        "32 frames at N = 8: RMSE {e32:.5}, one frame: {e1:.5} (want 3x lower)"
    );
    // Without the temporal pass, 32 frames are the last one alone.
    let off = render(
        &dir,
        "off",
        "direct",
        &[
            &base[..],
            &[
                "--samples",
                "8",
                "--accumulate",
                "32",
                "--set",
                "temporal=false",
            ],
        ]
        .concat(),
    );
    assert!(rmse(&off, &truth) * 2.0 > e1, "{}", rmse(&off, &truth));
}

#[test]
fn an_orbit_ends_without_ghosts() {
    let dir = temp_dir("orbit");
    // At the default settings. The screen-space estimate depends on the
    // view, so a history kept over the whole 30° holds what earlier poses
    // saw (a halo of the sphere's occlusion on the floor beside it); the
    // pass keeps `temporal_arc` of view directions. With the arc unbounded
    // (`--set temporal_arc=180`, as the pass was before it) this test fails:
    // p99 1.45x, FLIP 1.13x the two frames' (docs/design.md section 9.4).
    let pose = ["default", "--orbit", "30"];
    let truth = render(
        &dir,
        "truth",
        "direct",
        &[&pose[..], &["--samples", "256"]].concat(),
    );
    let f0 = render(&dir, "f0", "direct", &pose);
    let f1 = render(
        &dir,
        "f1",
        "direct",
        &[&pose[..], &["--set", "frame=1"]].concat(),
    );
    let orbit = render(
        &dir,
        "orbit",
        "direct",
        &[&pose[..], &["--accumulate", "24"]].concat(),
    );
    let noise_flip = flip(&f0, &f1);
    let orbit_flip = flip(&orbit, &truth);
    eprintln!("FLIP: orbit {orbit_flip:.4}, two single frames {noise_flip:.4}");
    assert!(
        orbit_flip <= 1.2 * noise_flip,
        "FLIP after the orbit {orbit_flip:.4}, between two single frames {noise_flip:.4}"
    );
    // Silhouettes left out: pixels whose 3 x 3 neighbourhood spans more than
    // 5 % in depth, or holds no geometry.
    let depth = render(&dir, "depth", "depth", &pose);
    let keep: Vec<bool> = (0..SIZE * SIZE)
        .map(|i| {
            let (x, y) = ((i % SIZE) as i64, (i / SIZE) as i64);
            let d = depth[i][0];
            d > 0.0
                && (-1..=1).all(|dy| {
                    (-1..=1).all(|dx| {
                        let (u, v) = ((x + dx).clamp(0, 127), (y + dy).clamp(0, 127));
                        let q = depth[(v * 128 + u) as usize][0];
                        (q - d).abs() <= 0.05 * d
                    })
                })
        })
        .collect();
    let (noise, ghost) = (p99(&f0, &f1, &keep), p99(&orbit, &truth, &keep));
    eprintln!("p99: orbit {ghost:.4}, two single frames {noise:.4}");
    assert!(
        ghost <= 1.2 * noise,
        "99th percentile after the orbit {ghost:.4}, between two single frames {noise:.4}"
    );
}

/// A red pillar on a grey floor; the camera orbits its look-at point
/// behind the pillar, so the floor the pillar hid comes into view.
const PILLAR: &str = r#"
[camera]
position = [0.0, 1.2, 3.0]
look_at = [0.0, 0.3, -1.0]
fov_y_deg = 45.0

[environment]
uniform = [1.0, 1.0, 1.0]

[[objects]]
shape = "plane"
size = [12.0, 12.0]
albedo = [0.7, 0.7, 0.7]

[[objects]]
shape = "box"
size = [0.5, 1.6, 0.5]
translate = [0.0, 0.8, 1.0]
albedo = [0.8, 0.1, 0.1]
"#;

/// The pixels of the end pose whose surface the start pose did not see: its
/// world point, seen from `start`, lies more than 5 % behind what `start`
/// saw there (or off screen).
fn disoccluded(
    start: &Camera,
    end: &Camera,
    start_depth: &[[f32; 3]],
    end_depth: &[[f32; 3]],
) -> Vec<usize> {
    let n = SIZE as u32;
    let (view, proj) = (start.view_matrix(), start.projection(1.0));
    let (_, _, back) = end.basis();
    (0..SIZE * SIZE)
        .filter(|&i| {
            let d = end_depth[i][0];
            if d <= 0.0 {
                return false;
            }
            let (origin, dir) = end.primary_ray((i % SIZE) as u32, (i / SIZE) as u32, n, n);
            let point = origin + dir * (d / dir.dot(-back));
            let v = view.transform_point3(point);
            let clip = proj * v.extend(1.0);
            let (x, y) = (clip.x / clip.w, clip.y / clip.w);
            let px = ((x * 0.5 + 0.5) * SIZE as f32).floor() as i64;
            let py = ((0.5 - y * 0.5) * SIZE as f32).floor() as i64;
            if !(0..SIZE as i64).contains(&px) || !(0..SIZE as i64).contains(&py) {
                return false;
            }
            let seen = start_depth[py as usize * SIZE + px as usize][0];
            seen > 0.0 && seen < 0.95 * -v.z
        })
        .collect()
}

#[test]
fn uncovered_floor_forgets_the_object_after_one_frame() {
    let dir = temp_dir("disocclusion");
    std::fs::write(dir.join("pillar.toml"), PILLAR).unwrap();
    let scene = "pillar.toml";
    // Two frames: the start pose, then 20 degrees on.
    let moved = render(
        &dir,
        "moved",
        "direct",
        &[scene, "--accumulate", "2", "--orbit", "20"],
    );
    let end0 = render(&dir, "end0", "direct", &[scene, "--orbit", "20"]);
    let end1 = render(
        &dir,
        "end1",
        "direct",
        &[scene, "--orbit", "20", "--set", "frame=1"],
    );
    let start_depth = render(&dir, "d0", "depth", &[scene, "--orbit", "0"]);
    let end_depth = render(&dir, "d1", "depth", &[scene, "--orbit", "20"]);
    let start = ssdo_scene::Scene::load(dir.join(scene).to_str().unwrap())
        .unwrap()
        .camera;
    let q = glam::Quat::from_rotation_y(20f32.to_radians());
    let end = Camera {
        position: start.look_at + q * (start.position - start.look_at),
        ..start
    };
    let uncovered = disoccluded(&start, &end, &start_depth, &end_depth);
    assert!(
        uncovered.len() > 100,
        "{} uncovered pixels",
        uncovered.len()
    );
    let mean = |a: &[[f32; 3]], b: &[[f32; 3]]| {
        uncovered
            .iter()
            .map(|&i| (luminance(a[i]) - luminance(b[i])).abs())
            .sum::<f32>()
            / uncovered.len() as f32
    };
    // The second frame, at the end pose with frame 1's samples, is what the
    // uncovered floor shows alone; within the noise between two single
    // frames, it shows nothing else.
    let leak = mean(&moved, &end1);
    let noise = mean(&end0, &end1);
    eprintln!(
        "{} uncovered pixels: leak {leak:.4}, noise {noise:.4}",
        uncovered.len()
    );
    assert!(
        leak <= noise,
        "uncovered floor differs from its own frame by {leak:.4}; two frames differ by {noise:.4}"
    );
    // And what the first frame saw at those pixels (the pillar) is far
    // from it, so a kept history would show.
    let first = render(&dir, "first", "direct", &[scene, "--orbit", "0"]);
    let trace = mean(&first, &end1);
    assert!(
        trace > 3.0 * noise,
        "the pillar's light {trace:.4}, noise {noise:.4}"
    );
}

#[test]
fn bad_accumulate_and_orbit_values_are_one_line_and_no_file() {
    let dir = temp_dir("bad");
    for (args, says) in [
        (
            &["--accumulate", "0"][..],
            "--accumulate 0 is outside [1, 4096]",
        ),
        (
            &["--accumulate", "5000"][..],
            "--accumulate 5000 is outside",
        ),
        (
            &["--orbit", "nan"][..],
            "--orbit NaN is not a finite number",
        ),
        (&["--set", "frame=-1"][..], "frame = -1 is outside"),
    ] {
        let out = Command::new(env!("CARGO_BIN_EXE_ssdo"))
            .args([&["render"], args, &["-o", "x.png"]].concat())
            .current_dir(&dir)
            .output()
            .expect("run ssdo");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{args:?}");
        assert!(err.contains(says), "{args:?}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{err}");
        assert!(!dir.join("x.png").exists());
    }
}

/// The passes `ssdo bench --json` timed, for SSDO at 64 x 64.
fn bench_passes(dir: &Path, extra: &[&str]) -> Vec<String> {
    let json = dir.join("bench.json");
    let _ = std::fs::remove_file(&json);
    let out = Command::new(env!("CARGO_BIN_EXE_ssdo"))
        .args([
            "bench",
            "--sizes",
            "64x64",
            "--samples",
            "4",
            "--methods",
            "ssdo",
            "--frames",
            "2",
            "--warmup",
            "0",
            "--json",
        ])
        .arg(&json)
        .args(extra)
        .current_dir(dir)
        .output()
        .expect("run ssdo");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    report["results"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| {
            assert!(r["ms_median"].as_f64().unwrap() > 0.0, "{r}");
            r["pass"].as_str().unwrap().to_string()
        })
        .collect()
}

#[test]
fn bench_times_the_pass_of_a_moving_camera_beside_a_still_one() {
    let dir = temp_dir("bench");
    let passes = bench_passes(&dir, &[]);
    assert!(passes.iter().any(|p| p == "temporal"), "{passes:?}");
    assert!(passes.iter().any(|p| p == "temporal-moving"), "{passes:?}");
    let still = bench_passes(&dir, &["--orbit", "0"]);
    assert!(!still.iter().any(|p| p == "temporal-moving"), "{still:?}");
    let off = bench_passes(&dir, &["--set", "temporal=false"]);
    assert!(!off.iter().any(|p| p.starts_with("temporal")), "{off:?}");
    let out = Command::new(env!("CARGO_BIN_EXE_ssdo"))
        .args(["bench", "--orbit", "inf"])
        .current_dir(&dir)
        .output()
        .expect("run ssdo");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(err.contains("--orbit inf is not a finite number"), "{err}");
    assert_eq!(err.trim().lines().count(), 1, "{err}");
}
