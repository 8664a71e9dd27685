//! `orr.Object`: an object on the table.

use orr_core::Object;
use pyo3::prelude::*;

/// An object on the table: id, centre `(x, y)` and footprint radius in metres (table frame), and a label.
#[pyclass(name = "Object", module = "orr", frozen, eq)]
#[derive(PartialEq)]
pub struct PyTableObject(pub(crate) Object);

#[pymethods]
impl PyTableObject {
    /// An object; validated when handed to a recogniser.
    #[new]
    #[pyo3(signature = (id, x, y, radius, *, label = String::new()))]
    fn new(id: u32, x: f64, y: f64, radius: f64, label: String) -> Self {
        Self(Object { id, x_m: x, y_m: y, radius_m: radius, label })
    }

    /// The caller's id, unique within a recogniser.
    #[getter]
    fn id(&self) -> u32 {
        self.0.id
    }

    /// Centre x, metres.
    #[getter]
    fn x(&self) -> f64 {
        self.0.x_m
    }

    /// Centre y, metres.
    #[getter]
    fn y(&self) -> f64 {
        self.0.y_m
    }

    /// Footprint radius, metres.
    #[getter]
    fn radius(&self) -> f64 {
        self.0.radius_m
    }

    /// Human-readable label.
    #[getter]
    fn label(&self) -> &str {
        &self.0.label
    }

    fn __repr__(&self) -> String {
        let o = &self.0;
        format!("Object(id={}, x={:?}, y={:?}, radius={:?}, label={:?})", o.id, o.x_m, o.y_m, o.radius_m, o.label)
    }
}
