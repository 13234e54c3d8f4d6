//! `ssdo render` on hostile files of every kind it reads: truncated, wrong
//! magic, wrong counts, huge declared sizes, random bytes, wrong TOML types,
//! unknown keys. The files are made here. Every case must fail before the
//! GPU is touched: a non-zero exit, one line on stderr naming the file, no
//! panic, a few seconds at most, bounded memory, and no output file (nor
//! temporary file), an earlier `out.png` left as it was.

mod common;

use common::TestDir;
use std::io::Read;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// Wall time allowed for one run.
const MAX_SECONDS: f64 = 10.0;
/// Peak resident memory allowed for one run.
const MAX_RSS_KIB: u64 = 1 << 20;
const EARLIER: &[u8] = b"an earlier result";

struct Outcome {
    success: bool,
    stderr: String,
    seconds: f64,
    peak_rss_kib: u64,
}

/// Peak resident set of a running process, from /proc (0 once it is gone).
fn vm_hwm_kib(pid: u32) -> u64 {
    std::fs::read_to_string(format!("/proc/{pid}/status"))
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("VmHWM:"))
                .and_then(|l| l.split_whitespace().nth(1))
                .and_then(|v| v.parse().ok())
        })
        .unwrap_or(0)
}

/// Runs `ssdo ARGS` in `dir`, polling its peak memory until it ends; kills
/// it past twice the time allowed.
fn ssdo(args: &[&str], dir: &Path) -> Outcome {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_ssdo"));
    if std::env::var_os("XDG_RUNTIME_DIR").is_none() {
        cmd.env("XDG_RUNTIME_DIR", std::env::temp_dir());
    }
    let start = Instant::now();
    let mut child = cmd
        .args(args)
        .current_dir(dir)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run ssdo");
    let mut pipe = child.stderr.take().unwrap();
    let reader = std::thread::spawn(move || {
        let mut s = String::new();
        let _ = pipe.read_to_string(&mut s);
        s
    });
    let pid = child.id();
    let mut peak = 0;
    let status = loop {
        peak = peak.max(vm_hwm_kib(pid));
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        if start.elapsed().as_secs_f64() > 2.0 * MAX_SECONDS {
            let _ = child.kill();
            break child.wait().unwrap();
        }
        std::thread::sleep(Duration::from_millis(2));
    };
    let seconds = start.elapsed().as_secs_f64();
    Outcome {
        success: status.success(),
        stderr: reader.join().unwrap(),
        seconds,
        peak_rss_kib: peak,
    }
}

fn temp_dir(name: &str) -> TestDir {
    TestDir::new("hostile", name)
}

fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    v.sort();
    v
}

/// Deterministic noise.
fn noise(len: usize, seed: u64) -> Vec<u8> {
    let mut s = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
    (0..len)
        .map(|_| {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 24) as u8
        })
        .collect()
}

fn crc32(bytes: &[u8]) -> u32 {
    let mut crc = !0u32;
    for &b in bytes {
        crc ^= u32::from(b);
        for _ in 0..8 {
            crc = if crc & 1 != 0 {
                (crc >> 1) ^ 0xEDB8_8320
            } else {
                crc >> 1
            };
        }
    }
    !crc
}

fn png(w: u32, h: u32) -> Vec<u8> {
    let img = image::RgbaImage::from_pixel(w, h, image::Rgba([90, 120, 200, 255]));
    let mut out = std::io::Cursor::new(Vec::new());
    img.write_to(&mut out, image::ImageFormat::Png).unwrap();
    out.into_inner()
}

/// A valid PNG whose header (checksum fixed up) claims `w` x `h`.
fn png_claiming(w: u32, h: u32) -> Vec<u8> {
    let mut p = png(2, 2);
    // Signature (8), length (4), "IHDR" (4), then width and height.
    p[16..20].copy_from_slice(&w.to_be_bytes());
    p[20..24].copy_from_slice(&h.to_be_bytes());
    let crc = crc32(&p[12..29]);
    p[29..33].copy_from_slice(&crc.to_be_bytes());
    p
}

fn hdr(w: usize, h: usize) -> Vec<u8> {
    let pixels = vec![image::Rgb([0.5f32, 1.0, 2.0]); w * h];
    let mut out = Vec::new();
    image::codecs::hdr::HdrEncoder::new(&mut out)
        .encode(&pixels, w, h)
        .unwrap();
    out
}

fn exr(w: usize, h: usize) -> Vec<u8> {
    use exr::prelude::*;
    let layer = Layer::new(
        (w, h),
        LayerAttributes::named("main"),
        Encoding::SMALL_LOSSLESS,
        SpecificChannels::rgb(|_: Vec2<usize>| (1.0f32, 0.5f32, 0.25f32)),
    );
    let mut out = std::io::Cursor::new(Vec::new());
    Image::from_layer(layer)
        .write()
        .to_buffered(&mut out)
        .unwrap();
    out.into_inner()
}

fn find(bytes: &[u8], what: &[u8]) -> usize {
    bytes
        .windows(what.len())
        .position(|w| w == what)
        .expect("present")
}

fn glb(json: &str, bin: &[u8]) -> Vec<u8> {
    let mut j = json.as_bytes().to_vec();
    while !j.len().is_multiple_of(4) {
        j.push(b' ');
    }
    let total = 12 + 8 + j.len() + 8 + bin.len();
    let mut out = Vec::new();
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&(total as u32).to_le_bytes());
    out.extend_from_slice(&(j.len() as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(&j);
    out.extend_from_slice(&(bin.len() as u32).to_le_bytes());
    out.extend_from_slice(b"BIN\0");
    out.extend_from_slice(bin);
    out
}

/// A glTF document with one triangle mesh on node 0; `extra` is spliced in
/// after the nodes, and `count` is the POSITION accessor's count.
fn gltf(nodes: &str, count: u64, buffer: &str) -> String {
    format!(
        r#"{{"asset": {{"version": "2.0"}}, "scene": 0, "scenes": [{{"nodes": [0]}}], "nodes": {nodes},
"meshes": [{{"primitives": [{{"attributes": {{"POSITION": 0}}}}]}}],
"buffers": [{buffer}],
"bufferViews": [{{"buffer": 0, "byteLength": 36}}],
"accessors": [{{"bufferView": 0, "componentType": 5126, "count": {count}, "type": "VEC3",
  "min": [0, 0, 0], "max": [1, 1, 0]}}]}}"#
    )
}

fn triangle() -> Vec<u8> {
    [0.0f32, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0]
        .iter()
        .flat_map(|v| v.to_le_bytes())
        .collect()
}

const VALID_OBJ: &str = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//1\n";
const VALID_OFF: &str = "OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n";
const VALID_SCENE: &str = "[camera]\nposition = [0.0, 1.0, 4.0]\nlook_at = [0.0, 0.0, 0.0]\n\n\
    [environment]\nuniform = [1.0, 1.0, 1.0]\n\n[[objects]]\nshape = \"box\"\nsize = [1.0, 1.0, 1.0]\n";

fn ply_header(format: &str, vertices: u64, faces: u64) -> String {
    format!(
        "ply\nformat {format} 1.0\nelement vertex {vertices}\nproperty float x\nproperty float y\n\
         property float z\nelement face {faces}\nproperty list uchar int vertex_indices\nend_header\n"
    )
}

fn binary_ply() -> Vec<u8> {
    let mut b = ply_header("binary_little_endian", 3, 1).into_bytes();
    b.extend(triangle());
    b.push(3);
    for i in [0i32, 1, 2] {
        b.extend_from_slice(&i.to_le_bytes());
    }
    b
}

/// One hostile input: the files to write, what to run, and the file name
/// the error must mention.
struct Case {
    files: Vec<(String, Vec<u8>)>,
    /// The scene argument; `None` for the default scene.
    scene: Option<String>,
    env: Option<String>,
    names: String,
}

fn scene(name: &str, bytes: impl Into<Vec<u8>>) -> Case {
    Case {
        files: vec![(name.to_string(), bytes.into())],
        scene: Some(name.to_string()),
        env: None,
        names: name.to_string(),
    }
}

fn env(name: &str, bytes: impl Into<Vec<u8>>) -> Case {
    Case {
        files: vec![(name.to_string(), bytes.into())],
        scene: None,
        env: Some(name.to_string()),
        names: name.to_string(),
    }
}

/// A cube-face folder whose `broken` face holds `bytes`, the others valid.
fn cube(folder: &str, broken: &str, bytes: Vec<u8>) -> Case {
    let mut files: Vec<(String, Vec<u8>)> = ["right", "left", "top", "bottom", "front", "back"]
        .iter()
        .filter(|f| **f != broken.split('.').next().unwrap())
        .map(|f| (format!("{folder}/{f}.png"), png(4, 4)))
        .collect();
    files.push((format!("{folder}/{broken}"), bytes));
    Case {
        files,
        scene: None,
        env: Some(folder.to_string()),
        names: broken.to_string(),
    }
}

/// `case`, whose error must name `file` instead.
fn naming(mut case: Case, file: &str) -> Case {
    case.names = file.to_string();
    case
}

fn truncated(bytes: &[u8]) -> Vec<u8> {
    bytes[..bytes.len() * 2 / 3].to_vec()
}

fn cases() -> Vec<Case> {
    let tri = triangle();
    let valid_gltf = gltf(
        r#"[{"mesh": 0}]"#,
        3,
        &format!(
            r#"{{"byteLength": 36, "uri": "data:application/octet-stream;base64,{}"}}"#,
            "AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA"
        ),
    );
    let valid_glb = glb(&gltf(r#"[{"mesh": 0}]"#, 3, r#"{"byteLength": 36}"#), &tri);
    let valid_hdr = hdr(16, 8);
    let valid_exr = exr(16, 8);
    let mut huge_exr = valid_exr.clone();
    let at = find(&huge_exr, b"dataWindow\0box2i\0") + 17 + 4;
    huge_exr[at + 8..at + 12].copy_from_slice(&999_999i32.to_le_bytes());
    huge_exr[at + 12..at + 16].copy_from_slice(&999_999i32.to_le_bytes());
    let mut big_but_allowed_exr = valid_exr.clone();
    big_but_allowed_exr[at + 8..at + 12].copy_from_slice(&16_383i32.to_le_bytes());
    big_but_allowed_exr[at + 12..at + 16].copy_from_slice(&8_191i32.to_le_bytes());
    let mut wide_glb = valid_glb.clone();
    wide_glb[8..12].copy_from_slice(&u32::MAX.to_le_bytes());

    let mut v = vec![
        // Scene files.
        // Cut inside its last array: cut before `[[objects]]` it would be a
        // valid scene of only an environment.
        scene(
            "truncated.toml",
            &VALID_SCENE.as_bytes()[..VALID_SCENE.len() - 8],
        ),
        scene("random.toml", noise(4096, 1)),
        // Lights that cannot be: no direction, a negative angle, radius or
        // intensity, an unknown type.
        scene(
            "zero_direction.toml",
            "[[lights]]\ntype = \"directional\"\ndirection = [0.0, 0.0, 0.0]\n",
        ),
        scene(
            "negative_angle.toml",
            "[[lights]]\ntype = \"directional\"\ndirection = [0.0, -1.0, 0.0]\nangle_deg = -0.5\n",
        ),
        scene(
            "negative_radius.toml",
            "[[lights]]\ntype = \"point\"\nposition = [0.0, 2.0, 0.0]\nradius = -1.0\n",
        ),
        scene(
            "negative_intensity.toml",
            "[[lights]]\ntype = \"directional\"\ndirection = [0.0, -1.0, 0.0]\nintensity = -3.0\n",
        ),
        scene(
            "spot.toml",
            "[[lights]]\ntype = \"spot\"\nposition = [0.0, 2.0, 0.0]\n",
        ),
        scene("binary.toml", [0u8, 159, 146, 150, 0xff, 0xfe].repeat(50)),
        scene(
            "types.toml",
            "[[objects]]\nshape = \"sphere\"\nradius = \"big\"\n",
        ),
        scene("types2.toml", "camera = 3\n[[objects]]\nshape = \"box\"\n"),
        scene(
            "unknown.toml",
            format!("{VALID_SCENE}colour = [1.0, 0.0, 0.0]\n"),
        ),
        scene(
            "unknown_table.toml",
            format!("{VALID_SCENE}[render]\nfast = true\n"),
        ),
        scene(
            "segments.toml",
            "[[objects]]\nshape = \"sphere\"\nsegments = 4000000000\n",
        ),
        scene(
            "nan.toml",
            "[[objects]]\nshape = \"box\"\nsize = [nan, 1.0, 1.0]\n",
        ),
        scene(
            "deep.toml",
            format!("x = {}{}\n", "[".repeat(100_000), "]".repeat(100_000)),
        ),
        // Twenty of the largest spheres: over the triangle budget, refused
        // before they are all built.
        scene(
            "spheres.toml",
            "[[objects]]\nshape = \"sphere\"\nsegments = 1024\n".repeat(20),
        ),
        // Objects whose mesh file is broken: the error names the mesh.
        Case {
            files: vec![
                (
                    "uses_broken.toml".into(),
                    b"[[objects]]\nshape = \"mesh\"\npath = \"broken.off\"\n".to_vec(),
                ),
                ("broken.off".into(), b"OFF\n3 1 0\n0 0 0\n".to_vec()),
            ],
            scene: Some("uses_broken.toml".into()),
            env: None,
            names: "broken.off".into(),
        },
        Case {
            files: vec![
                (
                    "uses_env.toml".into(),
                    format!(
                        "{}[environment]\nfile = \"sky.hdr\"\n",
                        VALID_SCENE.replace("[environment]\nuniform = [1.0, 1.0, 1.0]\n", "")
                    )
                    .into_bytes(),
                ),
                ("sky.hdr".into(), truncated(&valid_hdr)),
            ],
            scene: Some("uses_env.toml".into()),
            env: None,
            names: "sky.hdr".into(),
        },
        // OBJ.
        scene("truncated.obj", truncated(VALID_OBJ.as_bytes())),
        scene("random.obj", noise(4096, 2)),
        scene(
            "index.obj",
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99999999999\n",
        ),
        scene("nan.obj", "v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"),
        scene("inf.obj", "v inf 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 1 2\n"),
        scene("empty.obj", ""),
        scene("points.obj", "v 0 0 0\nv 1 0 0\np 1 2\nl 1 2\n"),
        // The error names the broken material library.
        naming(
            scene(
                "badmtl.obj",
                format!("mtllib broken.mtl\nusemtl m\n{VALID_OBJ}"),
            ),
            "broken.mtl",
        ),
        // PLY, ASCII and binary.
        scene("magic.ply", b"plx\nformat ascii 1.0\nend_header\n".to_vec()),
        scene("random.ply", [b"ply\n".to_vec(), noise(4096, 3)].concat()),
        scene(
            "counts.ply",
            format!(
                "{}0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
                ply_header("ascii", 3_000_000_000, 1)
            ),
        ),
        scene(
            "huge_faces.ply",
            format!(
                "{}0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
                ply_header("ascii", 3, 1 << 40)
            ),
        ),
        scene(
            "truncated_ascii.ply",
            format!("{}0 0 0\n1 0 0\n", ply_header("ascii", 3, 1)),
        ),
        scene("truncated_binary.ply", truncated(&binary_ply())),
        scene("counts_binary.ply", {
            let mut b = ply_header("binary_little_endian", 1_000_000, 1).into_bytes();
            b.extend(&binary_ply()[ply_header("binary_little_endian", 3, 1).len()..]);
            b
        }),
        scene("list.ply", {
            // A face whose list claims 0xffffffff indices.
            let mut b = ply_header("binary_little_endian", 3, 1)
                .replace("list uchar int", "list uint int")
                .into_bytes();
            b.extend(&tri);
            b.extend_from_slice(&u32::MAX.to_le_bytes());
            b.extend_from_slice(&[0; 16]);
            b
        }),
        scene("nan.ply", {
            let mut b = ply_header("binary_big_endian", 3, 1).into_bytes();
            b.extend((0..9).flat_map(|_| f32::NAN.to_be_bytes()));
            b.push(3);
            b.extend([0i32, 1, 2].iter().flat_map(|i| i.to_be_bytes()));
            b
        }),
        // glTF and GLB.
        scene("truncated.gltf", truncated(valid_gltf.as_bytes())),
        scene("random.gltf", noise(4096, 4)),
        scene(
            "types.gltf",
            valid_gltf.replace(r#""count": 3"#, r#""count": "three""#),
        ),
        scene(
            "count.gltf",
            valid_gltf.replace(r#""count": 3"#, r#""count": 4000000000"#),
        ),
        scene(
            "cycle.gltf",
            valid_gltf.replace(
                r#"[{"mesh": 0}]"#,
                r#"[{"mesh": 0, "children": [1]}, {"children": [0]}]"#,
            ),
        ),
        // The error names the missing buffer file.
        naming(
            scene(
                "external.gltf",
                valid_gltf.replace(
                    r#""uri": "data:application/octet-stream;base64,"#,
                    r#""uri": "missing.bin", "x": ""#,
                ),
            ),
            "missing.bin",
        ),
        scene(
            "magic.glb",
            [b"glTX".to_vec(), valid_glb[4..].to_vec()].concat(),
        ),
        scene("truncated.glb", truncated(&valid_glb)),
        scene("length.glb", wide_glb),
        scene(
            "random.glb",
            [b"glTF\x02\0\0\0".to_vec(), noise(4096, 5)].concat(),
        ),
        // OFF.
        scene("magic.off", "XOFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"),
        scene("truncated.off", truncated(VALID_OFF.as_bytes())),
        scene("counts.off", "OFF\n4000000000 4000000000 0\n0 0 0\n"),
        scene("random.off", [b"OFF\n".to_vec(), noise(4096, 6)].concat()),
        scene(
            "degenerate.off",
            "OFF\n3 2 0\n0 0 0\n1 0 0\n2 0 0\n3 0 1 2\n3 0 1 7\n",
        ),
        // Environments: HDR.
        env("truncated.hdr", truncated(&valid_hdr)),
        env(
            "magic.hdr",
            [b"#?RADIANCX".to_vec(), valid_hdr[10..].to_vec()].concat(),
        ),
        env("random.hdr", noise(4096, 7)),
        env(
            "huge.hdr",
            b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 100000 +X 100000\n\x02\x02\x00\x10".to_vec(),
        ),
        env(
            "big_but_allowed.hdr",
            b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 8192 +X 16384\n\x02\x02\x40\x00\x81\x00"
                .to_vec(),
        ),
        // EXR.
        env("truncated.exr", truncated(&valid_exr)),
        env(
            "magic.exr",
            [b"v/1\x02".to_vec(), valid_exr[4..].to_vec()].concat(),
        ),
        env(
            "random.exr",
            [b"\x76\x2f\x31\x01\x02\0\0\0".to_vec(), noise(4096, 8)].concat(),
        ),
        env("huge.exr", huge_exr),
        env("big_but_allowed.exr", big_but_allowed_exr),
        // Cube-face folders with one broken face.
        cube("cube_random", "right.png", noise(2048, 9)),
        cube("cube_truncated", "left.png", truncated(&png(4, 4))),
        cube("cube_huge", "top.png", png_claiming(100_000, 100_000)),
        cube("cube_big", "bottom.png", png_claiming(16_384, 8_192)),
        cube(
            "cube_jpeg",
            "front.jpg",
            [vec![0xff, 0xd8, 0xff], noise(512, 10)].concat(),
        ),
        cube("cube_hdr", "back.hdr", truncated(&hdr(4, 4))),
        cube("cube_size", "front.png", png(8, 8)),
        cube("cube_square", "back.png", png(4, 2)),
    ];
    // A mesh that is a folder, and one that never ends.
    v.push(Case {
        files: vec![("folder.obj/x".into(), Vec::new())],
        scene: Some("folder.obj".into()),
        env: None,
        names: "folder.obj".into(),
    });
    v
}

#[test]
fn hostile_files_fail_fast_with_one_line_and_no_output() {
    let dir = temp_dir("cases");
    std::fs::write(
        dir.join("broken.mtl"),
        "newmtl m\nKd 0.5 x\nmap_Kd missing.png\nNs nope\n",
    )
    .unwrap();
    std::os::unix::fs::symlink("/dev/zero", dir.join("zero.toml")).unwrap();
    std::os::unix::fs::symlink("/dev/zero", dir.join("zero.obj")).unwrap();
    std::fs::write(dir.join("out.png"), EARLIER).unwrap();
    let mut all = cases();
    for name in ["zero.toml", "zero.obj"] {
        all.push(Case {
            files: Vec::new(),
            scene: Some(name.into()),
            env: None,
            names: name.into(),
        });
    }
    for case in &all {
        for (name, bytes) in &case.files {
            let path = dir.join(name);
            std::fs::create_dir_all(path.parent().unwrap()).unwrap();
            std::fs::write(&path, bytes).unwrap();
        }
    }
    let before = names(&dir);

    let mut failures = Vec::new();
    let mut slowest = (0.0f64, String::new());
    let mut largest = (0u64, String::new());
    for case in &all {
        let mut args = vec!["render"];
        if let Some(s) = &case.scene {
            args.push(s);
        }
        if let Some(e) = &case.env {
            args.extend(["--env", e]);
        }
        args.extend(["-o", "out.png", "--width", "32", "--height", "32"]);
        let out = ssdo(&args, &dir);
        let err = out.stderr.trim_end();
        let what = format!("{args:?}");
        let mut fail = |m: String| failures.push(format!("{what}: {m}"));
        if out.success {
            fail("succeeded".into());
        }
        if err.lines().count() != 1 {
            fail(format!("stderr is not one line: {err:?}"));
        }
        if !err.contains(&case.names) {
            fail(format!("stderr does not name {}: {err:?}", case.names));
        }
        if err.contains("panicked") {
            fail(format!("panicked: {err:?}"));
        }
        if out.seconds > MAX_SECONDS {
            fail(format!("took {:.1} s", out.seconds));
        }
        if out.peak_rss_kib > MAX_RSS_KIB {
            fail(format!("peak memory {} MiB", out.peak_rss_kib / 1024));
        }
        if std::fs::read(dir.join("out.png")).unwrap() != EARLIER {
            fail("out.png was touched".into());
        }
        if names(&dir) != before {
            fail(format!("files appeared or vanished: {:?}", names(&dir)));
        }
        if out.seconds > slowest.0 {
            slowest = (out.seconds, what.clone());
        }
        if out.peak_rss_kib > largest.0 {
            largest = (out.peak_rss_kib, what.clone());
        }
    }
    eprintln!(
        "{} cases; slowest {:.2} s ({}); largest {} MiB ({})",
        all.len(),
        slowest.0,
        slowest.1,
        largest.0 / 1024,
        largest.1
    );
    assert!(
        failures.is_empty(),
        "{} of {} cases failed:\n{}",
        failures.len(),
        all.len(),
        failures.join("\n")
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
