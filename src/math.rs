//! Elementary functions that give the same bits on every platform.
//!
//! `f64::exp` is the platform's libm: glibc natively, a slow software port in wasm (a third
//! of the course model's run time there). This is fdlibm's `__ieee754_exp` — the algorithm
//! behind musl's, Rust's wasm libm's and V8's `Math.exp` — written out, so native and wasm
//! runs agree bit for bit and the browser's plain-JS comparison does too. Error < 1 ulp.

/// The larger of `x` and `y`: `x` on a tie and when `y` is NaN, as `f64::max` (for an `x`
/// that is not NaN). In wasm `f64::max` is a call to `fmax` (the instruction `f64.max` would
/// propagate NaN); this compare-and-select is inlined. Hot loops and per-row folds use it.
#[inline(always)]
pub fn larger(x: f64, y: f64) -> f64 {
    if y > x { y } else { x }
}

/// The smaller of `x` and `y`: `x` on a tie and when `y` is NaN (see [`larger`]).
#[inline(always)]
pub fn smaller(x: f64, y: f64) -> f64 {
    if y < x { y } else { x }
}

/// e^x (fdlibm: reduction by k·ln 2 in two parts, a degree-5 Remez rational on
/// [−ln2/2, ln2/2], the exponent added to the bits).
#[allow(clippy::approx_constant, clippy::excessive_precision)] // fdlibm's constants, digit for digit
pub fn exp(x: f64) -> f64 {
    const LN2_HI: f64 = 6.93147180369123816490e-01; // 0x3fe62e42_fee00000: k·LN2_HI is exact
    const LN2_LO: f64 = 1.90821492927058770002e-10; // 0x3dea39ef_35793c76
    const INV_LN2: f64 = 1.44269504088896338700e+00;
    const OVERFLOW: f64 = 7.09782712893383973096e+02;
    const UNDERFLOW: f64 = -7.45133219101941108420e+02;
    const P: [f64; 5] = [
        1.66666666666666019037e-01,
        -2.77777777770155933842e-03,
        6.61375632143793436117e-05,
        -1.65339022054652515390e-06,
        4.13813679705723846039e-08,
    ];
    let high = (x.to_bits() >> 32) as u32 & 0x7fff_ffff;
    let negative = x.is_sign_negative();
    if high >= 0x4086_2e42 {
        // |x| ≥ 709.78: NaN, ±∞, overflow or underflow
        if x.is_nan() {
            return x;
        }
        if x > OVERFLOW {
            return f64::INFINITY;
        }
        if x < UNDERFLOW {
            return 0.0;
        }
    }
    // x = k·ln2 + r with |r| ≤ ln2/2, r carried as hi − lo
    let (k, hi, lo) = if high > 0x3fd6_2e42 {
        let k = if high < 0x3ff0_a2b2 {
            if negative { -1 } else { 1 }
        } else {
            // round half away from zero, as C's (int)(x/ln2 ± 0.5)
            (INV_LN2 * x + if negative { -0.5 } else { 0.5 }) as i32
        };
        let kf = k as f64;
        (k, x - kf * LN2_HI, kf * LN2_LO)
    } else if high < 0x3e30_0000 {
        // |x| < 2^−28: e^x = 1 + x to within rounding
        return 1.0 + x;
    } else {
        (0, x, 0.0)
    };
    let r = hi - lo;
    let t = r * r;
    let c = r - t * (P[0] + t * (P[1] + t * (P[2] + t * (P[3] + t * P[4]))));
    if k == 0 {
        return 1.0 - ((r * c) / (c - 2.0) - r);
    }
    let y = 1.0 - ((lo - (r * c) / (2.0 - c)) - hi);
    if k >= -1021 {
        f64::from_bits(y.to_bits().wrapping_add((k as i64 as u64) << 52))
    } else {
        // a subnormal result: scale in two steps
        f64::from_bits(y.to_bits().wrapping_add(((k + 1000) as i64 as u64) << 52)) * f64::from_bits(0x0170_0000_0000_0000)
    }
}

#[cfg(test)]
mod tests {
    use super::{exp, larger, smaller};

    #[test]
    fn larger_and_smaller_keep_the_first_on_a_tie_or_a_nan() {
        for (x, y) in [(1.0, 2.0), (2.0, 1.0), (-3.0, -0.5), (f64::NEG_INFINITY, 0.0), (1e-300, 1e300)] {
            assert_eq!(larger(x, y), x.max(y));
            assert_eq!(smaller(x, y), x.min(y));
        }
        assert_eq!(larger(1.5, f64::NAN), 1.5);
        assert_eq!(smaller(1.5, f64::NAN), 1.5);
        // ties keep x, bit for bit (the folds start from +0 and keep it against a −0)
        assert_eq!(larger(0.0, -0.0).to_bits(), 0.0f64.to_bits());
        assert_eq!(smaller(-0.0, 0.0).to_bits(), (-0.0f64).to_bits());
    }

    fn ulps(a: f64, b: f64) -> u64 {
        (a.to_bits() as i64 - b.to_bits() as i64).unsigned_abs()
    }

    #[test]
    fn within_one_ulp_of_the_platform_exp() {
        // a deterministic sweep of the whole finite range, denser near 0
        let mut worst = 0;
        for i in 0..200_001 {
            let u = (i as f64 / 100_000.0) - 1.0; // −1..1
            for x in [u * 745.0, u * 40.0, u, u * 1e-3, u * 1e-9] {
                worst = worst.max(ulps(exp(x), x.exp()));
            }
        }
        assert!(worst <= 1, "worst difference {worst} ulp");
    }

    #[test]
    fn special_values() {
        assert!(exp(f64::NAN).is_nan());
        assert_eq!(exp(f64::INFINITY), f64::INFINITY);
        assert_eq!(exp(f64::NEG_INFINITY), 0.0);
        assert_eq!(exp(710.0), f64::INFINITY);
        assert_eq!(exp(-746.0), 0.0);
        assert_eq!(exp(0.0), 1.0);
        assert_eq!(exp(-0.0), 1.0);
        assert!(ulps(exp(1.0), std::f64::consts::E) <= 1);
        // subnormal results
        let tiny = exp(-740.0);
        assert!(tiny > 0.0 && tiny < f64::MIN_POSITIVE && ulps(tiny, (-740.0f64).exp()) <= 1);
    }
}

/// `target ← source` for the few values of a state: an inlined loop, where `copy_from_slice`
/// calls `memcpy` (a call costs more than copying a handful of numbers).
#[inline(always)]
pub fn copy_small(target: &mut [f64], source: &[f64]) {
    for (t, s) in target.iter_mut().zip(source) {
        *t = *s;
    }
}

/// The times in (0, t_end), in order, each once. Sorted as their bit patterns, which order
/// positive numbers as `total_cmp` does, by a heap sort (`slice::sort_by` would add ~6 KB of
/// wasm); equal keys are equal bits, so the order is the same whatever the sort.
pub fn sorted_times(mut times: Vec<f64>, t_end: f64) -> Vec<f64> {
    times.retain(|&t| t > 0.0 && t < t_end);
    let mut bits = std::collections::BinaryHeap::from_iter(times.iter().map(|t| t.to_bits())).into_sorted_vec();
    bits.dedup();
    bits.into_iter().map(f64::from_bits).collect()
}
