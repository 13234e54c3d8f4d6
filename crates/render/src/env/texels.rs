//! The CPU half of an environment's upload: the source box-filtered to the
//! size the GPU gets, as half floats, and the order-2 SH projected from the
//! same filtered rows while they are in cache, in one pass over the source
//! texels shared among the CPU's threads.
//!
//! The SH comes from the filtered texels rather than the full-resolution
//! source: a box filter of a few texels leaves an order-2 projection (whose
//! finest band spans a quarter turn) all but unchanged, and the projection
//! then reads a quarter or less of the texels.

use ssdo_scene::environment::{CubeProjection, PanoramaProjection, ShSums};
use ssdo_scene::{HdrImage, IrradianceSh};

/// RGBA16F texels ready for upload, and the SH irradiance of what they hold.
pub struct Prepared {
    pub texels: Vec<[u16; 4]>,
    pub irradiance: IrradianceSh,
}

/// A panorama as `width` x `height` half-float texels, each the mean of the
/// `k` x `k` square of source texels it covers (k = 1: a plain conversion),
/// with the SH of the result.
pub fn prepare_panorama(img: &HdrImage, k: u32, width: u32, height: u32) -> Prepared {
    let projection = PanoramaProjection::new(width, height);
    let w = width as usize;
    let rows_per_band = projection.band_rows();
    let mut texels = vec![[0u16; 4]; w * height as usize];
    let mut bands: Vec<(usize, &mut [[u16; 4]])> =
        texels.chunks_mut(rows_per_band * w).enumerate().collect();
    let sums = in_parallel(&mut bands, |(band, out), filtered: &mut Vec<[f32; 3]>| {
        filtered.resize(out.len(), [0.0; 3]);
        box_filter_rows(img, k as usize, w, *band * rows_per_band, filtered);
        to_halves(filtered, out);
        projection.band(*band, filtered)
    });
    Prepared {
        texels,
        irradiance: sums.irradiance(),
    }
}

/// Six square faces as `size`-sided half-float faces, layer after layer,
/// each texel the mean of the k x k square of source texels it covers
/// (k = source / size; see `face_size_for_faces`), with the SH of the
/// result.
pub fn prepare_faces(faces: &[HdrImage; 6], size: u32) -> Prepared {
    let n = size as usize;
    let k = (faces[0].width / size) as usize;
    let projection = CubeProjection::new(size);
    let rows_per_band = projection.band_rows();
    let mut texels = vec![[0u16; 4]; 6 * n * n];
    // Band b of every face together: the SH of a band reads all six.
    let mut per_face: Vec<_> = texels
        .chunks_mut(n * n)
        .map(|face| face.chunks_mut(rows_per_band * n))
        .collect();
    let mut bands: Vec<(usize, Vec<&mut [[u16; 4]]>)> = (0..projection.bands())
        .map(|band| {
            (
                band,
                per_face.iter_mut().filter_map(Iterator::next).collect(),
            )
        })
        .collect();
    let sums = in_parallel(
        &mut bands,
        |(band, outs), filtered: &mut [Vec<[f32; 3]>; 6]| {
            for ((face, out), rows) in faces.iter().zip(outs.iter_mut()).zip(filtered.iter_mut()) {
                rows.resize(out.len(), [0.0; 3]);
                box_filter_rows(face, k, n, *band * rows_per_band, rows);
                to_halves(rows, out);
            }
            projection.band(*band, std::array::from_fn(|f| filtered[f].as_slice()))
        },
    );
    Prepared {
        texels,
        irradiance: sums.irradiance(),
    }
}

/// Runs `work` on every item on all of the CPU's threads, each thread
/// taking the next item when done with one (so that a thread the system
/// holds back leaves the others more, not its share undone), each with its
/// own scratch `S`; adds up the sums.
fn in_parallel<T: Send, S: Default>(
    items: &mut [T],
    work: impl Fn(&mut T, &mut S) -> ShSums + Sync,
) -> ShSums {
    let threads = std::thread::available_parallelism()
        .map_or(1, |t| t.get())
        .min(items.len());
    let next = std::sync::Mutex::new(items.iter_mut());
    let (work, next) = (&work, &next);
    std::thread::scope(|scope| {
        let runs: Vec<_> = (0..threads)
            .map(|_| {
                scope.spawn(move || {
                    let mut scratch = S::default();
                    let mut sums = ShSums::ZERO;
                    loop {
                        let item = next.lock().unwrap_or_else(|e| e.into_inner()).next();
                        let Some(item) = item else {
                            return sums;
                        };
                        sums = sums + work(item, &mut scratch);
                    }
                })
            })
            .collect();
        runs.into_iter()
            .map(|run| run.join().unwrap_or_else(|e| std::panic::resume_unwind(e)))
            .fold(ShSums::ZERO, |a, b| a + b)
    })
}

/// Rows `first` on of `img` box-filtered by `k`, `width` texels a row, into
/// `out` (as many rows as it holds). Where k does not divide the source,
/// its last columns and rows (fewer than k) are left out.
fn box_filter_rows(img: &HdrImage, k: usize, width: usize, first: usize, out: &mut [[f32; 3]]) {
    // The common factors with the square's width known to the compiler,
    // which then unrolls and vectorises the sums.
    match k {
        1 => {
            let src_w = img.width as usize;
            for (i, row) in out.chunks_exact_mut(width).enumerate() {
                let y = first + i;
                row.copy_from_slice(&img.pixels[y * src_w..y * src_w + width]);
            }
        }
        2 => box_filter_rows_by::<2>(img, width, first, out),
        3 => box_filter_rows_by::<3>(img, width, first, out),
        4 => box_filter_rows_by::<4>(img, width, first, out),
        _ => box_filter_rows_by_any(img, k, width, first, out),
    }
}

fn box_filter_rows_by<const K: usize>(
    img: &HdrImage,
    width: usize,
    first: usize,
    out: &mut [[f32; 3]],
) {
    let src_w = img.width as usize;
    let scale = 1.0 / (K * K) as f32;
    for (i, row) in out.chunks_exact_mut(width).enumerate() {
        let y = first + i;
        row.fill([0.0; 3]);
        for sy in y * K..(y + 1) * K {
            let src = img.pixels[sy * src_w..sy * src_w + width * K].as_flattened();
            for (sum, square) in row.iter_mut().zip(src.chunks_exact(3 * K)) {
                for p in square.chunks_exact(3) {
                    sum[0] += p[0];
                    sum[1] += p[1];
                    sum[2] += p[2];
                }
            }
        }
        for sum in row {
            *sum = sum.map(|c| c * scale);
        }
    }
}

fn box_filter_rows_by_any(
    img: &HdrImage,
    k: usize,
    width: usize,
    first: usize,
    out: &mut [[f32; 3]],
) {
    let src_w = img.width as usize;
    let scale = 1.0 / (k * k) as f32;
    for (i, row) in out.chunks_exact_mut(width).enumerate() {
        let y = first + i;
        row.fill([0.0; 3]);
        for sy in y * k..(y + 1) * k {
            let src = &img.pixels[sy * src_w..sy * src_w + width * k];
            for (sum, square) in row.iter_mut().zip(src.chunks_exact(k)) {
                for p in square {
                    sum[0] += p[0];
                    sum[1] += p[1];
                    sum[2] += p[2];
                }
            }
        }
        for sum in row {
            *sum = sum.map(|c| c * scale);
        }
    }
}

fn to_halves(rgb: &[[f32; 3]], out: &mut [[u16; 4]]) {
    for (h, p) in out.iter_mut().zip(rgb) {
        *h = [p[0], p[1], p[2], 1.0].map(f32_to_f16);
    }
}

/// The IEEE half float nearest to `v` (ties to even), as its bits. Radiance
/// above the largest half (65504) is held at it rather than made infinite.
/// Written without branches on the value (the compiler turns the choices
/// into selects): it runs for every channel of every texel uploaded.
pub fn f32_to_f16(v: f32) -> u16 {
    let bits = v.to_bits();
    let sign = ((bits >> 16) & 0x8000) as u16;
    // `min` returns 65504 for NaN, which is told apart at the end.
    let a = f32::from_bits(bits & 0x7fff_ffff).min(65504.0);
    let a_bits = a.to_bits();
    // Normal halves: rebias the exponent and round the 13 dropped mantissa
    // bits to nearest, ties to the even result (a carry steps the exponent,
    // as it should).
    let odd = (a_bits >> 13) & 1;
    let normal = a_bits
        .wrapping_sub((127 - 15) << 23)
        .wrapping_add(0xfff + odd)
        >> 13;
    // Subnormals (and zero), below 2^-14: adding ½ leaves a's multiple of
    // 2^-24, rounded to nearest even, in the low mantissa bits.
    let subnormal = (a + 0.5).to_bits().wrapping_sub(0.5f32.to_bits());
    let h = if a_bits < (113 << 23) {
        subnormal
    } else {
        normal
    };
    let h = if v.is_nan() { 0x7e00 } else { h };
    sign | h as u16
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_box_size_takes_the_mean_of_its_square() {
        // 23 x 17 texels of distinct values; each k's output texel against
        // the mean of its k x k square summed here.
        let (w, h) = (23u32, 17u32);
        let img = HdrImage::new(
            w,
            h,
            (0..w * h)
                .map(|i| [i as f32, (i % 7) as f32, 0.5 * (i / w) as f32])
                .collect(),
        );
        for k in 1..=5usize {
            let (ow, oh) = (w as usize / k, h as usize / k);
            let mut out = vec![[0.0f32; 3]; ow * (oh - 1)];
            box_filter_rows(&img, k, ow, 1, &mut out);
            for y in 0..oh - 1 {
                for x in 0..ow {
                    let mut want = [0.0f64; 3];
                    for sy in (y + 1) * k..(y + 2) * k {
                        for sx in x * k..(x + 1) * k {
                            let p = img.pixels[sy * w as usize + sx];
                            for c in 0..3 {
                                want[c] += f64::from(p[c]) / (k * k) as f64;
                            }
                        }
                    }
                    let got = out[y * ow + x];
                    for c in 0..3 {
                        assert!(
                            (f64::from(got[c]) - want[c]).abs() < 1e-4 * (1.0 + want[c]),
                            "k {k}, ({x}, {y}): {got:?} vs {want:?}"
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn every_half_and_every_midpoint_between_two_rounds_as_ieee_says() {
        // Each finite half converts back to itself; a value halfway between
        // two neighbours goes to the one with the even mantissa, and a value
        // just either side of the midpoint to the nearer one.
        for h in 0u16..0x7c00 {
            for sign in [0u16, 0x8000] {
                let v = f16_to_f32(h | sign);
                assert_eq!(f32_to_f16(v), h | sign, "{v}");
            }
            if h + 1 < 0x7c00 {
                let (lo, hi) = (f16_to_f32(h), f16_to_f32(h + 1));
                let mid = 0.5 * (lo + hi);
                let even = if h & 1 == 0 { h } else { h + 1 };
                assert_eq!(f32_to_f16(mid), even, "{mid}");
                assert_eq!(f32_to_f16(mid.next_down()), h, "{mid}");
                assert_eq!(f32_to_f16(mid.next_up()), h + 1, "{mid}");
            }
        }
        assert_eq!(f32_to_f16(f32::INFINITY), 0x7bff);
        assert_eq!(f32_to_f16(f32::NEG_INFINITY), 0xfbff);
        assert_eq!(f32_to_f16(65519.0), 0x7bff);
        assert_eq!(f32_to_f16(f32::NAN) & 0x7fff, 0x7e00);
    }

    fn f16_to_f32(h: u16) -> f32 {
        let sign = if h & 0x8000 != 0 { -1.0 } else { 1.0 };
        let e = i32::from((h >> 10) & 0x1f);
        let m = f32::from(h & 0x3ff);
        sign * match e {
            0 => m * 2f32.powi(-24),
            31 => f32::INFINITY,
            _ => (1.0 + m / 1024.0) * 2f32.powi(e - 15),
        }
    }

    #[test]
    fn box_filtering_averages_whole_squares() {
        let img = HdrImage::new(
            4,
            2,
            (0..8).map(|i| [i as f32, 1.0, 2.0 * i as f32]).collect(),
        );
        let same = prepare_panorama(&img, 1, 4, 2).texels;
        assert_eq!(
            same[5],
            [
                f32_to_f16(5.0),
                f32_to_f16(1.0),
                f32_to_f16(10.0),
                f32_to_f16(1.0)
            ]
        );
        let down = prepare_panorama(&img, 2, 2, 1).texels;
        // Texels 0, 1, 4, 5 and 2, 3, 6, 7.
        assert_eq!(down[0][0], f32_to_f16(2.5));
        assert_eq!(down[1][0], f32_to_f16(4.5));
        assert_eq!(down[1][2], f32_to_f16(9.0));
    }

    #[test]
    fn half_floats_round_to_nearest() {
        for (v, h) in [
            (0.0, 0x0000),
            (1.0, 0x3c00),
            (0.5, 0x3800),
            (-2.0, 0xc000),
            (65504.0, 0x7bff),
            (1e9, 0x7bff),
            (2f32.powi(-24), 0x0001),
            (2f32.powi(-14), 0x0400),
            (0.1, 0x2e66),
            // Halfway between 1 and the next half: ties to even (1).
            (1.0 + 2f32.powi(-11), 0x3c00),
            (1.0 + 3.0 * 2f32.powi(-11), 0x3c02),
        ] {
            assert_eq!(f32_to_f16(v), h, "{v}");
        }
        let mut x = 1.0e-6f32;
        while x < 6.0e4 {
            let back = f16_to_f32(f32_to_f16(x));
            let tolerance = (x * 2f32.powi(-11)).max(2f32.powi(-25));
            assert!((back - x).abs() <= tolerance, "{x} -> {back}");
            x *= 1.037;
        }
    }
}
