//! Watertight ray/triangle intersection (Woop, Benthin and Wald 2013,
//! "Watertight Ray/Triangle Intersection", JCGT 2(1)), two-sided.
//!
//! The ray is turned into the +Z axis of a sheared frame: its largest
//! direction component becomes Z, and a shear maps the direction onto
//! (0, 0, 1). The corners are translated to the ray origin and sheared the
//! same way; the hit test is then a 2-D test of the origin against the
//! projected triangle, by three edge functions of its corners. Each edge
//! function depends only on the two corners of its edge, computed from the
//! corners alone, so the two triangles sharing an edge compute the same
//! value with opposite signs: a ray cannot pass between them. A ray exactly
//! on an edge (an edge function of 0) has the edge function recomputed in
//! double precision, where the product of two floats is exact and the sign
//! therefore right.
//!
//! Two-sided, as the rasteriser draws without culling: the origin is inside
//! when the three edge functions have the same sign, either sign.
//!
//! The triangle's corners must be stored as they are (not as a corner and two
//! edges), so that triangles sharing a corner see exactly the same point.

use glam::Vec3;

/// A ray prepared once for testing against many triangles: the axes of the
/// sheared frame and the shear.
#[derive(Debug, Clone, Copy)]
pub(crate) struct ShearedRay {
    origin: Vec3,
    /// The axes that become X, Y and Z: Z the largest component of the
    /// direction, X and Y the next two in order, swapped where the Z
    /// component is negative so that the frame keeps its handedness.
    kx: usize,
    ky: usize,
    kz: usize,
    /// Shear of X and Y along Z, and the scale of Z: d_x/d_z, d_y/d_z and
    /// 1/d_z.
    sx: f32,
    sy: f32,
    sz: f32,
}

impl ShearedRay {
    /// `dir` must be non-zero and finite.
    #[inline(always)]
    pub fn new(origin: Vec3, dir: Vec3) -> ShearedRay {
        let a = dir.abs();
        let kz = if a.x >= a.y && a.x >= a.z {
            0
        } else if a.y >= a.z {
            1
        } else {
            2
        };
        let (mut kx, mut ky) = ((kz + 1) % 3, (kz + 2) % 3);
        if dir[kz] < 0.0 {
            std::mem::swap(&mut kx, &mut ky);
        }
        ShearedRay {
            origin,
            kx,
            ky,
            kz,
            sx: dir[kx] / dir[kz],
            sy: dir[ky] / dir[kz],
            sz: 1.0 / dir[kz],
        }
    }

    /// The hit of the triangle (`v0`, `v1`, `v2`) with `t` in
    /// `(t_min, t_max)`: `(t, b1, b2)` with the hit at
    /// `v0 + b1 (v1 - v0) + b2 (v2 - v0)`. `t` is a distance when the
    /// direction was unit length.
    #[inline(always)]
    pub fn intersect(
        &self,
        [v0, v1, v2]: &[Vec3; 3],
        t_min: f32,
        t_max: f32,
    ) -> Option<(f32, f32, f32)> {
        let (a, b, c) = (*v0 - self.origin, *v1 - self.origin, *v2 - self.origin);
        let (kx, ky, kz) = (self.kx, self.ky, self.kz);
        let (ax, ay) = (a[kx] - self.sx * a[kz], a[ky] - self.sy * a[kz]);
        let (bx, by) = (b[kx] - self.sx * b[kz], b[ky] - self.sy * b[kz]);
        let (cx, cy) = (c[kx] - self.sx * c[kz], c[ky] - self.sy * c[kz]);
        // Edge functions, each the weight of the corner opposite its edge.
        let mut u = cx * by - cy * bx;
        let mut v = ax * cy - ay * cx;
        let mut w = bx * ay - by * ax;
        if u == 0.0 || v == 0.0 || w == 0.0 {
            let edge = |px: f32, py: f32, qx: f32, qy: f32| {
                (px as f64 * qy as f64 - py as f64 * qx as f64) as f32
            };
            u = edge(cx, cy, bx, by);
            v = edge(ax, ay, cx, cy);
            w = edge(bx, by, ax, ay);
        }
        if (u < 0.0 || v < 0.0 || w < 0.0) && (u > 0.0 || v > 0.0 || w > 0.0) {
            return None;
        }
        let det = u + v + w;
        if det == 0.0 || !det.is_finite() {
            return None;
        }
        let (az, bz, cz) = (self.sz * a[kz], self.sz * b[kz], self.sz * c[kz]);
        let t = (u * az + v * bz + w * cz) / det;
        (t > t_min && t < t_max).then(|| (t, v / det, w / det))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TRI: [Vec3; 3] = [
        Vec3::new(0.0, 0.0, 0.0),
        Vec3::new(2.0, 0.0, 0.0),
        Vec3::new(0.0, 2.0, 0.0),
    ];

    #[test]
    fn hits_from_both_sides_with_distance_and_barycentrics() {
        for (z, dir) in [(3.0, -Vec3::Z), (-3.0, Vec3::Z)] {
            let ray = ShearedRay::new(Vec3::new(0.5, 0.25, z), dir);
            let (t, b1, b2) = ray.intersect(&TRI, 0.0, f32::INFINITY).unwrap();
            assert!((t - 3.0).abs() < 1e-6);
            assert!((b1 - 0.25).abs() < 1e-6 && (b2 - 0.125).abs() < 1e-6);
        }
    }

    #[test]
    fn misses_outside_and_beyond_the_range() {
        let ray = ShearedRay::new(Vec3::new(1.5, 1.5, 3.0), -Vec3::Z);
        assert!(ray.intersect(&TRI, 0.0, f32::INFINITY).is_none());
        let ray = ShearedRay::new(Vec3::new(0.5, 0.5, 3.0), -Vec3::Z);
        assert!(ray.intersect(&TRI, 0.0, 2.5).is_none());
        assert!(ray.intersect(&TRI, 3.5, f32::INFINITY).is_none());
        let behind = ShearedRay::new(Vec3::new(0.5, 0.5, 3.0), Vec3::Z);
        assert!(behind.intersect(&TRI, 0.0, f32::INFINITY).is_none());
    }

    #[test]
    fn a_ray_at_a_shared_edge_hits_one_of_the_triangles() {
        let other = [TRI[1], Vec3::new(2.0, 2.0, 0.0), TRI[2]];
        let corner = [TRI[0], TRI[2], Vec3::new(-2.0, 0.0, 0.0)];
        for p in [
            Vec3::new(1.0, 1.0, 0.0),
            Vec3::new(0.3, 1.7, 0.0),
            Vec3::new(0.0, 1.1, 0.0),
        ] {
            for o in [Vec3::new(0.1, 0.2, 3.0), Vec3::new(-1.3, 0.7, -2.0)] {
                let dir = (p - o).normalize();
                let ray = ShearedRay::new(o, dir);
                let hits = [&TRI, &other, &corner]
                    .iter()
                    .filter(|t| ray.intersect(t, 0.0, f32::INFINITY).is_some())
                    .count();
                assert!(hits >= 1, "{p} from {o}");
            }
        }
    }
}
