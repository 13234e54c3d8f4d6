//! The 4 x 4 interleaved sample sets shared by SSDO and SSAO.
//!
//! 16 N points of the 3-D R-sequence (Roberts' generalised golden ratio, a
//! low-discrepancy Kronecker sequence) are cut into 16 consecutive blocks of
//! N; pixel (x, y) uses block (x mod 4) + 4 (y mod 4). Each block is itself
//! a shifted Kronecker sequence, so every set is well spread, and the 16 sets
//! together are the first 16 N points: the blur over a 4 x 4 footprint sees
//! 16 N well-spread samples. Per point, (u1, u2) become a cosine-distributed
//! direction in the tangent frame and u3 the distance as a fraction of the
//! radius, ∛u3 in (0, 1]: uniform over the volume of the sampling ball, so
//! most samples reach far enough to find an occluder within r, while short
//! ones still find close senders for the bounce.
//!
//! Frame f (the `frame` setting) takes the next 16 N points of the same
//! sequence, [16 N f, 16 N (f + 1)): consecutive frames never repeat a
//! sample, and K frames together are the first 16 K N points, so temporal
//! accumulation of a still approaches one frame at K · N samples.

use glam::Vec4;

/// Number of interleaved sets (a 4 x 4 pattern).
pub const SETS: u32 = 16;

/// All sets of frame 0, set-major: set k's samples at [k N, (k + 1) N).
pub fn sample_sets(samples_per_set: u32) -> Vec<Vec4> {
    sample_sets_of_frame(samples_per_set, 0)
}

/// All sets of frame `frame`: the points [16 N frame, 16 N (frame + 1)) of
/// the sequence, set-major.
pub fn sample_sets_of_frame(samples_per_set: u32, frame: u32) -> Vec<Vec4> {
    // φ₃, the positive root of x⁴ = x + 1 (R_d uses x^(d+1) = x + 1).
    let phi: f64 = 1.220_744_084_605_759_5;
    let alpha = [1.0 / phi, 1.0 / (phi * phi), 1.0 / (phi * phi * phi)];
    // The fractional parts of α k in 64-bit fixed point: exact modular
    // arithmetic, so late frames (k up to 2^44) keep the sequence's spread,
    // which f64's α k would lose to rounding.
    let alpha_fixed = alpha.map(|a| (a * 2f64.powi(64)) as u64);
    let count = (SETS * samples_per_set) as u64;
    let first = frame as u64 * count;
    (first..first + count)
        .map(|k| {
            let u = alpha_fixed.map(|a| {
                let frac = a.wrapping_mul(k) as f64 / 2f64.powi(64);
                (0.5 + frac).fract()
            });
            let r = u[0].sqrt();
            let phi = std::f64::consts::TAU * u[1];
            let z = (1.0 - u[0]).max(0.0).sqrt();
            let lambda = (1.0 - u[2]).cbrt();
            Vec4::new(
                (r * phi.cos()) as f32,
                (r * phi.sin()) as f32,
                z as f32,
                lambda as f32,
            )
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn samples_are_unit_directions_in_the_upper_hemisphere_with_lengths_in_0_1() {
        for s in sample_sets(16) {
            assert!((s.truncate().length() - 1.0).abs() < 1e-5);
            assert!(s.z >= 0.0);
            assert!(s.w > 0.0 && s.w <= 1.0);
        }
    }

    #[test]
    fn directions_are_cosine_distributed() {
        // E[cos θ] = 2/3 and E[cos² θ] = 1/2 under the cosine density;
        // lengths ∛u have mean 3/4.
        let s = sample_sets(64);
        let n = s.len() as f32;
        let mean_z: f32 = s.iter().map(|v| v.z).sum::<f32>() / n;
        let mean_z2: f32 = s.iter().map(|v| v.z * v.z).sum::<f32>() / n;
        let mean_l: f32 = s.iter().map(|v| v.w).sum::<f32>() / n;
        assert!((mean_z - 2.0 / 3.0).abs() < 0.01, "{mean_z}");
        assert!((mean_z2 - 0.5).abs() < 0.01, "{mean_z2}");
        assert!((mean_l - 0.75).abs() < 0.01, "{mean_l}");
        // And each set on its own is roughly balanced around the normal.
        for set in s.chunks(64) {
            let m = set.iter().fold(Vec4::ZERO, |a, v| a + *v) / 64.0;
            assert!(m.x.abs() < 0.1 && m.y.abs() < 0.1, "{m}");
        }
    }

    #[test]
    fn frames_continue_the_sequence_without_repeating_a_sample() {
        // Frames 0 and 1 at N are frame 0 at 2 N cut in two.
        let both = sample_sets(16);
        let (a, b) = (sample_sets_of_frame(8, 0), sample_sets_of_frame(8, 1));
        assert_eq!(a.len() + b.len(), both.len());
        for (x, y) in a.iter().chain(&b).zip(&both) {
            assert!((*x - *y).abs().max_element() < 1e-6, "{x} vs {y}");
        }
        assert!(a.iter().zip(&b).all(|(x, y)| x != y));
        // A late frame is still cosine distributed (no precision loss).
        let late = sample_sets_of_frame(64, 3_000_000_000);
        let n = late.len() as f32;
        let mean_z: f32 = late.iter().map(|v| v.z).sum::<f32>() / n;
        assert!((mean_z - 2.0 / 3.0).abs() < 0.01, "{mean_z}");
    }
}
