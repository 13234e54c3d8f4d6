//! Sample statistics: per-pixel running sums, the variance of a pixel mean,
//! and the image-wide relative standard error of a term.

use glam::{DVec3, Vec3};

/// Running sums of one term's samples in one pixel (f64, so that long runs
/// keep their precision).
#[derive(Debug, Clone, Copy, Default)]
pub struct Accumulator {
    sum: DVec3,
    sum_sq: DVec3,
}

impl Accumulator {
    pub fn add(&mut self, x: Vec3) {
        let x = x.as_dvec3();
        self.sum += x;
        self.sum_sq += x * x;
    }

    /// The sample mean of `n` samples.
    pub fn mean(&self, n: u32) -> Vec3 {
        (self.sum / n as f64).as_vec3()
    }

    /// The variance of the sample mean of `n` samples, per channel: the
    /// unbiased sample variance divided by `n`. Undefined (NaN) for one
    /// sample.
    pub fn variance_of_mean(&self, n: u32) -> Vec3 {
        if n < 2 {
            return Vec3::NAN;
        }
        let n = n as f64;
        let var = (self.sum_sq - self.sum * self.sum / n) / (n - 1.0);
        (var.max(DVec3::ZERO) / n).as_vec3()
    }
}

/// Relative standard error of a term over a set of pixels:
/// sqrt(mean over pixels and channels of the variance of the pixel mean)
/// divided by the mean over pixels and channels of the pixel mean. Zero when
/// the term is zero everywhere (every sample was zero), zero for no pixels,
/// NaN when the variances are undefined (one sample per pixel).
pub fn relative_standard_error<'a>(pixels: impl Iterator<Item = (Vec3, Vec3)> + 'a) -> f32 {
    let (mut sum_mean, mut sum_var, mut count) = (0.0f64, 0.0f64, 0u64);
    for (mean, variance_of_mean) in pixels {
        sum_mean += mean.as_dvec3().element_sum();
        sum_var += variance_of_mean.as_dvec3().element_sum();
        count += 3;
    }
    if count == 0 {
        return 0.0;
    }
    if sum_var.is_nan() {
        return f32::NAN;
    }
    if sum_mean <= 0.0 {
        return if sum_var > 0.0 { f32::INFINITY } else { 0.0 };
    }
    let n = count as f64;
    ((sum_var / n).sqrt() / (sum_mean / n)) as f32
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn variance_of_the_mean_of_a_known_sequence() {
        let mut a = Accumulator::default();
        for x in [1.0, 2.0, 3.0, 4.0] {
            a.add(Vec3::new(x, 2.0 * x, 5.0));
        }
        // Sample variance of 1..4 is 5/3; of the mean, 5/12.
        let v = a.variance_of_mean(4);
        assert!((v.x - 5.0 / 12.0).abs() < 1e-6);
        assert!((v.y - 4.0 * 5.0 / 12.0).abs() < 1e-6);
        assert_eq!(v.z, 0.0);
        assert_eq!(a.mean(4), Vec3::new(2.5, 5.0, 5.0));
        assert!(a.variance_of_mean(1).x.is_nan());
    }

    #[test]
    fn relative_error_definition() {
        let px = [
            (Vec3::splat(2.0), Vec3::splat(0.04)),
            (Vec3::splat(2.0), Vec3::splat(0.0)),
        ];
        let e = relative_standard_error(px.into_iter());
        assert!((e - (0.02f32).sqrt() / 2.0).abs() < 1e-6);
        assert_eq!(
            relative_standard_error([(Vec3::ZERO, Vec3::ZERO)].into_iter()),
            0.0
        );
        assert_eq!(relative_standard_error(std::iter::empty()), 0.0);
    }
}
