//! Six cube faces through the cube-face loader. The input is split at each
//! `|FACE|` into the faces right, left, top, bottom, back, front (missing
//! faces repeat the last one); each face's format is sniffed from its first
//! bytes the way its file extension would be chosen (`.hdr` for `#?`, `.exr`
//! for the OpenEXR magic, `.jpg` for the JPEG marker, `.png` otherwise), so
//! that PNG, JPEG, HDR and EXR faces and the size checks between faces are
//! all reached.
#![no_main]

use libfuzzer_sys::fuzz_target;
use ssdo_fuzz::{check_environment, check_error, workdir};
use ssdo_scene::environment::CUBE_FACE_NAMES;

const SEPARATOR: &[u8] = b"|FACE|";

fn split(data: &[u8]) -> Vec<&[u8]> {
    let mut parts = Vec::new();
    let mut rest = data;
    while parts.len() < 5 {
        match rest.windows(SEPARATOR.len()).position(|w| w == SEPARATOR) {
            Some(at) => {
                parts.push(&rest[..at]);
                rest = &rest[at + SEPARATOR.len()..];
            }
            None => break,
        }
    }
    parts.push(rest);
    while parts.len() < 6 {
        parts.push(parts[parts.len() - 1]);
    }
    parts
}

fn extension(face: &[u8]) -> &'static str {
    if face.starts_with(b"#?") {
        "hdr"
    } else if face.starts_with(&[0x76, 0x2f, 0x31, 0x01]) {
        "exr"
    } else if face.starts_with(&[0xff, 0xd8]) {
        "jpg"
    } else {
        "png"
    }
}

fuzz_target!(|data: &[u8]| {
    let faces: Vec<(String, Vec<u8>)> = CUBE_FACE_NAMES
        .iter()
        .zip(split(data))
        .map(|(name, bytes)| (format!("{name}.{}", extension(bytes)), bytes.to_vec()))
        .collect();
    match ssdo_scene::fuzzing::load_cube_faces(workdir(), &faces) {
        Ok(env) => check_environment(&env),
        Err(e) => check_error(&e, None),
    }
});
