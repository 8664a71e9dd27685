//! The naive, obviously correct convolution every engine is tested against (f64 accumulation).

use super::Border;
use crate::Kernel;

/// `out[i, j] = sum_{a, b} k[a, b] in[i - a, j - b]` over kernel offsets `(a, b)`, summed in f64.
///
/// Slow on purpose: one loop per index, no tricks. For tests and for checking other implementations.
///
/// # Panics
/// If `input` does not have `rows * cols` values.
pub fn convolve(input: &[f32], rows: usize, cols: usize, kernel: &Kernel, border: Border) -> Vec<f32> {
    assert_eq!(input.len(), rows * cols, "input must have rows * cols values");
    let (rr, rc) = (kernel.radius_rows() as isize, kernel.radius_cols() as isize);
    let mut out = vec![0.0_f32; rows * cols];
    for i in 0..rows as isize {
        for j in 0..cols as isize {
            let mut acc = 0.0_f64;
            for a in -rr..=rr {
                for b in -rc..=rc {
                    let (mut si, mut sj) = (i - a, j - b);
                    match border {
                        Border::Zero => {
                            if si < 0 || sj < 0 || si >= rows as isize || sj >= cols as isize {
                                continue;
                            }
                        }
                        Border::Periodic => {
                            si = si.rem_euclid(rows as isize);
                            sj = sj.rem_euclid(cols as isize);
                        }
                    }
                    acc += f64::from(kernel.at(a, b)) * f64::from(input[si as usize * cols + sj as usize]);
                }
            }
            out[i as usize * cols + j as usize] = acc as f32;
        }
    }
    out
}
