//! Direct summation: for each output row, each kernel tap adds a scaled, shifted input row.

use rayon::prelude::*;

use super::PARALLEL_MIN_WORK;
use crate::Kernel;
use crate::simd::multiversion;

/// The kernel flipped, so the loops below are plain correlations over the padded input.
#[derive(Debug, Clone)]
pub(super) struct Direct {
    rows: usize,
    cols: usize,
    flipped: Vec<f32>,
}

impl Direct {
    pub(super) fn new(kernel: &Kernel) -> Self {
        let mut flipped = kernel.weights().to_vec();
        flipped.reverse();
        Self { rows: kernel.rows(), cols: kernel.cols(), flipped }
    }

    /// The flipped taps.
    pub(super) fn coefficients(&self) -> &[f32] {
        &self.flipped
    }

    /// `padded` has a margin of the kernel's radius on every side.
    pub(super) fn run(&self, rows: usize, cols: usize, padded: &[f32], output: &mut [f32]) {
        let pc = cols + self.cols - 1;
        let window = (self.rows - 1) * pc + cols + self.cols - 1;
        let row = |i: usize, out: &mut [f32]| {
            correlate_row(&self.flipped, self.cols, &padded[i * pc..i * pc + window], pc, out);
        };
        if rows * cols * self.flipped.len() >= PARALLEL_MIN_WORK {
            output.par_chunks_mut(cols).enumerate().for_each(|(i, out)| row(i, out));
        } else {
            output.chunks_mut(cols).enumerate().for_each(|(i, out)| row(i, out));
        }
    }
}

multiversion! {
    /// One output row: `out[j] = sum_{a, b} taps[a, b] window[a * pc + b + j]`, tap by tap as contiguous axpys
    /// (the compiler vectorises the inner loop). `window` starts at the row's first padded input row.
    fn correlate_row(taps: &[f32], kcols: usize, window: &[f32], pc: usize, out: &mut [f32]) {
        let cols = out.len();
        out.fill(0.0);
        for (a, krow) in taps.chunks_exact(kcols).enumerate() {
            let prow = &window[a * pc..a * pc + cols + kcols - 1];
            for (b, &w) in krow.iter().enumerate() {
                for (o, &x) in out.iter_mut().zip(&prow[b..b + cols]) {
                    *o += w * x;
                }
            }
        }
    }
}
