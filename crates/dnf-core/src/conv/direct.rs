//! Direct summation: for each output row, each kernel tap adds a scaled, shifted input row.

use rayon::prelude::*;

use super::PARALLEL_MIN_WORK;
use crate::Kernel;

/// The kernel flipped, so the loops below are plain correlations over the padded input.
#[derive(Debug)]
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

    /// `padded` has a margin of the kernel's radius on every side.
    pub(super) fn run(&self, rows: usize, cols: usize, padded: &[f32], output: &mut [f32]) {
        let pc = cols + self.cols - 1;
        let row = |i: usize, out: &mut [f32]| {
            out.fill(0.0);
            for a in 0..self.rows {
                let prow = &padded[(i + a) * pc..(i + a + 1) * pc];
                for (b, &w) in self.flipped[a * self.cols..(a + 1) * self.cols].iter().enumerate() {
                    // Contiguous axpy: the compiler vectorises this loop.
                    for (o, &x) in out.iter_mut().zip(&prow[b..b + cols]) {
                        *o += w * x;
                    }
                }
            }
        };
        if rows * cols * self.flipped.len() >= PARALLEL_MIN_WORK {
            output.par_chunks_mut(cols).enumerate().for_each(|(i, out)| row(i, out));
        } else {
            output.chunks_mut(cols).enumerate().for_each(|(i, out)| row(i, out));
        }
    }
}
