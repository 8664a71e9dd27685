//! Readouts of a field: the softmax of Eq. 7, the most active unit, the margin between peaks.

use crate::Grid;

/// The most active unit of a field.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Peak {
    /// Row-major index.
    pub index: usize,
    /// Row (along y).
    pub row: usize,
    /// Column (along x).
    pub col: usize,
    /// Cell centre x, metres.
    pub x_m: f64,
    /// Cell centre y, metres.
    pub y_m: f64,
    /// Activation at the unit.
    pub u: f32,
}

/// Index and value of the largest value (the first one on ties). `values` must not be empty.
///
/// # Panics
/// If `values` is empty.
pub fn argmax(values: &[f32]) -> (usize, f32) {
    assert!(!values.is_empty(), "argmax of an empty slice");
    // The maximum by a vectorised scan, then its first index: the same answer as a sequential `>` scan.
    let max = crate::simd::max_value(values);
    let index = values.iter().position(|&v| v == max).unwrap_or(0);
    (index, values[index])
}

/// The most active unit of `values` on `grid`.
///
/// # Panics
/// If `values` does not have one value per cell.
pub fn peak(grid: &Grid, values: &[f32]) -> Peak {
    assert_eq!(values.len(), grid.cells(), "one value per cell");
    let (index, u) = argmax(values);
    let (row, col) = (index / grid.cols, index % grid.cols);
    let (x_m, y_m) = grid.cell_centre_m(row, col);
    Peak { index, row, col, x_m, y_m, u }
}

/// `out = softmax(values / temperature)`, computed as `exp((v - max) / T) / sum`, so it never overflows.
///
/// # Panics
/// If the lengths differ or `temperature` is not > 0.
pub fn softmax(values: &[f32], temperature: f32, out: &mut [f32]) {
    assert_eq!(values.len(), out.len(), "softmax output must match the input");
    assert!(temperature > 0.0, "softmax temperature must be > 0, got {temperature}");
    if values.is_empty() {
        return;
    }
    let max = crate::simd::max_value(values);
    let sum = crate::simd::exp_shifted(values, max, temperature, out);
    crate::simd::scale((1.0 / sum) as f32, out);
}

/// Local maxima of `values` (a cell not below any of its 8 neighbours and above those before it in
/// row-major order, so a plateau counts once), as `(index, value)` sorted from highest.
pub fn local_maxima(grid: &Grid, values: &[f32]) -> Vec<(usize, f32)> {
    let (rows, cols) = (grid.rows as isize, grid.cols as isize);
    let mut maxima = Vec::new();
    for r in 0..rows {
        for c in 0..cols {
            let v = values[(r * cols + c) as usize];
            let mut is_max = true;
            'n: for dr in -1..=1 {
                for dc in -1..=1 {
                    let (nr, nc) = (r + dr, c + dc);
                    if (dr, dc) == (0, 0) || nr < 0 || nc < 0 || nr >= rows || nc >= cols {
                        continue;
                    }
                    let n = values[(nr * cols + nc) as usize];
                    let before = (nr, nc) < (r, c);
                    if n > v || (before && n == v) {
                        is_max = false;
                        break 'n;
                    }
                }
            }
            if is_max {
                maxima.push(((r * cols + c) as usize, v));
            }
        }
    }
    maxima.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.0.cmp(&b.0)));
    maxima
}

/// Highest local maximum minus the second highest, `None` when there is only one.
pub fn margin(grid: &Grid, values: &[f32]) -> Option<f32> {
    let m = local_maxima(grid, values);
    (m.len() >= 2).then(|| m[0].1 - m[1].1)
}
