//! Interaction kernels: the named ones of the field's literature, the paper's Eq. 2 as printed, and explicit weights.

use serde::{Deserialize, Serialize};

use crate::DnfError;

/// A length given either in grid cells or in metres.
///
/// A kernel whose widths are in metres is a physical density (per square metre) and is discretised as
/// density x cell area, so refining the grid approximates the same continuous model. A kernel whose widths
/// are in cells is the same formula evaluated with distances in cells and a cell area of 1, so it stays the
/// same per-cell array whatever the cell size.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Length {
    /// A number of grid cells.
    Cells(f64),
    /// Metres.
    Metres(f64),
}

impl Length {
    fn value(self) -> f64 {
        match self {
            Length::Cells(v) | Length::Metres(v) => v,
        }
    }
}

/// Default cut-off: taps whose magnitude is at most this fraction of the kernel's largest are dropped.
pub const DEFAULT_CUTOFF: f64 = 1e-4;

/// Bound on a named kernel's radius, in cells, so that a mistaken unit fails loudly instead of allocating gigabytes.
pub const MAX_RADIUS_CELLS: usize = 512;

/// What the lateral interaction kernel `w` is.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum KernelSpec {
    /// The paper's Eq. 2 exactly as printed: `2 / sqrt(3 sigma pi^(1/4)) (1 - (d/sigma)^2) exp(-d/sigma)`.
    ///
    /// The paper calls it a Ricker wavelet; it is not one (the root swallows `pi^(1/4)`, the decay is
    /// `exp(-d/sigma)` instead of a Gaussian, and the normalisation is 1-D). On a grid it is strongly net-inhibitory.
    PaperEq2 {
        /// Width `sigma`; its unit changes the normalisation, so both readings are kept expressible.
        sigma: Length,
    },
    /// The true 2-D Mexican hat (negative Laplacian of Gaussian): `c / (pi sigma^4) (1 - d^2/(2 sigma^2)) exp(-d^2/(2 sigma^2))`.
    MexicanHat {
        /// Amplitude `c` (the kernel integrates to 0; `c` scales it).
        c: f64,
        /// Width `sigma`.
        sigma: Length,
    },
    /// A Gaussian `c / (2 pi sigma^2) exp(-d^2 / (2 sigma^2))`, normalised so `c` is its integral.
    Gaussian {
        /// Integral `c` of the kernel.
        c: f64,
        /// Width `sigma`.
        sigma: Length,
    },
    /// Difference of Gaussians `Gauss(c_exc, sigma_exc) - Gauss(c_inh, sigma_inh)`; global inhibition is
    /// [`FieldParams::c_glob`](crate::FieldParams::c_glob).
    Dog {
        /// Integral of the excitatory Gaussian.
        c_exc: f64,
        /// Width of the excitatory Gaussian.
        sigma_exc: Length,
        /// Integral of the inhibitory Gaussian.
        c_inh: f64,
        /// Width of the inhibitory Gaussian.
        sigma_inh: Length,
    },
    /// Explicit per-cell weights: `rows x cols` (both odd), row-major, centred on the middle cell.
    Explicit {
        /// Rows (odd).
        rows: usize,
        /// Columns (odd).
        cols: usize,
        /// `rows * cols` weights, row-major.
        weights: Vec<f32>,
    },
}

impl KernelSpec {
    /// The paper preset's kernel: Eq. 2 as printed with sigma = 0.7 read as grid cells (see docs/MODEL.md).
    pub fn paper() -> Self {
        KernelSpec::PaperEq2 { sigma: Length::Cells(0.7) }
    }

    /// Discretises the kernel for cells of `cell_size_m`, cut off at `cutoff` (relative to the largest tap).
    ///
    /// # Errors
    /// [`DnfError::InvalidParameter`] for a width that is not finite and > 0, a non-finite amplitude or a
    /// cut-off outside (0, 1); [`DnfError::KernelShape`] / [`DnfError::NonFinite`] for bad explicit weights;
    /// [`DnfError::KernelTooLarge`] when the radius would exceed [`MAX_RADIUS_CELLS`].
    pub fn build(&self, cell_size_m: f64, cutoff: f64) -> Result<Kernel, DnfError> {
        if !(cell_size_m.is_finite() && cell_size_m > 0.0) {
            return Err(DnfError::InvalidParameter {
                name: "cell_size_m",
                rule: "finite and > 0 m",
                value: cell_size_m,
            });
        }
        if !(cutoff > 0.0 && cutoff < 1.0) {
            return Err(DnfError::InvalidParameter { name: "cutoff", rule: "in (0, 1)", value: cutoff });
        }
        let amp = |name, value: f64| {
            if value.is_finite() { Ok(value) } else { Err(DnfError::InvalidParameter { name, rule: "finite", value }) }
        };
        // Radial profile in "evaluation units": distance per cell `step` and area per cell `area`.
        let radial: Box<dyn Fn(f64) -> f64> = match *self {
            KernelSpec::Explicit { rows, cols, ref weights } => return Kernel::explicit(rows, cols, weights.clone()),
            KernelSpec::PaperEq2 { sigma } => {
                let (s, step, area) = units("sigma", sigma, cell_size_m)?;
                let a = 2.0 / (3.0 * s * std::f64::consts::PI.powf(0.25)).sqrt();
                Box::new(move |d_cells| {
                    let q = d_cells * step / s;
                    a * (1.0 - q * q) * (-q).exp() * area
                })
            }
            KernelSpec::MexicanHat { c, sigma } => {
                let c = amp("c", c)?;
                let (s, step, area) = units("sigma", sigma, cell_size_m)?;
                Box::new(move |d_cells| {
                    let q2 = (d_cells * step / s).powi(2) / 2.0;
                    c / (std::f64::consts::PI * s.powi(4)) * (1.0 - q2) * (-q2).exp() * area
                })
            }
            KernelSpec::Gaussian { c, sigma } => {
                let c = amp("c", c)?;
                let (s, step, area) = units("sigma", sigma, cell_size_m)?;
                Box::new(move |d_cells| gauss(c, s, d_cells * step) * area)
            }
            KernelSpec::Dog { c_exc, sigma_exc, c_inh, sigma_inh } => {
                let c_exc = amp("c_exc", c_exc)?;
                let c_inh = amp("c_inh", c_inh)?;
                // Evaluate both in metres so mixed units combine correctly.
                let se = metres("sigma_exc", sigma_exc, cell_size_m)?;
                let si = metres("sigma_inh", sigma_inh, cell_size_m)?;
                let area = cell_size_m * cell_size_m;
                Box::new(move |d_cells| {
                    let d = d_cells * cell_size_m;
                    (gauss(c_exc, se, d) - gauss(c_inh, si, d)) * area
                })
            }
        };
        Kernel::radial(&*radial, cutoff)
    }
}

fn gauss(c: f64, sigma: f64, d: f64) -> f64 {
    c / (2.0 * std::f64::consts::PI * sigma * sigma) * (-(d * d) / (2.0 * sigma * sigma)).exp()
}

/// `(sigma, distance per cell, area per cell)` in the unit the width was given in.
fn units(name: &'static str, sigma: Length, cell_size_m: f64) -> Result<(f64, f64, f64), DnfError> {
    let s = sigma.value();
    if !(s.is_finite() && s > 0.0) {
        return Err(DnfError::InvalidParameter { name, rule: "finite and > 0", value: s });
    }
    Ok(match sigma {
        Length::Cells(_) => (s, 1.0, 1.0),
        Length::Metres(_) => (s, cell_size_m, cell_size_m * cell_size_m),
    })
}

fn metres(name: &'static str, sigma: Length, cell_size_m: f64) -> Result<f64, DnfError> {
    let (s, step, _) = units(name, sigma, cell_size_m)?;
    Ok(s / step * cell_size_m)
}

/// A discretised kernel: odd-sized, centred, per-cell weights (row-major, f32).
#[derive(Debug, Clone, PartialEq)]
pub struct Kernel {
    rows: usize,
    cols: usize,
    weights: Vec<f32>,
}

impl Kernel {
    /// Explicit per-cell weights, `rows x cols` (both odd), row-major, centred on the middle cell.
    ///
    /// # Errors
    /// [`DnfError::KernelShape`] for even sizes or a length that is not `rows * cols`;
    /// [`DnfError::NonFinite`] for a NaN or infinite weight.
    pub fn explicit(rows: usize, cols: usize, weights: Vec<f32>) -> Result<Self, DnfError> {
        if rows.is_multiple_of(2) || cols.is_multiple_of(2) || rows.checked_mul(cols) != Some(weights.len()) {
            return Err(DnfError::KernelShape { rows, cols, len: weights.len() });
        }
        if let Some(i) = weights.iter().position(|w| !w.is_finite()) {
            return Err(DnfError::NonFinite { what: "kernel", row: i / cols, col: i % cols, value: weights[i] });
        }
        Ok(Self { rows, cols, weights })
    }

    /// Samples a radial profile `w(d)` (d in cells) on a square, cut where `|w| <= cutoff * max |w|` for good.
    fn radial(w: &dyn Fn(f64) -> f64, cutoff: f64) -> Result<Self, DnfError> {
        // The radius is the last distance (sampled at quarter cells, up to the bound) where |w| exceeds the cut.
        let samples: Vec<f64> = (0..=MAX_RADIUS_CELLS * 4 + 4).map(|i| w(i as f64 / 4.0).abs()).collect();
        let peak = samples.iter().cloned().fold(0.0, f64::max);
        let last = samples.iter().rposition(|&v| v > cutoff * peak).unwrap_or(0);
        let radius = (last as f64 / 4.0).ceil() as usize;
        if radius > MAX_RADIUS_CELLS {
            return Err(DnfError::KernelTooLarge { radius_cells: radius, max_cells: MAX_RADIUS_CELLS });
        }
        let n = 2 * radius + 1;
        let mut weights = Vec::with_capacity(n * n);
        for r in 0..n {
            for c in 0..n {
                let (dr, dc) = (r as f64 - radius as f64, c as f64 - radius as f64);
                weights.push(w((dr * dr + dc * dc).sqrt()) as f32);
            }
        }
        Ok(Self { rows: n, cols: n, weights })
    }

    /// Rows (odd).
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// Columns (odd).
    pub fn cols(&self) -> usize {
        self.cols
    }

    /// Half-height: the centre row's index.
    pub fn radius_rows(&self) -> usize {
        self.rows / 2
    }

    /// Half-width: the centre column's index.
    pub fn radius_cols(&self) -> usize {
        self.cols / 2
    }

    /// The weights, row-major.
    pub fn weights(&self) -> &[f32] {
        &self.weights
    }

    /// Weight at offset `(dr, dc)` from the centre, 0 outside the kernel.
    pub fn at(&self, dr: isize, dc: isize) -> f32 {
        let r = dr + self.radius_rows() as isize;
        let c = dc + self.radius_cols() as isize;
        if r < 0 || c < 0 || r as usize >= self.rows || c as usize >= self.cols {
            0.0
        } else {
            self.weights[r as usize * self.cols + c as usize]
        }
    }

    /// Sum of all weights (the kernel's integral in per-cell terms).
    pub fn sum(&self) -> f64 {
        self.weights.iter().map(|&w| f64::from(w)).sum()
    }

    /// The kernel cropped to at most `max_radius_rows x max_radius_cols` around its centre.
    pub(crate) fn cropped(&self, max_radius_rows: usize, max_radius_cols: usize) -> Kernel {
        let rr = self.radius_rows().min(max_radius_rows);
        let rc = self.radius_cols().min(max_radius_cols);
        if rr == self.radius_rows() && rc == self.radius_cols() {
            return self.clone();
        }
        let (rows, cols) = (2 * rr + 1, 2 * rc + 1);
        let mut weights = Vec::with_capacity(rows * cols);
        for dr in -(rr as isize)..=rr as isize {
            for dc in -(rc as isize)..=rc as isize {
                weights.push(self.at(dr, dc));
            }
        }
        Kernel { rows, cols, weights }
    }
}
