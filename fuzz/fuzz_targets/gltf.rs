//! glTF through the mesh loader: bytes that start with the GLB magic as a
//! `.glb`, anything else as `.gltf` JSON.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let name = if data.starts_with(b"glTF") {
        "fuzz.glb"
    } else {
        "fuzz.gltf"
    };
    ssdo_fuzz::fuzz_mesh(name, data);
});
