//! Field parameters (Eq. 1, 3, 4 of the paper) and the sigmoid.

use serde::{Deserialize, Serialize};

use crate::DnfError;

/// Parameters of the field and memory dynamics.
///
/// `tau u' = -u + h + S + w * f(u) - c_glob * sum(f(u)) * cell_area + c_mem * u_mem + noise` and
/// `tau_mem u_mem' = -u_mem + f(u)`, with `f(u) = 1 / (1 + exp(-beta (u - theta)))`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FieldParams {
    /// Time constant of the field, seconds (> 0).
    pub tau_secs: f64,
    /// Resting level `h` (activation units).
    pub h: f64,
    /// Steepness `beta` of the sigmoid (> 0).
    pub beta: f64,
    /// Threshold `theta` of the sigmoid.
    pub theta: f64,
    /// Gain `C_mem` of the memory field on the field.
    pub c_mem: f64,
    /// Time constant of the memory field, seconds (> 0).
    pub tau_mem_secs: f64,
    /// Global inhibition strength per square metre of active output (>= 0; 0 = off).
    pub c_glob: f64,
    /// Noise strength `q` (>= 0; 0 = off): the Euler-Maruyama term `q sqrt(dt) / tau * N(0, 1)` per cell.
    pub noise_q: f64,
    /// Seed of the noise generator, so noisy runs are reproducible.
    pub noise_seed: u64,
    /// Each step is split into this many equal Euler substeps (>= 1).
    pub substeps: u32,
}

impl Default for FieldParams {
    fn default() -> Self {
        Self::paper()
    }
}

impl FieldParams {
    /// Table I of the paper: tau 0.2 s, h -0.05, beta 50, theta 0.5, C_mem 0.2, tau_mem 2.0 s; extras off.
    pub fn paper() -> Self {
        Self {
            tau_secs: 0.2,
            h: -0.05,
            beta: 50.0,
            theta: 0.5,
            c_mem: 0.2,
            tau_mem_secs: 2.0,
            c_glob: 0.0,
            noise_q: 0.0,
            noise_seed: 0,
            substeps: 1,
        }
    }

    /// Checks every rule; the error names the first parameter that breaks one.
    ///
    /// # Errors
    /// [`DnfError::InvalidParameter`] naming the parameter, its rule and the value.
    pub fn validate(&self) -> Result<(), DnfError> {
        let check = |name, rule, value: f64, ok: bool| {
            if ok && value.is_finite() { Ok(()) } else { Err(DnfError::InvalidParameter { name, rule, value }) }
        };
        check("tau_secs", "finite and > 0 s", self.tau_secs, self.tau_secs > 0.0)?;
        check("h", "finite", self.h, true)?;
        check("beta", "finite and > 0", self.beta, self.beta > 0.0)?;
        check("theta", "finite", self.theta, true)?;
        check("c_mem", "finite", self.c_mem, true)?;
        check("tau_mem_secs", "finite and > 0 s", self.tau_mem_secs, self.tau_mem_secs > 0.0)?;
        check("c_glob", "finite and >= 0", self.c_glob, self.c_glob >= 0.0)?;
        check("noise_q", "finite and >= 0", self.noise_q, self.noise_q >= 0.0)?;
        check("substeps", ">= 1", f64::from(self.substeps), self.substeps >= 1)?;
        Ok(())
    }

    /// The sigmoid of Eq. 3 in f64, for tests and one-off readouts.
    pub fn sigmoid(&self, u: f64) -> f64 {
        1.0 / (1.0 + (-self.beta * (u - self.theta)).exp())
    }
}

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

/// Writes `f(u) = 1 / (1 + exp(-beta (u - theta)))` of every `u` into `out`.
pub(crate) fn sigmoid_into(u: &[f32], beta: f32, theta: f32, out: &mut [f32]) {
    crate::simd::sigmoid(u, beta, theta, out);
}
