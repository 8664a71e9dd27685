//! `orr._orr`: the native half of the `orr` Python package (the pure-Python half lives in `python/orr`).
//!
//! One file per wrapped type, each a thin newtype over the core type: [`params`] (`orr.FieldParams`),
//! [`kernel`] (`orr.Kernel`), [`field`] (`orr.Field`), [`config`] (`orr.RecognizerConfig`), [`object`]
//! (`orr.Object`), [`referent`] (`orr.Referent`), [`recognizer`] (`orr.Recognizer`); [`errors`] maps the
//! core's error kinds to one Python exception each, all `ValueError`s. Arrays cross as numpy float32: inputs that already are
//! C-contiguous float32 are read in place, outputs are read-only views of Rust memory where it is safe.
//!
//! The crate is built by maturin (`pip install ./crates/orr-py`); `cargo build` alone builds the Rust side.

mod array;
pub mod config;
pub mod errors;
pub mod field;
pub mod kernel;
pub mod object;
pub mod params;
pub mod recognizer;
pub mod referent;

use pyo3::prelude::*;

/// The native module, imported as `orr._orr` and re-exported by `orr/__init__.py`.
#[pymodule]
fn _orr(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    errors::register(m)?;
    m.add_class::<params::PyFieldParams>()?;
    m.add_class::<kernel::PyKernel>()?;
    m.add_class::<field::PyField>()?;
    m.add_class::<config::PyRecognizerConfig>()?;
    m.add_class::<object::PyTableObject>()?;
    m.add_class::<referent::PyReferent>()?;
    m.add_class::<recognizer::PyRecognizer>()?;
    Ok(())
}
