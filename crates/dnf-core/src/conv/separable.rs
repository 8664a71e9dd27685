//! Separable passes: the kernel as a sum of rank-1 products from its SVD (exact rank 1 for a Gaussian, 2 for a DoG).

use nalgebra::DMatrix;
use rayon::prelude::*;

use super::{PARALLEL_MIN_WORK, SEPARABLE_TOLERANCE};
use crate::Kernel;
use crate::simd::multiversion;

#[derive(Debug, Clone)]
pub(super) struct Separable {
    /// Per rank: (column factor of length kernel rows, row factor of length kernel cols), both flipped.
    factors: Vec<(Vec<f32>, Vec<f32>)>,
    krows: usize,
    kcols: usize,
}

impl Separable {
    /// The smallest rank whose dropped part sums to at most [`SEPARABLE_TOLERANCE`] of the kernel's absolute sum,
    /// or `None` when that needs more than half the kernel's smaller size (then direct or FFT is better).
    /// Every factor, column and row factors of each rank in turn.
    pub(super) fn coefficients(&self) -> impl Iterator<Item = &[f32]> {
        self.factors.iter().flat_map(|(c, r)| [c.as_slice(), r.as_slice()])
    }

    pub(super) fn new(kernel: &Kernel) -> Option<Self> {
        let (kr, kc) = (kernel.rows(), kernel.cols());
        // Flipped kernel: the passes are correlations over the padded input.
        let m = DMatrix::from_fn(kr, kc, |r, c| f64::from(kernel.weights()[(kr - 1 - r) * kc + (kc - 1 - c)]));
        let total: f64 = m.iter().map(|v| v.abs()).sum();
        let max_rank = (kr.min(kc) / 2).max(1);
        let svd = m.clone().svd(true, true);
        let (u, vt) = (svd.u?, svd.v_t?);
        let mut order: Vec<usize> = (0..svd.singular_values.len()).collect();
        order.sort_by(|&a, &b| svd.singular_values[b].total_cmp(&svd.singular_values[a]));
        let mut approx = DMatrix::<f64>::zeros(kr, kc);
        let mut factors = Vec::new();
        for &i in order.iter().take(max_rank) {
            let s = svd.singular_values[i];
            let col: Vec<f64> = u.column(i).iter().map(|v| v * s.sqrt()).collect();
            let row: Vec<f64> = vt.row(i).iter().map(|v| v * s.sqrt()).collect();
            for r in 0..kr {
                for c in 0..kc {
                    approx[(r, c)] += col[r] * row[c];
                }
            }
            factors.push((col.iter().map(|&v| v as f32).collect(), row.iter().map(|&v| v as f32).collect()));
            let err: f64 = (&m - &approx).iter().map(|v| v.abs()).sum();
            if err <= SEPARABLE_TOLERANCE * total.max(f64::MIN_POSITIVE) {
                return Some(Self { factors, krows: kr, kcols: kc });
            }
        }
        None
    }

    pub(super) fn rank(&self) -> usize {
        self.factors.len()
    }

    /// `padded`: input with the kernel's radius as margin; `tmp`: padded rows x cols.
    pub(super) fn run(&self, rows: usize, cols: usize, padded: &[f32], tmp: &mut [f32], output: &mut [f32]) {
        let pc = cols + self.kcols - 1;
        let parallel = rows * cols * self.rank() * (self.krows + self.kcols) >= PARALLEL_MIN_WORK;
        output.fill(0.0);
        for (colf, rowf) in &self.factors {
            // Horizontal pass over every padded row into tmp (padded rows x cols).
            let hpass = |p: usize, t: &mut [f32]| hpass_row(rowf, &padded[p * pc..(p + 1) * pc], t);
            // Vertical pass: each output row adds scaled tmp rows.
            let vpass = |i: usize, out: &mut [f32], tmp: &[f32]| {
                vpass_row(colf, &tmp[i * cols..(i + colf.len()) * cols], out);
            };
            if parallel {
                tmp.par_chunks_mut(cols).enumerate().for_each(|(p, t)| hpass(p, t));
                let tmp = &*tmp;
                output.par_chunks_mut(cols).enumerate().for_each(|(i, out)| vpass(i, out, tmp));
            } else {
                tmp.chunks_mut(cols).enumerate().for_each(|(p, t)| hpass(p, t));
                let tmp = &*tmp;
                output.chunks_mut(cols).enumerate().for_each(|(i, out)| vpass(i, out, tmp));
            }
        }
    }
}

multiversion! {
    /// `t[j] = sum_b rowf[b] prow[b + j]` (contiguous axpys).
    fn hpass_row(rowf: &[f32], prow: &[f32], t: &mut [f32]) {
        let cols = t.len();
        t.fill(0.0);
        for (b, &w) in rowf.iter().enumerate() {
            for (o, &x) in t.iter_mut().zip(&prow[b..b + cols]) {
                *o += w * x;
            }
        }
    }
}

multiversion! {
    /// `out[j] += sum_a colf[a] window[a * cols + j]`, `window` starting at the output row's first tmp row.
    fn vpass_row(colf: &[f32], window: &[f32], out: &mut [f32]) {
        for (&w, trow) in colf.iter().zip(window.chunks_exact(out.len())) {
            for (o, &x) in out.iter_mut().zip(trow) {
                *o += w * x;
            }
        }
    }
}
