//! The scalar functions of the field's hot loops: a vectorisable `exp` and the sigmoid of Eq. 3 built on it.
//!
//! Both are `#[inline(always)]` so that the loops of `simd` that call them vectorise; nothing here depends on
//! another module of the crate.

/// Magnitudes below this (2^-64, about 5.4e-20) are set to exactly 0 in the field's output, activation and
/// memory: far below anything they are added to (a field's values are of order 0.01 to 1, an f32 resolves
/// about 1e-7 of them), and far enough above the smallest normal f32 (2^-126) that the rounding residue of a
/// transform or a decay of such a value is not subnormal either. Subnormal floats make x86 arithmetic many
/// times slower, and an inhibited field is full of them otherwise (docs/PERFORMANCE.md, "Subnormal floats").
pub const FLUSH_BELOW: f32 = 1.0 / 18_446_744_073_709_551_616.0;

/// `exp` arguments above this give a sigmoid of exactly 0: `exp(-x) < 2^-64` ([`FLUSH_BELOW`]) there.
const SIGMOID_CUT: f32 = 44.36;

/// `exp(x)` for f32 with about 2 ulp relative error, written so the compiler can vectorise it.
///
/// The argument is clamped to `[-87.3, 88.3]`, so the result is always finite and positive.
#[inline(always)]
pub fn fast_exp(x: f32) -> f32 {
    // Cephes expf: x = n ln2 + r, |r| <= ln2 / 2, e^r by a degree-6 polynomial, 2^n by the exponent bits.
    const LOG2E: f32 = std::f32::consts::LOG2_E;
    const LN2_HI: f32 = 0.693_359_4;
    const LN2_LO: f32 = -2.121_944_4e-4;
    // Round to nearest with the 1.5 * 2^23 trick: plain SSE2 arithmetic, no libm call, so it vectorises.
    const ROUND: f32 = 12_582_912.0;
    let x = x.clamp(-87.3, 88.3);
    let t = x * LOG2E + ROUND;
    let n = t - ROUND;
    let r = x - n * LN2_HI - n * LN2_LO;
    // Plain multiply-adds (not `mul_add`, which is a libm call without the FMA target feature).
    let p = 1.987_569_1e-4_f32;
    let p = p * r + 1.398_199_9e-3;
    let p = p * r + 8.333_452e-3;
    let p = p * r + 4.166_579_6e-2;
    let p = p * r + 1.666_666_5e-1;
    let p = p * r + 5e-1;
    let e_r = p * r * r + r + 1.0;
    // 2^n from the bits of `t` (1.5 * 2^23 + n holds n in its low mantissa bits): integer lanes, no conversion.
    let scale = f32::from_bits(t.to_bits().wrapping_sub(ROUND.to_bits()).wrapping_add(127) << 23);
    e_r * scale
}

/// The sigmoid of Eq. 3, `f(u) = 1 / (1 + exp(-beta (u - theta)))`, as the field computes it: in f32 with
/// [`fast_exp`], and exactly 0 where it would fall below [`FLUSH_BELOW`] (no subnormal result, and none on the
/// way to it: the `exp` is evaluated at a clamped argument).
#[inline(always)]
pub fn sigmoid(u: f32, beta: f32, theta: f32) -> f32 {
    let x = -beta * (u - theta);
    let f = 1.0 / (1.0 + fast_exp(x.min(SIGMOID_CUT)));
    if x > SIGMOID_CUT { 0.0 } else { f }
}

/// `v`, or exactly 0 if its magnitude is below [`FLUSH_BELOW`] (a NaN passes through).
#[inline(always)]
pub(crate) fn flush_tiny(v: f32) -> f32 {
    if v.abs() < FLUSH_BELOW { 0.0 } else { v }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_flush_threshold_is_two_to_the_minus_64_and_the_cut_matches_it() {
        assert_eq!(FLUSH_BELOW, 2.0_f32.powi(-64));
        assert!((SIGMOID_CUT - 64.0 * std::f32::consts::LN_2).abs() < 1e-2);
    }

    #[test]
    fn the_sigmoid_is_exactly_zero_below_the_cut_and_never_subnormal() {
        let (beta, theta) = (50.0, 0.5);
        let mut u = -100.0_f32;
        while u < 2.0 {
            let f = sigmoid(u, beta, theta);
            assert!(!f.is_subnormal() && (0.0..=1.0).contains(&f), "f({u}) = {f}");
            assert!(f == 0.0 || f >= FLUSH_BELOW * 0.99, "f({u}) = {f} is below the flush threshold but not 0");
            u += 1e-3;
        }
        // Above the cut the value is the sigmoid to float precision.
        let exact = |u: f64| 1.0 / (1.0 + (-50.0 * (u - 0.5)).exp());
        for u in [-0.3_f32, 0.0, 0.45, 0.5, 0.6, 1.5] {
            let rel = (f64::from(sigmoid(u, beta, theta)) - exact(f64::from(u))).abs() / exact(f64::from(u));
            assert!(rel < 1e-5, "f({u}): relative error {rel}");
        }
        assert_eq!(sigmoid(-1.3, beta, theta), 0.0, "once subnormal (4.6e-39), now exactly 0");
    }

    #[test]
    fn flush_tiny_keeps_normal_values_and_zeroes_tiny_ones() {
        assert_eq!(flush_tiny(1e-19), 1e-19);
        assert_eq!(flush_tiny(-1e-19), -1e-19);
        assert_eq!(flush_tiny(1e-20), 0.0);
        assert_eq!(flush_tiny(f32::from_bits(1)), 0.0);
        assert!(flush_tiny(f32::NAN).is_nan());
    }
}
