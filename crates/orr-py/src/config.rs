//! `orr.RecognizerConfig`: the recogniser's configuration (the recommended or the paper preset, or TOML).

use orr_core::RecognizerConfig;
use pyo3::prelude::*;

use crate::errors::config_err;
use crate::params::PyFieldParams;

/// The recogniser's configuration, validated: the recommended preset (the default), the paper preset, or a TOML
/// document's `[recognizer]` table.
#[pyclass(name = "RecognizerConfig", module = "orr", frozen, eq)]
#[derive(PartialEq)]
pub struct PyRecognizerConfig(pub(crate) RecognizerConfig);

#[pymethods]
impl PyRecognizerConfig {
    /// The recommended preset (`configs/recommended.toml`), the default.
    #[new]
    fn new() -> Self {
        Self(RecognizerConfig::default())
    }

    /// The recommended preset (`configs/recommended.toml`; docs/EVALUATION.md has the evidence).
    #[staticmethod]
    fn recommended() -> Self {
        Self(RecognizerConfig::recommended())
    }

    /// The paper preset: Table I, with the choices the paper leaves open as docs/MODEL.md states them.
    #[staticmethod]
    fn paper() -> Self {
        Self(RecognizerConfig::paper())
    }

    /// Reads a TOML file; its `[recognizer]` table (absent: the recommended preset) is used, other tables are
    /// ignored.
    #[staticmethod]
    fn from_toml(path: std::path::PathBuf) -> PyResult<Self> {
        let text = std::fs::read_to_string(&path)?;
        RecognizerConfig::from_toml_str(&text).map(Self).map_err(config_err)
    }

    /// Parses a TOML document (see `from_toml`).
    #[staticmethod]
    fn from_toml_str(text: &str) -> PyResult<Self> {
        RecognizerConfig::from_toml_str(text).map(Self).map_err(config_err)
    }

    /// The config as a TOML document with a `[recognizer]` table.
    fn to_toml(&self) -> String {
        self.0.to_toml_string()
    }

    /// Tick length, seconds.
    #[getter]
    fn dt(&self) -> f64 {
        self.0.dt_secs
    }

    /// A cue older than this stops stimulating, seconds.
    #[getter]
    fn cue_timeout(&self) -> f64 {
        self.0.cue_timeout_secs
    }

    /// At most this many persons are tracked at once.
    #[getter]
    fn max_persons(&self) -> usize {
        self.0.max_persons
    }

    /// Names of the cue sources, in index order (the paper preset: `["gaze", "pointing"]`).
    #[getter]
    fn modalities(&self) -> Vec<String> {
        self.0.modalities.iter().map(|m| m.name.clone()).collect()
    }

    /// Consecutive ticks the same object must be selected to be recognised.
    #[getter]
    fn n_consecutive(&self) -> u32 {
        self.0.recognition.n_consecutive
    }

    /// Table extent along x, metres.
    #[getter]
    fn width_m(&self) -> f64 {
        self.0.table.width_m
    }

    /// Table extent along y, metres.
    #[getter]
    fn depth_m(&self) -> f64 {
        self.0.table.depth_m
    }

    /// Field cell size, metres.
    #[getter]
    fn cell_size_m(&self) -> f64 {
        self.0.table.cell_size_m
    }

    /// The field's parameters.
    #[getter]
    fn field_params(&self) -> PyFieldParams {
        PyFieldParams(self.0.field)
    }

    fn __repr__(&self) -> String {
        let c = &self.0;
        format!(
            "RecognizerConfig(dt={:?}, table={:?} m x {:?} m at {:?} m, modalities={:?}, n_consecutive={}, \
             max_persons={})",
            c.dt_secs,
            c.table.width_m,
            c.table.depth_m,
            c.table.cell_size_m,
            self.modalities(),
            c.recognition.n_consecutive,
            c.max_persons
        )
    }
}
