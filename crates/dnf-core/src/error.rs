//! The one error type of dnf-core.

/// Everything that can go wrong when building or stepping a field.
///
/// Every variant carries the offending value, so that the message alone says what to fix.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum DnfError {
    /// A scalar parameter broke its rule, e.g. `tau must be > 0 s, got -1`.
    #[error("{name} must be {rule}, got {value}")]
    InvalidParameter {
        /// The parameter's name as users write it.
        name: &'static str,
        /// The rule it must satisfy, with its unit.
        rule: &'static str,
        /// The value that was given.
        value: f64,
    },
    /// A grid dimension broke its rule.
    #[error("grid must have at least one row and one column, got {rows} x {cols}")]
    EmptyGrid {
        /// Rows given.
        rows: usize,
        /// Columns given.
        cols: usize,
    },
    /// An extent in metres is not a whole number of cells.
    #[error("{name} = {extent_m} m is not a whole number of {cell_size_m} m cells")]
    GridExtent {
        /// Which extent (`width_m` or `depth_m`).
        name: &'static str,
        /// The extent given, metres.
        extent_m: f64,
        /// The cell size given, metres.
        cell_size_m: f64,
    },
    /// An array handed to the field has the wrong number of cells.
    #[error("{what} has {got} values, the field has {expected} ({rows} rows x {cols} cols)")]
    ShapeMismatch {
        /// What was handed in (`stimulus`, `state`, ...).
        what: &'static str,
        /// Number of values given.
        got: usize,
        /// Number of cells of the field.
        expected: usize,
        /// Rows of the field.
        rows: usize,
        /// Columns of the field.
        cols: usize,
    },
    /// An input value is NaN or infinite.
    #[error("{what} value at row {row}, col {col} is not finite: {value}")]
    NonFinite {
        /// What was handed in (`stimulus`, `kernel`, ...).
        what: &'static str,
        /// Row of the first offending value.
        row: usize,
        /// Column of the first offending value.
        col: usize,
        /// The offending value.
        value: f32,
    },
    /// An explicit kernel does not have odd sizes (so it has no centre cell).
    #[error("explicit kernel must have odd sizes so it has a centre cell, got {rows} x {cols} with {len} weights")]
    KernelShape {
        /// Rows given.
        rows: usize,
        /// Columns given.
        cols: usize,
        /// Number of weights given.
        len: usize,
    },
    /// A named kernel's cut-off radius would exceed the sanity bound.
    #[error(
        "kernel radius {radius_cells} cells exceeds the bound of {max_cells} cells (sigma too large for the cell size?)"
    )]
    KernelTooLarge {
        /// Radius the tolerance asked for, in cells.
        radius_cells: usize,
        /// The bound.
        max_cells: usize,
    },
}
