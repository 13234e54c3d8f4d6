//! `ssdo render` as a user runs it: files written, and bad input refused
//! with one line, a non-zero exit and no output file.

mod common;

use common::TestDir;
use std::path::Path;
use std::process::{Command, Output};

fn ssdo(args: &[&str], dir: &Path) -> Output {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_ssdo"));
    // Mesa warns on stderr without a runtime folder; give it one.
    if std::env::var_os("XDG_RUNTIME_DIR").is_none() {
        cmd.env("XDG_RUNTIME_DIR", std::env::temp_dir());
    }
    cmd.args(args).current_dir(dir).output().expect("run ssdo")
}

fn temp_dir(name: &str) -> TestDir {
    TestDir::new("cli", name)
}

#[test]
fn renders_png_and_exr_of_the_default_scene() {
    let dir = temp_dir("ok");
    let out = ssdo(
        &["render", "--width", "96", "--height", "64", "-o", "a.png"],
        &dir,
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let img = image::open(dir.join("a.png")).unwrap().to_rgba8();
    assert_eq!(img.dimensions(), (96, 64));
    let out = ssdo(
        &[
            "render", "cornell", "--width", "48", "--height", "32", "--view", "direct", "-o",
            "b.exr",
        ],
        &dir,
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let exr = exr::prelude::read_first_rgba_layer_from_file(
        dir.join("b.exr"),
        |res, _| vec![[0.0f32; 4]; res.width() * res.height()],
        |px: &mut Vec<[f32; 4]>, p, (r, g, b, a): (f32, f32, f32, f32)| {
            px[p.y() * 48 + p.x()] = [r, g, b, a]
        },
    )
    .unwrap();
    let pixels = &exr.layer_data.channel_data.pixels;
    assert!(
        pixels.iter().any(|p| p[0] > 0.01),
        "direct light in the Cornell box"
    );
    // No temporary files are left behind.
    let names: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names.len(), 2, "{names:?}");
}

#[test]
fn several_views_and_methods_make_one_labelled_figure() {
    let dir = temp_dir("figure");
    let args = [
        "render",
        "--width",
        "48",
        "--height",
        "32",
        "--view",
        "final,direct",
        "--method",
        "ssdo,ssao",
    ];
    let out = ssdo(&[&args[..], &["-o", "fig.png"]].concat(), &dir);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let fig = image::open(dir.join("fig.png")).unwrap().to_rgba8();
    // Two columns and two rows of 48 x 32 tiles with captions and a title.
    assert!(
        fig.width() > 2 * 48 && fig.width() < 2 * 48 + 40,
        "{:?}",
        fig.dimensions()
    );
    assert!(fig.height() > 2 * 32 + 40, "{:?}", fig.dimensions());
    // The ssdo and ssao rows differ: they are two renders, not one twice.
    let row_bytes = |y0: u32| -> Vec<u8> {
        (0..32)
            .flat_map(|y| (0..fig.width()).map(move |x| (x, y)))
            .flat_map(|(x, y)| fig.get_pixel(x, y0 + y).0)
            .collect()
    };
    let tile_h = (fig.height() - 30 - 6) / 2;
    assert_ne!(row_bytes(30 + 22), row_bytes(30 + tile_h + 22));
    // A figure is PNG only; nothing is written otherwise.
    let out = ssdo(&[&args[..], &["-o", "fig.exr"]].concat(), &dir);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains(".png only"));
    assert!(!dir.join("fig.exr").exists());
}

#[test]
fn bad_input_is_one_line_a_failure_and_no_file() {
    let dir = temp_dir("bad");
    std::fs::write(dir.join("broken.toml"), "[camera\nposition = 1").unwrap();
    std::fs::write(
        dir.join("unknown.toml"),
        "[[objects]]\nshape = \"box\"\ncolour = [1, 0, 0]\n",
    )
    .unwrap();
    std::fs::write(
        dir.join("ssdo.toml"),
        "[[objects]]\nshape = \"box\"\n[ssdo]\nsamples = 0\n",
    )
    .unwrap();
    std::fs::write(dir.join("garbage.obj"), [0xffu8, 0xfe, 0x00, 0x12, 0x34]).unwrap();
    let cases: &[(&[&str], &str)] = &[
        (&["render", "missing.toml"], "missing.toml"),
        (&["render", "broken.toml"], "broken.toml"),
        (&["render", "unknown.toml"], "colour"),
        (&["render", "ssdo.toml"], "samples"),
        (&["render", "nosuchscene"], "unknown built-in scene"),
        (&["render", "--view", "diffuse"], "unknown view"),
        (&["render", "--method", "hbao"], "unknown method"),
        (&["render", "--method", "ssdo,hbao"], "unknown method"),
        (&["render", "--view", "final,diffuse"], "unknown view"),
        (&["render", "--width", "0"], "size"),
        (&["render", "--width", "1000000", "--height", "10"], "size"),
        (&["render", "--set", "radiuss=2"], "unknown parameter"),
        (&["render", "--set", "samples=300"], "samples"),
        (&["render", "--samples", "0"], "samples"),
        (&["render", "--env", "nothere.hdr"], "nothere.hdr"),
        (&["render", "-o", "out.jpg"], "png or .exr"),
        (
            &["render", "-o", "no/such/folder/out.png"],
            "does not exist",
        ),
        (&["render", "garbage.obj"], "garbage.obj"),
    ];
    std::fs::write(dir.join("out.png"), b"earlier result").unwrap();
    for (args, needle) in cases {
        let mut full: Vec<&str> = args.to_vec();
        if !full.contains(&"-o") {
            full.extend(["-o", "out.png"]);
        }
        full.extend(
            ["--width", "32", "--height", "32"]
                .iter()
                .filter(|_| !args.contains(&"--width")),
        );
        let out = ssdo(&full, &dir);
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{args:?} succeeded");
        assert_eq!(
            err.trim_end().lines().count(),
            1,
            "{args:?}: not one line: {err}"
        );
        assert!(
            err.contains(needle),
            "{args:?}: {err:?} does not mention {needle:?}"
        );
        assert!(!err.contains("panicked"), "{args:?}: {err}");
        assert_eq!(
            std::fs::read(dir.join("out.png")).unwrap(),
            b"earlier result",
            "{args:?} touched the output"
        );
    }
    let mut names: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    names.sort();
    assert_eq!(
        names,
        [
            "broken.toml",
            "garbage.obj",
            "out.png",
            "ssdo.toml",
            "unknown.toml"
        ]
    );
}

#[test]
fn bench_writes_every_pass_of_every_method_to_json_and_a_chart() {
    let dir = temp_dir("bench");
    let out = ssdo(
        &[
            "bench",
            "--sizes",
            "64x48,32x32",
            "--samples",
            "4",
            "--frames",
            "3",
            "--warmup",
            "1",
            "--json",
            "b.json",
            "--chart",
            "b.png",
        ],
        &dir,
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("b.json")).unwrap()).unwrap();
    for key in [
        "adapter",
        "backend",
        "timing",
        "lookup",
        "indirect_resolution",
    ] {
        assert!(report[key].as_str().is_some_and(|s| !s.is_empty()), "{key}");
    }
    let rows = report["results"].as_array().unwrap();
    let passes = |method: &str, w: u64| -> Vec<String> {
        rows.iter()
            .filter(|r| r["method"] == method && r["width"] == w)
            .map(|r| r["pass"].as_str().unwrap().to_string())
            .collect()
    };
    let wanted: [(&str, &[&str]); 3] = [
        (
            "ssdo",
            &[
                "geometry",
                "lighting",
                "ssdo-direct",
                "blur-direct",
                "ssdo-indirect",
                "blur-indirect",
                "sky",
                "composite",
                "total",
            ],
        ),
        (
            "ssao",
            &[
                "geometry",
                "lighting",
                "ssao",
                "blur-ssao",
                "sky",
                "composite",
                "total",
            ],
        ),
        (
            "none",
            &["geometry", "lighting", "sky", "composite", "total"],
        ),
    ];
    for w in [64, 32] {
        for (method, names) in wanted {
            let got = passes(method, w);
            for name in names {
                assert!(
                    got.iter().any(|g| g == name),
                    "{method} at width {w}: no {name} in {got:?}"
                );
            }
        }
    }
    for r in rows {
        let (median, min) = (
            r["ms_median"].as_f64().unwrap(),
            r["ms_min"].as_f64().unwrap(),
        );
        assert!(min > 0.0 && min <= median, "{r}");
    }
    let chart = image::open(dir.join("b.png")).unwrap();
    assert!(chart.width() > 200 && chart.height() > 100);
}
