//! Random numbers and direction sampling: a small PCG32 generator seeded per
//! pixel, the cosine-weighted hemisphere and an orthonormal frame around a
//! normal.

use std::f32::consts::TAU;

use glam::Vec3;

/// SplitMix64's output function: a fast 64-bit mixer, used to turn
/// `(seed, pixel index)` into independent generator states.
pub fn splitmix64(x: u64) -> u64 {
    let mut z = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// PCG32 (O'Neill's `pcg32_random_r`: 64-bit LCG state, XSH-RR output).
#[derive(Debug, Clone)]
pub struct Pcg32 {
    state: u64,
    inc: u64,
}

impl Pcg32 {
    const MULTIPLIER: u64 = 6_364_136_223_846_793_005;

    /// The reference seeding of `pcg32_srandom_r`.
    pub fn new(init_state: u64, stream: u64) -> Self {
        let mut rng = Pcg32 {
            state: 0,
            inc: (stream << 1) | 1,
        };
        rng.next_u32();
        rng.state = rng.state.wrapping_add(init_state);
        rng.next_u32();
        rng
    }

    /// The generator of one pixel: a function of `(seed, pixel)` only, so an
    /// image does not depend on which thread shades which pixel.
    pub fn for_pixel(seed: u64, pixel: u64) -> Self {
        let key = splitmix64(seed ^ splitmix64(pixel));
        Pcg32::new(key, splitmix64(key ^ 0x5851_F42D_4C95_7F2D))
    }

    pub fn next_u32(&mut self) -> u32 {
        let old = self.state;
        self.state = old.wrapping_mul(Self::MULTIPLIER).wrapping_add(self.inc);
        let xorshifted = (((old >> 18) ^ old) >> 27) as u32;
        let rot = (old >> 59) as u32;
        xorshifted.rotate_right(rot)
    }

    /// Uniform in [0, 1), 24 bits of resolution.
    pub fn next_f32(&mut self) -> f32 {
        (self.next_u32() >> 8) as f32 * (1.0 / 16_777_216.0)
    }
}

/// A cosine-distributed direction around +Z (pdf = cos θ / π), from two
/// uniform numbers in [0, 1), by Malley's method: a uniform point on the unit
/// disk lifted onto the hemisphere.
pub fn cosine_hemisphere(u1: f32, u2: f32) -> Vec3 {
    let r = u1.sqrt();
    let phi = TAU * u2;
    let (s, c) = phi.sin_cos();
    Vec3::new(r * c, r * s, (1.0 - u1).max(0.0).sqrt())
}

/// An orthonormal basis (t, b, n) with n the given unit normal, by Duff et
/// al., "Building an Orthonormal Basis, Revisited" (JCGT 2017).
#[derive(Debug, Clone, Copy)]
pub struct Frame {
    pub t: Vec3,
    pub b: Vec3,
    pub n: Vec3,
}

impl Frame {
    pub fn from_normal(n: Vec3) -> Self {
        let sign = 1.0f32.copysign(n.z);
        let a = -1.0 / (sign + n.z);
        let b = n.x * n.y * a;
        Frame {
            t: Vec3::new(1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x),
            b: Vec3::new(b, sign + n.y * n.y * a, -n.y),
            n,
        }
    }

    /// Local (x, y, z) with z along the normal, to world space.
    pub fn to_world(&self, v: Vec3) -> Vec3 {
        self.t * v.x + self.b * v.y + self.n * v.z
    }
}

/// A cosine-distributed direction around the unit normal `n`, from two
/// uniform numbers in [0, 1).
pub fn cosine_direction(n: Vec3, u: [f32; 2]) -> Vec3 {
    Frame::from_normal(n).to_world(cosine_hemisphere(u[0], u[1]))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pcg32_matches_the_reference_sequence() {
        // pcg32-global-demo with seed 42, stream 54.
        let mut rng = Pcg32::new(42, 54);
        let expected = [
            0xa15c_02b7,
            0x7b47_f409,
            0xba1d_3330,
            0x83d2_f293,
            0xbfa4_784b,
            0xcbed_606e,
        ];
        for e in expected {
            assert_eq!(rng.next_u32(), e);
        }
    }

    #[test]
    fn pixel_generators_differ_and_repeat() {
        let a: Vec<u32> = {
            let mut r = Pcg32::for_pixel(7, 3);
            (0..4).map(|_| r.next_u32()).collect()
        };
        let b: Vec<u32> = {
            let mut r = Pcg32::for_pixel(7, 3);
            (0..4).map(|_| r.next_u32()).collect()
        };
        let c: Vec<u32> = {
            let mut r = Pcg32::for_pixel(7, 4);
            (0..4).map(|_| r.next_u32()).collect()
        };
        assert_eq!(a, b);
        assert_ne!(a, c);
    }

    #[test]
    fn frames_are_orthonormal_for_any_normal() {
        let mut rng = Pcg32::new(1, 2);
        let mut normals = vec![Vec3::Z, -Vec3::Z, Vec3::X, -Vec3::Y];
        for _ in 0..200 {
            let v = Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()) * 2.0 - 1.0;
            if v.length() > 1e-3 {
                normals.push(v.normalize());
            }
        }
        for n in normals {
            let f = Frame::from_normal(n);
            for (a, b) in [(f.t, f.b), (f.b, f.n), (f.t, f.n)] {
                assert!(a.dot(b).abs() < 1e-5, "{n}");
            }
            for v in [f.t, f.b, f.n] {
                assert!((v.length() - 1.0).abs() < 1e-5, "{n}");
            }
            assert!((f.t.cross(f.b) - f.n).length() < 1e-5, "handedness at {n}");
        }
    }

    #[test]
    fn cosine_samples_have_the_cosine_moments() {
        // For pdf cos θ / π: E[cos θ] = 2/3, E[cos² θ] = 1/2, and the
        // tangential components average to zero.
        let mut rng = Pcg32::new(3, 4);
        let n = 200_000;
        let (mut m1, mut m2, mut mx) = (0.0f64, 0.0f64, 0.0f64);
        for _ in 0..n {
            let d = cosine_hemisphere(rng.next_f32(), rng.next_f32());
            assert!(d.z >= 0.0 && (d.length() - 1.0).abs() < 1e-5);
            m1 += d.z as f64;
            m2 += (d.z * d.z) as f64;
            mx += d.x as f64;
        }
        let n = n as f64;
        assert!((m1 / n - 2.0 / 3.0).abs() < 3e-3, "{}", m1 / n);
        assert!((m2 / n - 0.5).abs() < 3e-3, "{}", m2 / n);
        assert!((mx / n).abs() < 5e-3);
    }
}
