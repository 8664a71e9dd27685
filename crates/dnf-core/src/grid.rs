//! The grid: a rectangle of square cells with a physical size.

use serde::{Deserialize, Serialize};

use crate::DnfError;

/// A 2-D grid of square cells, row-major, with a physical cell size.
///
/// Row `r` spans `y` in `[r, r + 1) * cell_size_m`, column `c` spans `x` in `[c, c + 1) * cell_size_m`;
/// the value of cell `(r, c)` lives at index `r * cols + c` and stands for the cell's centre.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Grid {
    /// Number of rows (along y).
    pub rows: usize,
    /// Number of columns (along x).
    pub cols: usize,
    /// Edge length of one square cell, metres.
    pub cell_size_m: f64,
}

impl Grid {
    /// A grid of `rows x cols` cells of `cell_size_m` metres.
    ///
    /// # Errors
    /// [`DnfError::EmptyGrid`] for a zero dimension, [`DnfError::InvalidParameter`] for a cell size
    /// that is not finite and > 0.
    pub fn new(rows: usize, cols: usize, cell_size_m: f64) -> Result<Self, DnfError> {
        if rows == 0 || cols == 0 {
            return Err(DnfError::EmptyGrid { rows, cols });
        }
        if !(cell_size_m.is_finite() && cell_size_m > 0.0) {
            return Err(DnfError::InvalidParameter {
                name: "cell_size_m",
                rule: "finite and > 0 m",
                value: cell_size_m,
            });
        }
        Ok(Self { rows, cols, cell_size_m })
    }

    /// The grid covering `width_m x depth_m` (x by y) with cells of `cell_size_m`.
    ///
    /// # Errors
    /// [`DnfError::GridExtent`] if an extent is not a whole number of cells (to 1e-6 relative).
    pub fn covering(width_m: f64, depth_m: f64, cell_size_m: f64) -> Result<Self, DnfError> {
        let count = |name, extent_m: f64| {
            if !(extent_m.is_finite() && extent_m > 0.0) {
                return Err(DnfError::InvalidParameter { name, rule: "finite and > 0 m", value: extent_m });
            }
            let n = extent_m / cell_size_m;
            let rounded = n.round();
            if !(cell_size_m.is_finite() && cell_size_m > 0.0) {
                return Err(DnfError::InvalidParameter {
                    name: "cell_size_m",
                    rule: "finite and > 0 m",
                    value: cell_size_m,
                });
            }
            if rounded < 1.0 || (n - rounded).abs() > 1e-6 * n.max(1.0) {
                return Err(DnfError::GridExtent { name, extent_m, cell_size_m });
            }
            Ok(rounded as usize)
        };
        let cols = count("width_m", width_m)?;
        let rows = count("depth_m", depth_m)?;
        Self::new(rows, cols, cell_size_m)
    }

    /// The paper's grid: 2.0 m x 1.0 m at 0.05 m, 40 columns x 20 rows = 800 units (Table I).
    pub fn paper() -> Self {
        Self { rows: 20, cols: 40, cell_size_m: 0.05 }
    }

    /// Number of cells.
    pub fn cells(&self) -> usize {
        self.rows * self.cols
    }

    /// Area of one cell, square metres.
    pub fn cell_area_m2(&self) -> f64 {
        self.cell_size_m * self.cell_size_m
    }

    /// Width (extent along x), metres.
    pub fn width_m(&self) -> f64 {
        self.cols as f64 * self.cell_size_m
    }

    /// Depth (extent along y), metres.
    pub fn depth_m(&self) -> f64 {
        self.rows as f64 * self.cell_size_m
    }

    /// Centre of cell `(row, col)` as `(x_m, y_m)`.
    pub fn cell_centre_m(&self, row: usize, col: usize) -> (f64, f64) {
        ((col as f64 + 0.5) * self.cell_size_m, (row as f64 + 0.5) * self.cell_size_m)
    }

    /// The cell containing `(x_m, y_m)`, or `None` outside the grid.
    pub fn cell_at(&self, x_m: f64, y_m: f64) -> Option<(usize, usize)> {
        let c = (x_m / self.cell_size_m).floor();
        let r = (y_m / self.cell_size_m).floor();
        (c >= 0.0 && r >= 0.0 && (c as usize) < self.cols && (r as usize) < self.rows)
            .then_some((r as usize, c as usize))
    }
}
