//! FFT convolution: real FFTs along rows (`realfft`), complex FFTs along columns (`rustfft`), kernel spectrum precomputed.
//!
//! A zero border embeds the grid in an `fr x fc` array with `fr >= rows + radius_rows` (and likewise for columns),
//! so the circular convolution never wraps onto the grid; a periodic border uses the grid's own size.

use std::sync::Arc;

use realfft::num_complex::Complex;
use realfft::{ComplexToReal, RealFftPlanner, RealToComplex};
use rustfft::FftPlanner;

use rayon::prelude::*;

use super::{Border, ConvScratch, PARALLEL_MIN_WORK};

/// FFT plans with at least this much work (`8 n log2 n`) split their passes over rayon's threads.
const FFT_PARALLEL_MIN_WORK: f64 = (PARALLEL_MIN_WORK as f64) * 64.0;
use crate::Kernel;

#[derive(Clone)]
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
    /// Row and column passes split over rayon threads (large transforms only).
    parallel: bool,
}

/// At most this many threads share one transform.
const MAX_LANES: usize = 8;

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

/// Relative cost of an FFT of length `n` (`n log2 n` times a penalty per factor 3, 5 or 7), or `None` if `n` has a
/// prime factor above 7.
///
/// rustfft's hand-written AVX butterflies make powers of two the fastest per point, factors of 3 a little slower,
/// one factor of 5 about as cheap as a 3, and a second 5 or any 7 far slower. Measured on the benches' machine
/// (rustfft 6, f32, complex, ns per point): 32: 0.41, 30: 1.70, 54: 0.57, 64: 0.47, 150: 1.75, 160: 0.77,
/// 162: 0.90, 192: 0.78, 250: 2.17, 256: 0.88, 320: 0.81, 324: 1.25, 512: 0.83. The penalties below reproduce
/// the order of those numbers, so the padded sizes prefer 160 to 162 and 320 to 324.
fn fft_cost(n: usize) -> Option<f64> {
    let mut m = n;
    let mut penalty = 1.0;
    // (factor, penalty of its first occurrence, of each further one)
    for (p, first, more) in [(2, 0.0, 0.0), (3, 0.05, 0.05), (5, 0.1, 0.6), (7, 0.6, 0.6)] {
        let mut seen = false;
        while m.is_multiple_of(p) {
            m /= p;
            penalty += if seen { more } else { first };
            seen = true;
        }
    }
    (m == 1).then(|| n as f64 * (n as f64).log2().max(1.0) * penalty)
}

/// The length `>= n` (up to 1.5 n, factors 2, 3, 5, 7 only) of the smallest [`fft_cost`].
fn fast_len(n: usize) -> usize {
    let n = n.max(1);
    (n..=n + n / 2 + 2)
        .filter_map(|m| fft_cost(m).map(|c| (m, c)))
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map_or(n, |(m, _)| m)
}

/// Transform sizes `(fr, fc)` for a shape, kernel and border.
pub(super) fn sizes(rows: usize, cols: usize, kernel: &Kernel, border: Border) -> (usize, usize) {
    match border {
        Border::Zero => (fast_len(rows + kernel.radius_rows()), fast_len(cols + kernel.radius_cols())),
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
            // About 8 n log2 n multiply-adds per convolution, against a threshold far above the other engines':
            // on the 2-core machine of docs/PERFORMANCE.md the two-thread FFT was slower than one thread at
            // 200 x 100 (200 vs 141 us) and 400 x 200 (742 vs 622 us), so it is kept for far larger grids.
            parallel: 8.0 * (fr * fc) as f64 * ((fr * fc) as f64).log2() >= FFT_PARALLEL_MIN_WORK,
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

    /// The kernel spectrum.
    pub(super) fn coefficients(&self) -> &[Complex<f32>] {
        &self.kernel_t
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
            lanes: if self.parallel {
                let lanes = rayon::current_num_threads().clamp(1, MAX_LANES);
                vec![(vec![0.0; self.fc], vec![Complex::default(); len.max(col)]); lanes]
            } else {
                Vec::new()
            },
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
        transpose(&s.spectrum, &mut s.transposed, (self.fr, h), self.fr);
        self.col_fwd.process_with_scratch(&mut s.transposed, &mut s.fft_scratch);
    }

    pub(super) fn run(&self, input: &[f32], output: &mut [f32], s: &mut ConvScratch) {
        if self.parallel && !s.lanes.is_empty() {
            return self.run_parallel(input, output, s);
        }
        let h = self.fc / 2 + 1;
        // Rows at and below `rows` are zero: only the first `rows` spectra are computed and transposed, the
        // rest of each column is zero-filled.
        for r in 0..self.rows {
            let spec = &mut s.spectrum[r * h..(r + 1) * h];
            s.row[..self.cols].copy_from_slice(&input[r * self.cols..(r + 1) * self.cols]);
            s.row[self.cols..].fill(0.0);
            let _ = self.r2c.process_with_scratch(&mut s.row, spec, &mut s.fft_scratch);
        }
        transpose(&s.spectrum, &mut s.transposed, (self.rows, h), self.fr);
        self.col_fwd.process_with_scratch(&mut s.transposed, &mut s.fft_scratch);
        for (z, k) in s.transposed.iter_mut().zip(&self.kernel_t) {
            *z *= k;
        }
        self.col_inv.process_with_scratch(&mut s.transposed, &mut s.fft_scratch);
        // Only the first `rows` output rows are kept: transpose just those.
        transpose_prefix(&s.transposed, &mut s.spectrum, (h, self.fr), self.rows);
        for r in 0..self.rows {
            let spec = &mut s.spectrum[r * h..(r + 1) * h];
            self.inverse_row(spec, &mut s.row, &mut s.fft_scratch);
            output[r * self.cols..(r + 1) * self.cols].copy_from_slice(&s.row[..self.cols]);
        }
    }

    /// The inverse real FFT of one spectrum row into `row`.
    fn inverse_row(&self, spec: &mut [Complex<f32>], row: &mut [f32], scratch: &mut [Complex<f32>]) {
        let h = spec.len();
        // The DC and Nyquist bins of a real signal's spectrum are real; drop rounding noise so c2r accepts them.
        spec[0].im = 0.0;
        if self.fc.is_multiple_of(2) {
            spec[h - 1].im = 0.0;
        }
        let _ = self.c2r.process_with_scratch(spec, row, scratch);
    }

    /// [`Fft::run`] with the row passes and the column passes (forward, product, inverse) split into one
    /// contiguous block per lane, each lane with its own buffers: the same transforms, so the same result.
    fn run_parallel(&self, input: &[f32], output: &mut [f32], s: &mut ConvScratch) {
        let h = self.fc / 2 + 1;
        let lanes = s.lanes.len();
        let (rows, cols) = (self.rows, self.cols);
        let rows_per = rows.div_ceil(lanes);
        s.spectrum[..rows * h].par_chunks_mut(rows_per * h).zip(s.lanes.par_iter_mut()).enumerate().for_each(
            |(k, (block, (row, scratch)))| {
                for (j, spec) in block.chunks_exact_mut(h).enumerate() {
                    let r = k * rows_per + j;
                    row[..cols].copy_from_slice(&input[r * cols..(r + 1) * cols]);
                    row[cols..].fill(0.0);
                    let _ = self.r2c.process_with_scratch(row, spec, scratch);
                }
            },
        );
        transpose(&s.spectrum, &mut s.transposed, (rows, h), self.fr);
        let cols_per = h.div_ceil(lanes);
        s.transposed
            .par_chunks_mut(cols_per * self.fr)
            .zip(self.kernel_t.par_chunks(cols_per * self.fr))
            .zip(s.lanes.par_iter_mut())
            .for_each(|((block, kernel), (_, scratch))| {
                self.col_fwd.process_with_scratch(block, scratch);
                for (z, k) in block.iter_mut().zip(kernel) {
                    *z *= k;
                }
                self.col_inv.process_with_scratch(block, scratch);
            });
        transpose_prefix(&s.transposed, &mut s.spectrum, (h, self.fr), rows);
        s.spectrum[..rows * h]
            .par_chunks_mut(rows_per * h)
            .zip(output.par_chunks_mut(rows_per * cols))
            .zip(s.lanes.par_iter_mut())
            .for_each(|((block, out), (row, scratch))| {
                for (spec, o) in block.chunks_exact_mut(h).zip(out.chunks_exact_mut(cols)) {
                    self.inverse_row(spec, row, scratch);
                    o.copy_from_slice(&row[..cols]);
                }
            });
    }
}

/// Tile edge of the transposes: 8 x 8 complex values (512 bytes) stay in L1 and the loops have constant bounds.
const TILE: usize = 8;

/// The first `rows` rows of `src` (`rows x cols` of a `cols`-wide array) transposed into `dst` (`cols` rows of
/// `dst_cols` values); entries `rows..dst_cols` of every `dst` row are zeroed.
fn transpose(src: &[Complex<f32>], dst: &mut [Complex<f32>], (rows, cols): (usize, usize), dst_cols: usize) {
    debug_assert!(src.len() >= rows * cols && dst.len() >= cols * dst_cols && rows <= dst_cols);
    tiles(src, cols, dst, dst_cols, (rows, cols));
    if rows < dst_cols {
        for d in dst.chunks_exact_mut(dst_cols).take(cols) {
            d[rows..].fill(Complex::default());
        }
    }
}

/// The first `keep` columns of `src` (`rows x cols`) transposed into `dst` (`keep` rows of `rows` values).
fn transpose_prefix(src: &[Complex<f32>], dst: &mut [Complex<f32>], (rows, cols): (usize, usize), keep: usize) {
    debug_assert!(src.len() >= rows * cols && dst.len() >= keep * rows && keep <= cols);
    tiles(src, cols, dst, rows, (rows, keep));
}

/// `dst[c * dst_stride + r] = src[r * src_stride + c]` for `r < rows`, `c < cols`, tile by tile.
fn tiles(
    src: &[Complex<f32>],
    src_stride: usize,
    dst: &mut [Complex<f32>],
    dst_stride: usize,
    (rows, cols): (usize, usize),
) {
    let mut tile = [[Complex::<f32>::default(); TILE]; TILE];
    for r0 in (0..rows).step_by(TILE) {
        let bh = TILE.min(rows - r0);
        for c0 in (0..cols).step_by(TILE) {
            let bw = TILE.min(cols - c0);
            for (i, line) in src[r0 * src_stride + c0..].chunks(src_stride).take(bh).enumerate() {
                for (j, &v) in line[..bw].iter().enumerate() {
                    tile[j][i] = v;
                }
            }
            for (j, t) in tile.iter().take(bw).enumerate() {
                let start = (c0 + j) * dst_stride + r0;
                dst[start..start + bh].copy_from_slice(&t[..bh]);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::fast_len;

    #[test]
    fn padded_lengths_follow_the_measured_speeds() {
        // The paper size (20 + 10 rows, 40 + 10 columns), 1 cm (100 + 51, 200 + 51), 5 mm (200 + 102, 400 + 102).
        let picked: Vec<usize> = [30, 50, 151, 251, 302, 502].into_iter().map(fast_len).collect();
        assert_eq!(picked, [32, 54, 160, 256, 320, 512]);
        // Two factors of 5 (250) or a 7 lose to a slightly longer power of two.
        assert_eq!(fast_len(245), 256);
    }
}
