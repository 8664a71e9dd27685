//! The field: activation `u` and memory `u_mem` on a grid, stepped by forward Euler.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

use crate::conv::{Border, ConvPlan, ConvScratch, Engine};
use crate::math::flush_tiny;
use crate::readout::{self, Peak};
use crate::simd;
use crate::{DnfError, FieldParams, Grid, Kernel};

/// A 2-D dynamic neural field with a memory field (Eq. 1, 3 and 4 of the paper).
///
/// The field owns its state and scratch buffers; [`Field::step`] never allocates.
#[derive(Debug, Clone)]
pub struct Field {
    grid: Grid,
    params: FieldParams,
    plan: ConvPlan,
    scratch: ConvScratch,
    u: Vec<f32>,
    u_mem: Vec<f32>,
    /// `f(u)` of the current `u`, kept current after every change of `u`.
    output: Vec<f32>,
    lateral: Vec<f32>,
    noise: Vec<f32>,
    rng: ChaCha8Rng,
}

impl Field {
    /// A field on `grid` at rest (`u = h`, `u_mem = 0`), convolving with `kernel` under `border` using `engine`.
    ///
    /// # Errors
    /// Any [`DnfError`] from validating `params` or planning the convolution.
    pub fn new(
        grid: Grid,
        params: FieldParams,
        kernel: &Kernel,
        border: Border,
        engine: Engine,
    ) -> Result<Self, DnfError> {
        params.validate()?;
        let grid = Grid::new(grid.rows, grid.cols, grid.cell_size_m)?;
        let plan = ConvPlan::new(grid.rows, grid.cols, kernel, border, engine)?;
        let scratch = plan.scratch();
        let n = grid.cells();
        let mut field = Self {
            grid,
            params,
            plan,
            scratch,
            u: vec![0.0; n],
            u_mem: vec![0.0; n],
            output: vec![0.0; n],
            lateral: vec![0.0; n],
            noise: vec![0.0; n],
            rng: ChaCha8Rng::seed_from_u64(params.noise_seed),
        };
        field.reset();
        Ok(field)
    }

    /// Back to rest: `u = h`, `u_mem = 0`, and the noise generator reseeded.
    pub fn reset(&mut self) {
        self.u.fill(self.params.h as f32);
        self.u_mem.fill(0.0);
        self.rng = ChaCha8Rng::seed_from_u64(self.params.noise_seed);
        self.refresh_output();
    }

    fn refresh_output(&mut self) {
        simd::sigmoid(&self.u, self.params.beta as f32, self.params.theta as f32, &mut self.output);
    }

    /// Advances the field by `dt_secs` under `stimulus` (row-major, one value per cell), in
    /// [`FieldParams::substeps`] equal forward-Euler substeps, both fields updated from the same old state.
    ///
    /// # Errors
    /// [`DnfError::InvalidParameter`] for a `dt_secs` that is not finite and > 0, [`DnfError::ShapeMismatch`]
    /// for a stimulus of the wrong size, [`DnfError::NonFinite`] for a NaN or infinite stimulus value. On an
    /// error the state is untouched.
    pub fn step(&mut self, stimulus: &[f32], dt_secs: f64) -> Result<(), DnfError> {
        if !(dt_secs.is_finite() && dt_secs > 0.0) {
            return Err(DnfError::InvalidParameter { name: "dt_secs", rule: "finite and > 0 s", value: dt_secs });
        }
        self.check("stimulus", stimulus)?;
        let p = self.params;
        let dt = dt_secs / f64::from(p.substeps);
        let (a, a_mem) = ((dt / p.tau_secs) as f32, (dt / p.tau_mem_secs) as f32);
        let (h, c_mem) = (p.h as f32, p.c_mem as f32);
        let mem_gate_inv = if p.mem_gate_stimulus > 0.0 { (1.0 / p.mem_gate_stimulus) as f32 } else { 0.0 };
        let noise_gain = (p.noise_q * dt.sqrt() / p.tau_secs) as f32;
        let euler = |glob: f32| simd::Euler {
            a,
            a_mem,
            h,
            c_mem,
            mem_gate_inv,
            glob,
            noise_gain,
            beta: p.beta as f32,
            theta: p.theta as f32,
        };
        for _ in 0..p.substeps {
            self.plan.convolve(&self.output, &mut self.lateral, &mut self.scratch);
            let glob = if p.c_glob > 0.0 {
                (p.c_glob * self.output.iter().map(|&v| f64::from(v)).sum::<f64>() * self.grid.cell_area_m2()) as f32
            } else {
                0.0
            };
            if noise_gain > 0.0 {
                for v in &mut self.noise {
                    *v = StandardNormal.sample(&mut self.rng);
                }
            }
            // One fused pass: both fields from the same old state, then f(u) of the new u.
            let state = simd::State {
                u: &mut self.u,
                u_mem: &mut self.u_mem,
                output: &mut self.output,
                lateral: &self.lateral,
                stimulus,
                noise: &self.noise,
            };
            simd::euler_sigmoid(state, euler(glob));
        }
        Ok(())
    }

    fn check(&self, what: &'static str, values: &[f32]) -> Result<(), DnfError> {
        let (rows, cols) = (self.grid.rows, self.grid.cols);
        if values.len() != rows * cols {
            return Err(DnfError::ShapeMismatch { what, got: values.len(), expected: rows * cols, rows, cols });
        }
        if simd::all_finite(values) {
            return Ok(());
        }
        if let Some(i) = values.iter().position(|v| !v.is_finite()) {
            return Err(DnfError::NonFinite { what, row: i / cols, col: i % cols, value: values[i] });
        }
        Ok(())
    }

    /// Replaces the state (`u` and `u_mem`), e.g. to restore a snapshot. Values below [`crate::FLUSH_BELOW`] in
    /// magnitude are taken as exactly 0, as a step would make them.
    ///
    /// # Errors
    /// [`DnfError::ShapeMismatch`] or [`DnfError::NonFinite`] naming the offending array; the state is untouched then.
    pub fn set_state(&mut self, u: &[f32], u_mem: &[f32]) -> Result<(), DnfError> {
        self.check("u", u)?;
        self.check("u_mem", u_mem)?;
        self.u.copy_from_slice(u);
        self.u_mem.copy_from_slice(u_mem);
        for v in self.u.iter_mut().chain(self.u_mem.iter_mut()) {
            *v = flush_tiny(*v);
        }
        self.refresh_output();
        Ok(())
    }

    /// Activation `u`, row-major.
    pub fn u(&self) -> &[f32] {
        &self.u
    }

    /// Memory `u_mem`, row-major.
    pub fn u_mem(&self) -> &[f32] {
        &self.u_mem
    }

    /// Output `f(u)`, row-major.
    pub fn output(&self) -> &[f32] {
        &self.output
    }

    /// Lateral input `w * f(u)` of the last substep, row-major (for inspection and plots).
    pub fn lateral(&self) -> &[f32] {
        &self.lateral
    }

    /// The grid.
    pub fn grid(&self) -> &Grid {
        &self.grid
    }

    /// The parameters.
    pub fn params(&self) -> &FieldParams {
        &self.params
    }

    /// The convolution plan (engine, kernel in use).
    pub fn plan(&self) -> &ConvPlan {
        &self.plan
    }

    /// Subnormal f32 values in the field's working data: `u`, `u_mem`, the output, the lateral input, the
    /// convolution's coefficients and scratch buffers. It is 0 after every step (values that would underflow
    /// are flushed to exactly 0, see [`crate::FLUSH_BELOW`]); a diagnostic for tests and profiling, which
    /// scans every buffer.
    pub fn subnormal_count(&self) -> usize {
        use crate::conv::count_subnormal;
        [&self.u, &self.u_mem, &self.output, &self.lateral].into_iter().map(|v| count_subnormal(v)).sum::<usize>()
            + self.plan.subnormal_count()
            + self.scratch.subnormal_count()
    }

    /// The most active unit and its position in metres.
    pub fn peak(&self) -> Peak {
        readout::peak(&self.grid, &self.u)
    }

    /// Softmax of `u / temperature` (Eq. 7) into `out`, numerically stable.
    ///
    /// # Panics
    /// If `out` does not have one value per cell.
    pub fn softmax_into(&self, temperature: f32, out: &mut [f32]) {
        readout::softmax(&self.u, temperature, out);
    }

    /// Difference between the highest and the second-highest local maximum of `u`, `None` with one peak.
    pub fn margin(&self) -> Option<f32> {
        readout::margin(&self.grid, &self.u)
    }

    /// Replaces the parameters while the field runs (live tuning): the state stays as it is and relaxes under
    /// the new dynamics from the next step; `f(u)` is recomputed for the new `beta` and `theta`. The noise
    /// generator is not reseeded: a new `noise_seed` takes effect at the next [`Field::reset`]. The grid, the
    /// kernel and the border are the plan's and cannot change here (build a new field for those).
    ///
    /// # Errors
    /// [`DnfError::InvalidParameter`] naming the first parameter that breaks its rule; nothing changes then.
    pub fn set_params(&mut self, params: FieldParams) -> Result<(), DnfError> {
        params.validate()?;
        self.params = params;
        self.refresh_output();
        Ok(())
    }
}
