//! [`FieldInfo`]: the user header of the field service.

use iceoryx2::prelude::ZeroCopySend;

wire_struct! {
    /// The user header of `<prefix>/field`, whose payload is the field as a `[f32]` slice of
    /// `rows * cols` activations, row-major: element `r * cols + c` is the cell whose centre is at
    /// `(origin_x_m + (c + 0.5) * cell_size_m, origin_y_m + (r + 0.5) * cell_size_m)` in the table
    /// frame (rows along y, columns along x). 48 bytes, alignment 8.
    ///
    /// In iceoryx2 the user header is a second, fixed-size type of a publish-subscribe service:
    /// `node.service_builder(&name).publish_subscribe::<[f32]>().user_header::<FieldInfo>()` on the
    /// Rust side, `.publish_subscribe(iox2.Slice[ctypes.c_float]).user_header(FieldInfo)` in Python.
    /// Its type name, size and alignment are part of the service's identity like the payload's; a
    /// sender fills it through `sample.user_header_mut()`, a receiver reads `sample.user_header()`.
    #[derive(Debug, Clone, Copy, PartialEq, Default)]
    #[type_name("orr::FieldInfo.v1")]
    pub struct FieldInfo {
        /// Time of the tick the field belongs to: ns since the Unix epoch, `CLOCK_REALTIME`, daemon.
        pub stamp_ns: i64,
        /// The daemon's tick counter (the same as [`Referent::tick`](crate::Referent::tick)).
        pub tick: u64,
        /// Number of rows (cells along y).
        pub rows: u32,
        /// Number of columns (cells along x).
        pub cols: u32,
        /// Edge length of a square cell, m.
        pub cell_size_m: f64,
        /// Table frame x of the grid's corner (the outer corner of cell (0, 0)), m.
        pub origin_x_m: f64,
        /// Table frame y of the grid's corner (the outer corner of cell (0, 0)), m.
        pub origin_y_m: f64,
    }
}

impl FieldInfo {
    /// Number of `f32` elements the payload holds: `rows * cols`.
    #[must_use]
    pub const fn len(&self) -> usize {
        self.rows as usize * self.cols as usize
    }

    /// `true` if the grid has no cells.
    #[must_use]
    pub const fn is_empty(&self) -> bool {
        self.len() == 0
    }
}
