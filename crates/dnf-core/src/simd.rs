//! Hot loops, compiled twice: for the build's baseline target and for AVX2, picked at run time.
//!
//! The loop bodies are plain Rust that the compiler vectorises; the AVX2 copy only lets it use 8-lane registers
//! instead of SSE2's 4. No fused multiply-add is formed (Rust never contracts `a * b + c`, and no body calls
//! `mul_add`), and every loop keeps its order of operations per element, so both copies give identical results.

/// Defines `fn $name` that runs `$body` compiled for AVX2 when the CPU has it, and for the baseline otherwise.
macro_rules! multiversion {
    ($(#[$meta:meta])* $vis:vis fn $name:ident($($arg:ident: $ty:ty),* $(,)?) $(-> $ret:ty)? $body:block) => {
        $(#[$meta])*
        $vis fn $name($($arg: $ty),*) $(-> $ret)? {
            #[inline(always)]
            fn body($($arg: $ty),*) $(-> $ret)? $body
            #[cfg(target_arch = "x86_64")]
            {
                #[target_feature(enable = "avx2")]
                fn avx2($($arg: $ty),*) $(-> $ret)? {
                    body($($arg),*)
                }
                if std::arch::is_x86_feature_detected!("avx2") {
                    // SAFETY: `avx2` only needs the AVX2 instructions, and the CPU has them (checked just above).
                    return unsafe { avx2($($arg),*) };
                }
            }
            body($($arg),*)
        }
    };
}

pub(crate) use multiversion;

use crate::math::{fast_exp, flush_tiny, sigmoid as sigmoid_of};

/// The per-step constants of the Euler update (see [`euler_sigmoid`]).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Euler {
    /// `dt / tau`.
    pub a: f32,
    /// `dt / tau_mem`.
    pub a_mem: f32,
    /// Resting level.
    pub h: f32,
    /// Memory gain.
    pub c_mem: f32,
    /// `1 / mem_gate_stimulus` (0 = gate off: the gate is exactly 1).
    pub mem_gate_inv: f32,
    /// Global inhibition of this substep (already summed).
    pub glob: f32,
    /// Noise gain (0 = off).
    pub noise_gain: f32,
    /// Sigmoid steepness.
    pub beta: f32,
    /// Sigmoid threshold.
    pub theta: f32,
}

/// Slices of one field, all of the same length.
pub(crate) struct State<'a> {
    pub u: &'a mut [f32],
    pub u_mem: &'a mut [f32],
    /// `f(u)` of the old `u` on entry, of the new `u` on return.
    pub output: &'a mut [f32],
    pub lateral: &'a [f32],
    pub stimulus: &'a [f32],
    pub noise: &'a [f32],
}

multiversion! {
    /// One forward-Euler update of every cell from the same old state, and `f(u)` of the new `u`:
    /// `u += a (-u + h + s + l - glob + c_mem m k) + g n`, `m += a_mem (-m + f(u_old))`, `f = sigmoid(u_new)`,
    /// with the memory's input gate `k = min(1, max(0, 1 - s / mem_gate_stimulus))`;
    /// a new `u` or `m` below [`crate::FLUSH_BELOW`] in magnitude is exactly 0 (a decay never turns subnormal).
    pub(crate) fn euler_sigmoid(s: State<'_>, e: Euler) {
        let n = s.u.len();
        let (u, m, out) = (&mut s.u[..n], &mut s.u_mem[..n], &mut s.output[..n]);
        let (l, st, noise) = (&s.lateral[..n], &s.stimulus[..n], &s.noise[..n]);
        for i in 0..n {
            let gate = (1.0 - st[i] * e.mem_gate_inv).clamp(0.0, 1.0);
            let du = e.a * (-u[i] + e.h + st[i] + l[i] - e.glob + e.c_mem * m[i] * gate) + e.noise_gain * noise[i];
            m[i] = flush_tiny(m[i] + e.a_mem * (-m[i] + out[i]));
            u[i] = flush_tiny(u[i] + du);
            out[i] = sigmoid_of(u[i], e.beta, e.theta);
        }
    }
}

multiversion! {
    /// `out = f(u)` per cell, the sigmoid of Eq. 3 ([`crate::sigmoid`]).
    pub(crate) fn sigmoid(u: &[f32], beta: f32, theta: f32, out: &mut [f32]) {
        for (o, &x) in out.iter_mut().zip(u) {
            *o = sigmoid_of(x, beta, theta);
        }
    }
}

multiversion! {
    /// Whether every value is finite (an exponent field that is not all ones), without an early exit so it vectorises.
    pub(crate) fn all_finite(values: &[f32]) -> bool {
        const EXP: u32 = 0x7f80_0000;
        values.iter().fold(0_u32, |bad, v| bad | u32::from(v.to_bits() & EXP == EXP)) == 0
    }
}

multiversion! {
    /// The largest value, comparing with `>` like a sequential scan starting at `values[0]` (so a NaN is never
    /// picked unless it comes first). `values` must not be empty.
    pub(crate) fn max_value(values: &[f32]) -> f32 {
        const LANES: usize = 16;
        let mut lanes = [values[0]; LANES];
        let chunks = values.chunks_exact(LANES);
        let rest = chunks.remainder();
        for c in chunks {
            for k in 0..LANES {
                lanes[k] = if c[k] > lanes[k] { c[k] } else { lanes[k] };
            }
        }
        let mut best = values[0];
        for &v in lanes.iter().chain(rest) {
            if v > best {
                best = v;
            }
        }
        best
    }
}

multiversion! {
    /// `out = exp((v - max) / temperature)` per cell; returns the sum of `out` (in f64, lane-wise partial sums).
    pub(crate) fn exp_shifted(values: &[f32], max: f32, temperature: f32, out: &mut [f32]) -> f64 {
        const LANES: usize = 8;
        for (o, &v) in out.iter_mut().zip(values) {
            *o = fast_exp((v - max) / temperature);
        }
        let mut lanes = [0.0_f64; LANES];
        let chunks = out.chunks_exact(LANES);
        let rest = chunks.remainder();
        for c in chunks {
            for k in 0..LANES {
                lanes[k] += f64::from(c[k]);
            }
        }
        lanes.iter().sum::<f64>() + rest.iter().map(|&v| f64::from(v)).sum::<f64>()
    }
}

multiversion! {
    /// `out *= k` per value.
    pub(crate) fn scale(k: f32, out: &mut [f32]) {
        for o in out.iter_mut() {
            *o *= k;
        }
    }
}
