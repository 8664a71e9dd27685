//! 2-D convolution of the field output with the kernel: one interface, three engines, one reference.
//!
//! All engines compute the same "same-size" convolution `out[i, j] = sum_{a, b} k[a, b] in[i - a, j - b]`
//! (offsets `a, b` from the kernel's centre) in f32, with either zero or periodic borders.

mod direct;
mod fft;
pub mod reference;
mod separable;

use serde::{Deserialize, Serialize};

use crate::{DnfError, Kernel};

/// What lies beyond the grid's edge.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Border {
    /// Nothing: cells outside the grid have output 0 (a table has edges). The default.
    #[default]
    Zero,
    /// The grid wraps around like a torus.
    Periodic,
}

/// Which convolution engine a plan uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Engine {
    /// Pick the cheapest of the engines below from a cost estimate.
    #[default]
    Auto,
    /// Direct summation over all taps, row by row (contiguous inner loops the compiler vectorises).
    Direct,
    /// A sum of rank-1 (row x column) passes from the kernel's SVD, with as many ranks as accuracy needs.
    Separable,
    /// FFT convolution (`realfft` along rows, `rustfft` along columns) with the kernel's spectrum precomputed.
    Fft,
}

/// Accuracy a separable split must reach: the dropped part's absolute sum, relative to the kernel's.
pub const SEPARABLE_TOLERANCE: f64 = 1e-6;

/// Fields with at least this many multiply-adds per convolution use rayon across rows.
pub const PARALLEL_MIN_WORK: usize = 1 << 21;

/// What is precomputed for convolving one grid shape with one kernel: immutable, `Send + Sync`.
#[derive(Debug, Clone)]
pub struct ConvPlan {
    rows: usize,
    cols: usize,
    border: Border,
    kernel: Kernel,
    engine: Engine,
    imp: Imp,
}

#[derive(Debug, Clone)]
enum Imp {
    Direct(direct::Direct),
    Separable(separable::Separable),
    Fft(fft::Fft),
}

/// Scratch buffers of one plan; owned by whoever steps, so a convolution never allocates.
#[derive(Debug, Clone)]
pub struct ConvScratch {
    padded: Vec<f32>,
    tmp: Vec<f32>,
    spectrum: Vec<realfft::num_complex::Complex<f32>>,
    transposed: Vec<realfft::num_complex::Complex<f32>>,
    fft_scratch: Vec<realfft::num_complex::Complex<f32>>,
    row: Vec<f32>,
    /// Per-thread row buffer and FFT scratch of a parallel FFT plan (empty otherwise).
    lanes: Vec<(Vec<f32>, Vec<realfft::num_complex::Complex<f32>>)>,
}

/// Estimated cost of each engine for a shape (arbitrary units, comparable with each other).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CostEstimate {
    /// Direct summation.
    pub direct: f64,
    /// Separable passes (`None` when no accurate low-rank split exists).
    pub separable: Option<f64>,
    /// FFT.
    pub fft: f64,
}

impl ConvPlan {
    /// Plans the convolution of a `rows x cols` grid with `kernel` under `border` using `engine`.
    ///
    /// With a zero border, taps farther than the grid is large can never contribute and are cropped.
    ///
    /// # Errors
    /// [`DnfError::EmptyGrid`] for a zero dimension; [`DnfError::InvalidParameter`] when
    /// [`Engine::Separable`] is asked for a kernel without an accurate low-rank split.
    pub fn new(rows: usize, cols: usize, kernel: &Kernel, border: Border, engine: Engine) -> Result<Self, DnfError> {
        if rows == 0 || cols == 0 {
            return Err(DnfError::EmptyGrid { rows, cols });
        }
        let kernel = match border {
            Border::Zero => kernel.cropped(rows - 1, cols - 1),
            Border::Periodic => kernel.clone(),
        };
        let split = separable::Separable::new(&kernel);
        let cost = Self::estimate(rows, cols, &kernel, split.as_ref().map(|s| s.rank()));
        let engine = match engine {
            Engine::Auto => {
                let mut best = (Engine::Direct, cost.direct);
                if let Some(c) = cost.separable.filter(|&c| c < best.1) {
                    best = (Engine::Separable, c);
                }
                if cost.fft < best.1 {
                    best = (Engine::Fft, cost.fft);
                }
                best.0
            }
            other => other,
        };
        let imp = match engine {
            Engine::Direct | Engine::Auto => Imp::Direct(direct::Direct::new(&kernel)),
            Engine::Separable => Imp::Separable(split.ok_or(DnfError::InvalidParameter {
                name: "engine",
                rule: "separable only for kernels with an accurate low-rank split (rank <= half the kernel size)",
                value: kernel.rows().min(kernel.cols()) as f64,
            })?),
            Engine::Fft => Imp::Fft(fft::Fft::new(rows, cols, &kernel, border)),
        };
        Ok(Self { rows, cols, border, kernel, engine, imp })
    }

    /// The cost estimate the automatic choice uses: multiply-adds, with FFT work weighted by a measured factor.
    pub fn estimate(rows: usize, cols: usize, kernel: &Kernel, separable_rank: Option<usize>) -> CostEstimate {
        let cells = (rows * cols) as f64;
        let taps = (kernel.rows() * kernel.cols()) as f64;
        let direct = cells * taps;
        let separable = separable_rank.map(|k| {
            let padded_rows = (rows + kernel.rows() - 1) as f64;
            k as f64 * (padded_rows * cols as f64 * kernel.cols() as f64 + cells * kernel.rows() as f64)
        });
        let (fr, fc) = fft::sizes(rows, cols, kernel, Border::Zero);
        let n = (fr * fc) as f64;
        // Forward and inverse 2-D transforms plus the pointwise product; ~4 flops per butterfly point and level,
        // and a measured ~2x overhead of strided column passes over a multiply-add.
        let fft = 8.0 * n * n.log2().max(1.0) + 4.0 * n;
        CostEstimate { direct, separable, fft }
    }

    /// Fresh scratch buffers for this plan.
    pub fn scratch(&self) -> ConvScratch {
        let mut s = ConvScratch {
            padded: Vec::new(),
            tmp: Vec::new(),
            spectrum: Vec::new(),
            transposed: Vec::new(),
            fft_scratch: Vec::new(),
            row: Vec::new(),
            lanes: Vec::new(),
        };
        match &self.imp {
            Imp::Direct(_) => s.padded = vec![0.0; self.padded_len()],
            Imp::Separable(_) => {
                s.padded = vec![0.0; self.padded_len()];
                s.tmp = vec![0.0; (self.rows + self.kernel.rows() - 1) * self.cols];
            }
            Imp::Fft(f) => f.init_scratch(&mut s),
        }
        s
    }

    fn padded_len(&self) -> usize {
        (self.rows + self.kernel.rows() - 1) * (self.cols + self.kernel.cols() - 1)
    }

    /// Convolves `input` (row-major, `rows * cols`) with the kernel into `output`.
    ///
    /// # Panics
    /// If a slice does not have `rows * cols` values or `scratch` was made by another plan.
    pub fn convolve(&self, input: &[f32], output: &mut [f32], scratch: &mut ConvScratch) {
        let n = self.rows * self.cols;
        assert_eq!(input.len(), n, "input must have rows * cols values");
        assert_eq!(output.len(), n, "output must have rows * cols values");
        match &self.imp {
            Imp::Direct(d) => {
                self.pad(input, &mut scratch.padded);
                d.run(self.rows, self.cols, &scratch.padded, output);
            }
            Imp::Separable(s) => {
                self.pad(input, &mut scratch.padded);
                s.run(self.rows, self.cols, &scratch.padded, &mut scratch.tmp, output);
            }
            Imp::Fft(f) => f.run(input, output, scratch),
        }
    }

    /// Copies `input` into the padded buffer with a margin of the kernel's radius, filled per the border rule.
    fn pad(&self, input: &[f32], padded: &mut [f32]) {
        let (rr, rc) = (self.kernel.radius_rows(), self.kernel.radius_cols());
        let pc = self.cols + 2 * rc;
        debug_assert_eq!(padded.len(), (self.rows + 2 * rr) * pc);
        match self.border {
            Border::Zero => {
                // Margins stay zero from allocation; only the interior is rewritten.
                for r in 0..self.rows {
                    let dst = (r + rr) * pc + rc;
                    padded[dst..dst + self.cols].copy_from_slice(&input[r * self.cols..(r + 1) * self.cols]);
                }
            }
            Border::Periodic => {
                for pr in 0..self.rows + 2 * rr {
                    let r = (pr + self.rows * (rr / self.rows + 1) - rr) % self.rows;
                    let src = &input[r * self.cols..(r + 1) * self.cols];
                    let dst = &mut padded[pr * pc..(pr + 1) * pc];
                    for (pcol, d) in dst.iter_mut().enumerate() {
                        *d = src[(pcol + self.cols * (rc / self.cols + 1) - rc) % self.cols];
                    }
                }
            }
        }
    }

    /// The engine in use (never [`Engine::Auto`]).
    pub fn engine(&self) -> Engine {
        self.engine
    }

    /// The kernel in use (cropped to the grid under a zero border).
    pub fn kernel(&self) -> &Kernel {
        &self.kernel
    }

    /// The border rule.
    pub fn border(&self) -> Border {
        self.border
    }

    /// Rank of the separable split in use, if the engine is separable.
    pub fn separable_rank(&self) -> Option<usize> {
        match &self.imp {
            Imp::Separable(s) => Some(s.rank()),
            _ => None,
        }
    }

    /// Grid shape `(rows, cols)`.
    pub fn shape(&self) -> (usize, usize) {
        (self.rows, self.cols)
    }

    /// Subnormal values among the precomputed coefficients (taps, separable factors, kernel spectrum).
    pub(crate) fn subnormal_count(&self) -> usize {
        match &self.imp {
            Imp::Direct(d) => count_subnormal(d.coefficients()),
            Imp::Separable(s) => s.coefficients().map(count_subnormal).sum(),
            Imp::Fft(f) => count_subnormal_complex(f.coefficients()),
        }
    }
}

impl ConvScratch {
    /// Subnormal values in every scratch buffer, as the last convolution left them.
    pub(crate) fn subnormal_count(&self) -> usize {
        let lanes: usize = self.lanes.iter().map(|(r, c)| count_subnormal(r) + count_subnormal_complex(c)).sum();
        count_subnormal(&self.padded)
            + count_subnormal(&self.tmp)
            + count_subnormal(&self.row)
            + count_subnormal_complex(&self.spectrum)
            + count_subnormal_complex(&self.transposed)
            + count_subnormal_complex(&self.fft_scratch)
            + lanes
    }
}

/// Number of subnormal values in `values`.
pub(crate) fn count_subnormal(values: &[f32]) -> usize {
    values.iter().filter(|v| v.is_subnormal()).count()
}

fn count_subnormal_complex(values: &[realfft::num_complex::Complex<f32>]) -> usize {
    values.iter().filter(|z| z.re.is_subnormal() || z.im.is_subnormal()).count()
}
