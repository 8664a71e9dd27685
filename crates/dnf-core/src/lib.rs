//! `dnf-core`: a 2-D dynamic neural field with a memory field, after Amari and the paper
//! "Bio-inspired object reference recognition under ambiguous non-verbal cues" (Eq. 1-4, 7).
//!
//! The crate is pure: no I/O, no clock (time comes in as `dt_secs`), no global state, no threads but
//! rayon's for large fields. A [`ConvPlan`] holds what is precomputed (kernel taps, separable factors,
//! spectra); a [`Field`] owns its state and scratch, so stepping never allocates.
//!
//! ```
//! use dnf_core::{Border, Engine, Field, FieldParams, Grid, KernelSpec, DEFAULT_CUTOFF};
//!
//! let grid = Grid::paper(); // 2.0 m x 1.0 m at 0.05 m: 40 x 20 units
//! let kernel = KernelSpec::paper().build(grid.cell_size_m, DEFAULT_CUTOFF)?;
//! let mut field = Field::new(grid, FieldParams::paper(), &kernel, Border::Zero, Engine::Auto)?;
//! let mut stimulus = vec![0.0_f32; grid.cells()];
//! stimulus[10 * grid.cols + 30] = 1.0; // one bright cell at x = 1.525 m, y = 0.525 m
//! for _ in 0..20 {
//!     field.step(&stimulus, 0.1)?;
//! }
//! let peak = field.peak();
//! assert_eq!((peak.row, peak.col), (10, 30));
//! assert!(peak.u > 0.5, "a peak formed above threshold");
//! # Ok::<(), dnf_core::DnfError>(())
//! ```

mod conv;
mod error;
mod field;
mod grid;
mod kernel;
mod math;
mod params;
mod readout;
mod simd;

pub use conv::reference;
pub use conv::{Border, ConvPlan, ConvScratch, CostEstimate, Engine, PARALLEL_MIN_WORK, SEPARABLE_TOLERANCE};
pub use error::DnfError;
pub use field::Field;
pub use grid::Grid;
pub use kernel::{DEFAULT_CUTOFF, Kernel, KernelSpec, Length, MAX_RADIUS_CELLS};
pub use math::{FLUSH_BELOW, fast_exp, sigmoid};
pub use params::FieldParams;
pub use readout::{Peak, argmax, local_maxima, margin, peak, softmax};
