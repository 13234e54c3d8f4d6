//! `.exr` bytes through the panorama decoder, as `load_environment` would.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    ssdo_fuzz::fuzz_panorama("fuzz.exr", data);
});
