//! Field parameters (Eq. 1, 3, 4 of the paper).

use serde::{Deserialize, Serialize};

use crate::DnfError;

/// Parameters of the field and memory dynamics.
///
/// `tau u' = -u + h + S + w * f(u) - c_glob * sum(f(u)) * cell_area + c_mem * u_mem * g(S) + noise` and
/// `tau_mem u_mem' = -u_mem + f(u)`, with `f(u) = 1 / (1 + exp(-beta (u - theta)))` and the memory's input gate
/// `g(S)` (1 unless [`FieldParams::mem_gate_stimulus`] is set).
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
    /// Input gate of the memory (stimulus units, >= 0; 0 = off): the memory term is `c_mem * u_mem * g` with
    /// `g = max(0, 1 - S / mem_gate_stimulus)`, so it acts fully where the stimulus is 0 and not at all where the stimulus
    /// is at least `mem_gate_stimulus`. Off, `g` is exactly 1.
    pub mem_gate_stimulus: f64,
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
            mem_gate_stimulus: 0.0,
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
        check(
            "mem_gate_stimulus",
            "finite and >= 0 (stimulus units; 0 = off)",
            self.mem_gate_stimulus,
            self.mem_gate_stimulus >= 0.0,
        )?;
        check("c_glob", "finite and >= 0", self.c_glob, self.c_glob >= 0.0)?;
        check("noise_q", "finite and >= 0", self.noise_q, self.noise_q >= 0.0)?;
        check("substeps", ">= 1", f64::from(self.substeps), self.substeps >= 1)?;
        Ok(())
    }

    /// The sigmoid of Eq. 3 with these parameters, exactly as the field computes it ([`crate::sigmoid`]).
    pub fn sigmoid(&self, u: f32) -> f32 {
        crate::math::sigmoid(u, self.beta as f32, self.theta as f32)
    }
}
