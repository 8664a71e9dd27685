//! `orr.FieldParams`: the field and memory dynamics' parameters.

use dnf_core::FieldParams;
use pyo3::prelude::*;

use crate::errors::dnf_err;

/// Parameters of the field and memory dynamics (Eq. 1, 3, 4 of the paper), validated on construction.
///
/// Python names drop the core's unit suffixes: `tau` and `tau_mem` are seconds.
#[pyclass(name = "FieldParams", module = "orr", frozen, eq)]
#[derive(Clone, PartialEq)]
pub struct PyFieldParams(pub(crate) FieldParams);

#[pymethods]
impl PyFieldParams {
    /// Every argument defaults to Table I of the paper (the extras off).
    #[new]
    #[pyo3(signature = (*, tau = 0.2, h = -0.05, beta = 50.0, theta = 0.5, c_mem = 0.2, tau_mem = 2.0,
                        mem_gate_stimulus = 0.0, c_glob = 0.0, noise_q = 0.0, noise_seed = 0, substeps = 1))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        tau: f64,
        h: f64,
        beta: f64,
        theta: f64,
        c_mem: f64,
        tau_mem: f64,
        mem_gate_stimulus: f64,
        c_glob: f64,
        noise_q: f64,
        noise_seed: u64,
        substeps: u32,
    ) -> PyResult<Self> {
        let params = FieldParams {
            tau_secs: tau,
            h,
            beta,
            theta,
            c_mem,
            tau_mem_secs: tau_mem,
            mem_gate_stimulus,
            c_glob,
            noise_q,
            noise_seed,
            substeps,
        };
        params.validate().map_err(dnf_err)?;
        Ok(Self(params))
    }

    /// Table I of the paper: tau 0.2 s, h -0.05, beta 50, theta 0.5, c_mem 0.2, tau_mem 2.0 s.
    #[staticmethod]
    fn paper() -> Self {
        Self(FieldParams::paper())
    }

    /// Time constant of the field, seconds.
    #[getter]
    fn tau(&self) -> f64 {
        self.0.tau_secs
    }

    /// Resting level.
    #[getter]
    fn h(&self) -> f64 {
        self.0.h
    }

    /// Steepness of the sigmoid.
    #[getter]
    fn beta(&self) -> f64 {
        self.0.beta
    }

    /// Threshold of the sigmoid.
    #[getter]
    fn theta(&self) -> f64 {
        self.0.theta
    }

    /// Gain of the memory field on the field.
    #[getter]
    fn c_mem(&self) -> f64 {
        self.0.c_mem
    }

    /// Time constant of the memory field, seconds.
    #[getter]
    fn tau_mem(&self) -> f64 {
        self.0.tau_mem_secs
    }

    /// Input gate of the memory, stimulus units (0 = off): the memory acts fully where the stimulus is 0 and not at
    /// all where it is at least this.
    #[getter]
    fn mem_gate_stimulus(&self) -> f64 {
        self.0.mem_gate_stimulus
    }

    /// Global inhibition per square metre of active output (0 = off).
    #[getter]
    fn c_glob(&self) -> f64 {
        self.0.c_glob
    }

    /// Noise strength (0 = off).
    #[getter]
    fn noise_q(&self) -> f64 {
        self.0.noise_q
    }

    /// Seed of the noise generator.
    #[getter]
    fn noise_seed(&self) -> u64 {
        self.0.noise_seed
    }

    /// Euler substeps per step.
    #[getter]
    fn substeps(&self) -> u32 {
        self.0.substeps
    }

    fn __repr__(&self) -> String {
        let p = &self.0;
        format!(
            "FieldParams(tau={:?}, h={:?}, beta={:?}, theta={:?}, c_mem={:?}, tau_mem={:?}, \
             mem_gate_stimulus={:?}, c_glob={:?}, noise_q={:?}, noise_seed={}, substeps={})",
            p.tau_secs,
            p.h,
            p.beta,
            p.theta,
            p.c_mem,
            p.tau_mem_secs,
            p.mem_gate_stimulus,
            p.c_glob,
            p.noise_q,
            p.noise_seed,
            p.substeps
        )
    }
}
