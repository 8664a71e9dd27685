//! FFT convolution: real FFTs along rows (`realfft`), complex FFTs along columns (`rustfft`), kernel spectrum precomputed.
//!
//! A zero border embeds the grid in an `fr x fc` array with `fr >= rows + radius_rows` (and likewise for columns),
//! so the circular convolution never wraps onto the grid; a periodic border uses the grid's own size.

use std::sync::Arc;

use realfft::num_complex::Complex;
use realfft::{ComplexToReal, RealFftPlanner, RealToComplex};
use rustfft::FftPlanner;

use super::{Border, ConvScratch};
use crate::Kernel;

pub(super) struct Fft {
    rows: usize,
    cols: usize,
    fr: usize,
    fc: usize,
    /// Kernel spectrum, transposed: `(fc / 2 + 1) x fr`, scaled by `1 / (fr fc)`.
    kernel_t: Vec<Complex<f32>>,
    r2c: Arc<dyn RealToComplex<f32>>,
    c2r: Arc<dyn ComplexToReal<f32>>,
    col_fwd: Arc<dyn rustfft::Fft<f32>>,
    col_inv: Arc<dyn rustfft::Fft<f32>>,
}

impl std::fmt::Debug for Fft {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Fft")
            .field("rows", &self.rows)
            .field("cols", &self.cols)
            .field("fr", &self.fr)
            .field("fc", &self.fc)
            .finish()
    }
}

/// The smallest length `>= n` whose prime factors are 2, 3, 5 and 7 (fast for rustfft).
fn smooth(n: usize) -> usize {
    (n.max(1)..)
        .find(|&m| {
            let mut m = m;
            for p in [2, 3, 5, 7] {
                while m % p == 0 {
                    m /= p;
                }
            }
            m == 1
        })
        .unwrap_or(n)
}

/// Transform sizes `(fr, fc)` for a shape, kernel and border.
pub(super) fn sizes(rows: usize, cols: usize, kernel: &Kernel, border: Border) -> (usize, usize) {
    match border {
        Border::Zero => (smooth(rows + kernel.radius_rows()), smooth(cols + kernel.radius_cols())),
        Border::Periodic => (rows, cols),
    }
}

impl Fft {
    pub(super) fn new(rows: usize, cols: usize, kernel: &Kernel, border: Border) -> Self {
        let (fr, fc) = sizes(rows, cols, kernel, border);
        let h = fc / 2 + 1;
        let mut rplanner = RealFftPlanner::<f32>::new();
        let mut cplanner = FftPlanner::<f32>::new();
        let mut fft = Self {
            rows,
            cols,
            fr,
            fc,
            kernel_t: Vec::new(),
            r2c: rplanner.plan_fft_forward(fc),
            c2r: rplanner.plan_fft_inverse(fc),
            col_fwd: cplanner.plan_fft_forward(fr),
            col_inv: cplanner.plan_fft_inverse(fr),
        };
        // The kernel wrapped into fr x fc (offsets modulo the size: exact for periodic borders of any kernel size).
        let mut wrapped = vec![0.0_f32; fr * fc];
        let (rr, rc) = (kernel.radius_rows() as isize, kernel.radius_cols() as isize);
        for a in -rr..=rr {
            for b in -rc..=rc {
                let r = a.rem_euclid(fr as isize) as usize;
                let c = b.rem_euclid(fc as isize) as usize;
                wrapped[r * fc + c] += kernel.at(a, b);
            }
        }
        let mut scratch = fft.make_scratch();
        fft.forward(&wrapped, fr, &mut scratch);
        let scale = 1.0 / (fr * fc) as f32;
        fft.kernel_t = scratch.transposed.iter().map(|z| z * scale).collect();
        debug_assert_eq!(fft.kernel_t.len(), h * fr);
        fft
    }

    fn make_scratch(&self) -> ConvScratch {
        let h = self.fc / 2 + 1;
        let len = self.r2c.get_scratch_len().max(self.c2r.get_scratch_len());
        let col = self.col_fwd.get_inplace_scratch_len().max(self.col_inv.get_inplace_scratch_len());
        ConvScratch {
            padded: Vec::new(),
            tmp: Vec::new(),
            spectrum: vec![Complex::default(); self.fr * h],
            transposed: vec![Complex::default(); h * self.fr],
            fft_scratch: vec![Complex::default(); len.max(col)],
            row: vec![0.0; self.fc],
        }
    }

    pub(super) fn init_scratch(&self, s: &mut ConvScratch) {
        *s = self.make_scratch();
    }

    /// 2-D forward transform of the first `src_rows` rows of `src` (`src_rows x fc` real, the rest zero)
    /// into `scratch.transposed` (`h x fr`).
    fn forward(&self, src: &[f32], src_rows: usize, s: &mut ConvScratch) {
        let h = self.fc / 2 + 1;
        for r in 0..self.fr {
            let spec = &mut s.spectrum[r * h..(r + 1) * h];
            if r < src_rows {
                s.row.copy_from_slice(&src[r * self.fc..(r + 1) * self.fc]);
                // Lengths match by construction, so this cannot fail.
                let _ = self.r2c.process_with_scratch(&mut s.row, spec, &mut s.fft_scratch);
            } else {
                spec.fill(Complex::default());
            }
        }
        transpose(&s.spectrum, &mut s.transposed, self.fr, h);
        self.col_fwd.process_with_scratch(&mut s.transposed, &mut s.fft_scratch);
    }

    pub(super) fn run(&self, input: &[f32], output: &mut [f32], s: &mut ConvScratch) {
        let h = self.fc / 2 + 1;
        // Forward rows of the input, zero-extended to fc columns.
        for r in 0..self.fr {
            let spec = &mut s.spectrum[r * h..(r + 1) * h];
            if r < self.rows {
                s.row[..self.cols].copy_from_slice(&input[r * self.cols..(r + 1) * self.cols]);
                s.row[self.cols..].fill(0.0);
                let _ = self.r2c.process_with_scratch(&mut s.row, spec, &mut s.fft_scratch);
            } else {
                spec.fill(Complex::default());
            }
        }
        transpose(&s.spectrum, &mut s.transposed, self.fr, h);
        self.col_fwd.process_with_scratch(&mut s.transposed, &mut s.fft_scratch);
        for (z, k) in s.transposed.iter_mut().zip(&self.kernel_t) {
            *z *= k;
        }
        self.col_inv.process_with_scratch(&mut s.transposed, &mut s.fft_scratch);
        transpose(&s.transposed, &mut s.spectrum, h, self.fr);
        for r in 0..self.rows {
            let spec = &mut s.spectrum[r * h..(r + 1) * h];
            // The DC and Nyquist bins of a real signal's spectrum are real; drop rounding noise so c2r accepts them.
            spec[0].im = 0.0;
            if self.fc.is_multiple_of(2) {
                spec[h - 1].im = 0.0;
            }
            let _ = self.c2r.process_with_scratch(spec, &mut s.row, &mut s.fft_scratch);
            output[r * self.cols..(r + 1) * self.cols].copy_from_slice(&s.row[..self.cols]);
        }
    }
}

/// `dst (cols x rows) = src (rows x cols)` transposed.
fn transpose(src: &[Complex<f32>], dst: &mut [Complex<f32>], rows: usize, cols: usize) {
    for r in 0..rows {
        for c in 0..cols {
            dst[c * rows + r] = src[r * cols + c];
        }
    }
}
