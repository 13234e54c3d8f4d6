//! `.ply` bytes through the mesh loader, as `load_mesh_file` would.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    ssdo_fuzz::fuzz_mesh("fuzz.ply", data);
});
