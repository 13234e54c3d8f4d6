//! The closed-form wall bounce: a floor (y = 0, albedo ρ_f) beside an
//! infinite vertical wall (x = 0, albedo ρ_w) under a uniform sky of
//! radiance 1, full visibility.
//!
//! Every wall point Q sees the sky over exactly the upper half of its
//! hemisphere (the infinite floor hides the lower half, symmetric about the
//! normal), so its cosine-weighted sky fraction is 1/2 and it sends
//! L_o = ρ_w/2. A floor point P at any distance d from the foot sees the
//! wall over exactly the half of its hemisphere facing it, also 1/2 of the
//! cosine-weighted measure. Hence, at every distance:
//!   direct(P)   = ρ_f · 1/2
//!   indirect(P) = ρ_f · 1/2 · ρ_w/2 = ρ_f ρ_w / 4.
//!
//! Truncation. The planes are finite: floor [-F, F]² (F = 2·10⁴), wall
//! z in [-W, W], y in [0, H] (W = H = 10⁴). With μ the cosine-weighted
//! measure at P divided by π (μ(hemisphere) = 1):
//! - Wall directions of P that miss the finite wall, of measure m_P: a
//!   direction (x, y, z) (|x| its component towards the wall) meets the
//!   wall's plane at height d y/|x| and side offset d z/|x|, so it misses
//!   only where |x| < d y/H (projected area ≤ (d/H)·π/2 of the unit disk)
//!   or |x| < d |z|/W (two sectors of angle atan(d/W)):
//!   m_P ≤ d/(2H) + atan(d/W)/π. They would have carried sky (for `direct`)
//!   or ρ_w/2 (for `indirect`): relative deficit ≤ 2 m_P for both terms.
//! - Extra sky at a wall point Q = (0, y, z) through the floor's edge: the
//!   floor covers every point within F - |z| of Q's foot, so Q's downward
//!   directions escape only where |y_dir| < k = y/(F - W); that strip has
//!   cosine-weighted measure ≤ 2k/π. So L_o(Q) ≤ ρ_w (1/2 + 2y/(π(F - W))),
//!   and the excess of `indirect` is ≤ ρ_f ρ_w · 2/(π(F - W)) ∫ y dμ over
//!   the wall. With dμ = y d dA/(π R⁴), R² = d² + y² + z², in polar
//!   coordinates over the half-disk of radius ρ_m = √(H² + W²):
//!   ∫ y dμ ≤ (d/4) ln(1 + ρ_m²/d²). Relative excess
//!   ≤ 2 d ln(1 + ρ_m²/d²) / (π (F - W)).
//!
//! At d = 1.5 (the worst of the tested points): deficit ≤ 0.025 % for both
//! terms, excess of `indirect` ≤ 0.175 %; so both are within 0.2 % of the
//! closed form. `direct` has no excess (P's own sky does not depend on the
//! floor).
//!
//! The secondary rays start 1e-5 of the scene's size (0.57 here) off their
//! surface along its normal; on flat planes that moves P up and Q out along
//! their normals, which changes neither which directions the planes cover
//! (P's directions still all meet the wall above the floor, Q's downward
//! ones the floor) nor, beyond rounding, the bounds above.
//!
//! Noise. With a uniform sky a sample of `indirect` is ρ_f ρ_w times a
//! Bernoulli(1/4) variable, a relative standard error of √(3/N); 400 000
//! samples give 0.27 %, `direct` (Bernoulli(1/2)) 0.16 %. The tolerance,
//! 1 %, is then over three standard errors plus the truncation.

mod common;

use std::f32::consts::FRAC_PI_2;

use common::*;
use glam::{Mat4, Vec3};
use ssdo_reference::{PixelEstimate, ReferenceSettings, Visibility};
use ssdo_scene::{Environment, primitives};

const FLOOR_HALF: f32 = 2.0e4;
const WALL_HEIGHT: f32 = 1.0e4;
const WALL_HALF_WIDTH: f32 = 1.0e4;
const SPP: u32 = 400_000;

fn check(value: Vec3, variance: Vec3, expected: Vec3, what: &str) {
    for c in 0..3 {
        let (v, e) = (value[c], expected[c]);
        let standard_error = variance[c].sqrt() / v;
        assert!(
            standard_error <= 0.003,
            "{what}, channel {c}: relative standard error {standard_error:.4} above 0.3 %"
        );
        let rel = (v - e).abs() / e;
        assert!(
            rel <= 0.01,
            "{what}, channel {c}: {v} vs the closed form {e} (relative error {rel:.4}, \
             standard error {standard_error:.4})"
        );
    }
}

#[test]
fn the_wall_bounces_a_quarter_of_its_albedo_at_every_distance() {
    let (rho_f, rho_w) = (Vec3::splat(0.8), Vec3::new(0.9, 0.5, 0.2));
    let floor = object(
        primitives::plane(2.0 * FLOOR_HALF, 2.0 * FLOOR_HALF),
        Mat4::IDENTITY,
        rho_f,
    );
    // The XZ plane turned about Z onto x = 0 (its width becomes the height),
    // then lifted to stand on the floor.
    let wall = object(
        primitives::plane(WALL_HEIGHT, 2.0 * WALL_HALF_WIDTH),
        Mat4::from_translation(Vec3::Y * (WALL_HEIGHT * 0.5)) * Mat4::from_rotation_z(FRAC_PI_2),
        rho_w,
    );
    let s = scene(vec![floor, wall], Environment::uniform(Vec3::ONE), vec![]);
    let distances = [0.1f32, 0.5, 1.5];
    let estimates: Vec<PixelEstimate> = std::thread::scope(|threads| {
        let jobs: Vec<_> = distances
            .iter()
            .enumerate()
            .map(|(i, &d)| {
                let s = &s;
                // A seed per point: independent errors.
                let settings = ReferenceSettings {
                    seed: 10 + i as u64,
                    ..settings(SPP, Visibility::Full, 0.5)
                };
                threads.spawn(move || {
                    shade_point(s, looking_down_at(Vec3::new(d, 0.0, 0.0), 1.0), &settings)
                })
            })
            .collect();
        jobs.into_iter().map(|j| j.join().unwrap()).collect()
    });
    for (d, p) in distances.iter().zip(&estimates) {
        assert!(p.geometry && p.light == Vec3::ZERO);
        eprintln!(
            "d = {d}: direct {} indirect {} (closed forms {} and {})",
            p.direct,
            p.indirect,
            rho_f / 2.0,
            rho_f * rho_w / 4.0
        );
        check(
            p.direct,
            p.variance.direct,
            rho_f / 2.0,
            &format!("direct at {d} from the foot"),
        );
        check(
            p.indirect,
            p.variance.indirect,
            rho_f * rho_w / 4.0,
            &format!("indirect at {d} from the foot"),
        );
    }
}
