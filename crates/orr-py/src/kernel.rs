//! `orr.Kernel`: a discretised interaction kernel (named or explicit weights).

use dnf_core::{DEFAULT_CUTOFF, Kernel, KernelSpec, Length};
use numpy::PyArray2;
use numpy::prelude::*;
use pyo3::prelude::*;

use crate::array::{f32_2d, readonly_view};
use crate::errors::{InvalidParameterError, KernelError, dnf_err};

/// A discretised kernel: odd-sized, centred per-cell weights, immutable.
#[pyclass(name = "Kernel", module = "orr", frozen, eq)]
#[derive(PartialEq)]
pub struct PyKernel {
    pub(crate) kernel: Kernel,
    /// The cell size the weights were discretised for, when any width was in metres (then they depend on it).
    pub(crate) cell_size_m: Option<f64>,
}

impl PyKernel {
    fn build(spec: KernelSpec, cell_size_m: f64, cutoff: f64, in_metres: bool) -> PyResult<Self> {
        let kernel = spec.build(cell_size_m, cutoff).map_err(dnf_err)?;
        Ok(Self { kernel, cell_size_m: in_metres.then_some(cell_size_m) })
    }
}

// The signatures spell the default cut-off as a literal so that Python's introspection shows it.
const _: () = assert!(DEFAULT_CUTOFF == 1e-4);

/// Exactly one of a width in metres and a width in cells, named `{name}_m` / `{name}_cells`.
fn length(name: &str, metres: Option<f64>, cells: Option<f64>, default_cells: Option<f64>) -> PyResult<Length> {
    match (metres, cells, default_cells) {
        (Some(m), None, _) => Ok(Length::Metres(m)),
        (None, Some(c), _) => Ok(Length::Cells(c)),
        (None, None, Some(c)) => Ok(Length::Cells(c)),
        (Some(_), Some(_), _) => {
            Err(InvalidParameterError::new_err(format!("give one of {name}_m and {name}_cells, not both")))
        }
        (None, None, None) => Err(InvalidParameterError::new_err(format!("give one of {name}_m and {name}_cells"))),
    }
}

#[pymethods]
impl PyKernel {
    /// Explicit per-cell weights: a 2-D array with odd sizes, centred on the middle cell (copied).
    #[staticmethod]
    fn from_array(weights: &Bound<'_, PyAny>) -> PyResult<Self> {
        let array = f32_2d(weights, "explicit kernel", KernelError::new_err)?;
        let (rows, cols) = (array.shape()[0], array.shape()[1]);
        let values = array.readonly().as_slice()?.to_vec();
        let kernel = Kernel::explicit(rows, cols, values).map_err(dnf_err)?;
        Ok(Self { kernel, cell_size_m: None })
    }

    /// A Gaussian `c / (2 pi sigma^2) exp(-d^2 / (2 sigma^2))` whose integral is `c`.
    #[staticmethod]
    #[pyo3(signature = (*, c, sigma_m = None, sigma_cells = None, cell_size_m = 0.05, cutoff = 1e-4))]
    fn gaussian(
        c: f64,
        sigma_m: Option<f64>,
        sigma_cells: Option<f64>,
        cell_size_m: f64,
        cutoff: f64,
    ) -> PyResult<Self> {
        let sigma = length("sigma", sigma_m, sigma_cells, None)?;
        Self::build(KernelSpec::Gaussian { c, sigma }, cell_size_m, cutoff, sigma_m.is_some())
    }

    /// A difference of Gaussians, excitatory minus inhibitory (global inhibition is `FieldParams.c_glob`).
    #[staticmethod]
    #[pyo3(signature = (*, c_exc, c_inh, sigma_exc_m = None, sigma_exc_cells = None, sigma_inh_m = None,
                        sigma_inh_cells = None, cell_size_m = 0.05, cutoff = 1e-4))]
    #[allow(clippy::too_many_arguments)]
    fn dog(
        c_exc: f64,
        c_inh: f64,
        sigma_exc_m: Option<f64>,
        sigma_exc_cells: Option<f64>,
        sigma_inh_m: Option<f64>,
        sigma_inh_cells: Option<f64>,
        cell_size_m: f64,
        cutoff: f64,
    ) -> PyResult<Self> {
        let sigma_exc = length("sigma_exc", sigma_exc_m, sigma_exc_cells, None)?;
        let sigma_inh = length("sigma_inh", sigma_inh_m, sigma_inh_cells, None)?;
        // The core evaluates a DoG in metres whatever the units, so its weights always depend on the cell size
        // unless both widths are in cells.
        let in_metres = sigma_exc_m.is_some() || sigma_inh_m.is_some();
        Self::build(KernelSpec::Dog { c_exc, sigma_exc, c_inh, sigma_inh }, cell_size_m, cutoff, in_metres)
    }

    /// The true 2-D Mexican hat (negative Laplacian of Gaussian), amplitude `c`.
    #[staticmethod]
    #[pyo3(signature = (*, c, sigma_m = None, sigma_cells = None, cell_size_m = 0.05, cutoff = 1e-4))]
    fn mexican_hat(
        c: f64,
        sigma_m: Option<f64>,
        sigma_cells: Option<f64>,
        cell_size_m: f64,
        cutoff: f64,
    ) -> PyResult<Self> {
        let sigma = length("sigma", sigma_m, sigma_cells, None)?;
        Self::build(KernelSpec::MexicanHat { c, sigma }, cell_size_m, cutoff, sigma_m.is_some())
    }

    /// The paper's Eq. 2 exactly as printed; with no width given, the preset's sigma of 0.7 cells.
    #[staticmethod]
    #[pyo3(signature = (*, sigma_cells = None, sigma_m = None, cell_size_m = 0.05, cutoff = 1e-4))]
    fn paper_eq2(sigma_cells: Option<f64>, sigma_m: Option<f64>, cell_size_m: f64, cutoff: f64) -> PyResult<Self> {
        let sigma = length("sigma", sigma_m, sigma_cells, Some(0.7))?;
        Self::build(KernelSpec::PaperEq2 { sigma }, cell_size_m, cutoff, sigma_m.is_some())
    }

    /// The weights as a read-only float32 array of shape `(rows, cols)`, a view of the kernel (no copy).
    #[getter]
    fn weights<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyArray2<f32>>> {
        let kernel = &slf.get().kernel;
        // SAFETY: the kernel is frozen: its weights are never moved or changed while the object lives.
        unsafe { readonly_view(kernel.weights(), (kernel.rows(), kernel.cols()), slf.clone().into_any()) }
    }

    /// `(rows, cols)`, both odd.
    #[getter]
    fn shape(&self) -> (usize, usize) {
        (self.kernel.rows(), self.kernel.cols())
    }

    /// Sum of the weights.
    #[getter]
    fn sum(&self) -> f64 {
        self.kernel.sum()
    }

    /// The cell size in metres the weights were discretised for, or None when they do not depend on it.
    #[getter]
    fn cell_size_m(&self) -> Option<f64> {
        self.cell_size_m
    }

    fn __repr__(&self) -> String {
        let cell = self.cell_size_m.map(|c| format!(", cell_size_m={c:?}")).unwrap_or_default();
        format!("Kernel(shape=({}, {}), sum={:?}{cell})", self.kernel.rows(), self.kernel.cols(), self.kernel.sum())
    }
}
