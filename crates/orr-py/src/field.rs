//! `orr.Field`: a 2-D dynamic neural field with its memory field.

use dnf_core::{Border, DEFAULT_CUTOFF, Engine, Field, FieldParams, Grid, KernelSpec};
use numpy::PyArray2;
use numpy::prelude::*;
use pyo3::prelude::*;

use crate::array::{f32_2d, readonly_view, shape_str};
use crate::errors::{InvalidParameterError, KernelError, OrrError, ShapeError, dnf_err};
use crate::kernel::PyKernel;
use crate::params::PyFieldParams;

/// A field on a grid of `shape = (rows, cols)` cells of `cell_size_m` metres; row `r` is along y, column `c` along x.
///
/// A field made with `Field(...)` gives `u`, `u_mem`, `output` and `lateral` as read-only numpy views of the
/// live state, not copies: they change with every `step()` and `reset()`; take `.copy()` to keep a snapshot.
/// `step()` releases the GIL, so another thread reading such a view meanwhile sees a mix of old and new values.
/// A recogniser's field (`Recognizer.field`) reads through to the recogniser, gives copies (the recogniser
/// drops a person's field when it forgets the person) and cannot be stepped on its own.
#[pyclass(name = "Field", module = "orr")]
pub struct PyField {
    inner: Inner,
}

enum Inner {
    /// A field of its own.
    Owned(Box<Field>),
    /// The field of one person inside another object (a recogniser).
    Person { source: Box<dyn FieldSource>, person_id: u32 },
}

/// An object that holds the fields of persons, such as `orr.Recognizer`; a `Field` of a person reads through
/// it on every access. (A trait, so that this file needs nothing of the recogniser's.)
pub(crate) trait FieldSource: Send + Sync {
    /// Calls `f` with the field of `person_id`, or does not call it if that person is not tracked.
    ///
    /// # Errors
    /// When the source cannot be borrowed (it is being changed).
    fn with_field(&self, py: Python<'_>, person_id: u32, f: &mut dyn FnMut(&Field)) -> PyResult<()>;
}

pub(crate) fn border_name(border: Border) -> &'static str {
    match border {
        Border::Zero => "zero",
        Border::Periodic => "periodic",
    }
}

pub(crate) fn engine_name(engine: Engine) -> &'static str {
    match engine {
        Engine::Auto => "auto",
        Engine::Direct => "direct",
        Engine::Separable => "separable",
        Engine::Fft => "fft",
    }
}

fn parse_border(name: &str) -> PyResult<Border> {
    match name {
        "zero" => Ok(Border::Zero),
        "periodic" => Ok(Border::Periodic),
        _ => Err(InvalidParameterError::new_err(format!("border must be 'zero' or 'periodic', got {name:?}"))),
    }
}

fn parse_engine(name: &str) -> PyResult<Engine> {
    match name {
        "auto" => Ok(Engine::Auto),
        "direct" => Ok(Engine::Direct),
        "separable" => Ok(Engine::Separable),
        "fft" => Ok(Engine::Fft),
        _ => Err(InvalidParameterError::new_err(format!(
            "engine must be 'auto', 'direct', 'separable' or 'fft', got {name:?}"
        ))),
    }
}

/// Whether `a` and `b` share any memory.
fn overlaps(a: &[f32], b: &[f32]) -> bool {
    let (a, b) = (a.as_ptr_range(), b.as_ptr_range());
    a.start < b.end && b.start < a.end
}

impl PyField {
    /// The field of `person_id` inside `source`, read through on every access.
    pub(crate) fn of_person(source: impl FieldSource + 'static, person_id: u32) -> Self {
        Self { inner: Inner::Person { source: Box::new(source), person_id } }
    }

    /// Runs `f` on the core field, wherever it lives.
    fn with<R>(&self, py: Python<'_>, f: impl FnOnce(&Field) -> R) -> PyResult<R> {
        match &self.inner {
            Inner::Owned(field) => Ok(f(field)),
            Inner::Person { source, person_id } => {
                let (mut f, mut out) = (Some(f), None);
                source.with_field(py, *person_id, &mut |field| out = f.take().map(|f| f(field)))?;
                out.ok_or_else(|| {
                    OrrError::new_err(format!("person {person_id} is no longer tracked by the recognizer"))
                })
            }
        }
    }

    /// The owned field, for the methods that change it.
    fn owned_mut(&mut self) -> PyResult<&mut Field> {
        match &mut self.inner {
            Inner::Owned(field) => Ok(field),
            Inner::Person { .. } => Err(OrrError::new_err(
                "this field belongs to a Recognizer: it changes through Recognizer.step() and Recognizer.reset()",
            )),
        }
    }

    fn shape_of(field: &Field) -> (usize, usize) {
        let grid = field.grid();
        (grid.rows, grid.cols)
    }

    /// One of the field's buffers: a read-only view kept alive by the field object for an owned field, a
    /// copy for a recogniser's.
    fn view<'py>(slf: &Bound<'py, Self>, pick: impl Fn(&Field) -> &[f32]) -> PyResult<Bound<'py, PyArray2<f32>>> {
        let py = slf.py();
        let this = slf.borrow();
        match &this.inner {
            Inner::Owned(field) => {
                // SAFETY: the buffers of a `Field` are allocated once in `Field::new` and only ever written in
                // place (step, reset, set_state copy into them); the boxed field is never replaced. So they stay
                // at one address while the object, the view's base, lives.
                unsafe { readonly_view(pick(field), Self::shape_of(field), slf.clone().into_any()) }
            }
            Inner::Person { .. } => this.with(py, |field| {
                let out = PyArray2::<f32>::zeros(py, Self::shape_of(field), false);
                out.try_readwrite()?.as_slice_mut()?.copy_from_slice(pick(field));
                Ok(out)
            })?,
        }
    }

    /// `obj` as a float32 array of `shape`, checked here so a transposed array is not taken for a flat one of
    /// the right length.
    fn checked<'py>(obj: &Bound<'py, PyAny>, what: &str, shape: (usize, usize)) -> PyResult<Bound<'py, PyArray2<f32>>> {
        let array = f32_2d(obj, what, ShapeError::new_err)?;
        let (rows, cols) = shape;
        if array.shape() != [rows, cols] {
            return Err(ShapeError::new_err(format!(
                "{what} has shape {}, the field has shape ({rows}, {cols})",
                shape_str(array.shape())
            )));
        }
        Ok(array)
    }
}

/// True when `values` shares memory with the field's own state (e.g. `field.step(field.u)`).
fn aliases(field: &Field, values: &[f32]) -> bool {
    [field.u(), field.u_mem(), field.output(), field.lateral()].iter().any(|buffer| overlaps(buffer, values))
}

#[pymethods]
impl PyField {
    /// A field at rest (`u = h`, `u_mem = 0`). Defaults: the paper's parameters and the paper's kernel
    /// (Eq. 2, sigma 0.7 cells), zero border, automatic engine, 0.05 m cells.
    #[new]
    #[pyo3(signature = (shape, *, params = None, kernel = None, border = "zero", engine = "auto", cell_size_m = 0.05))]
    fn new(
        shape: (usize, usize),
        params: Option<PyRef<'_, PyFieldParams>>,
        kernel: Option<PyRef<'_, PyKernel>>,
        border: &str,
        engine: &str,
        cell_size_m: f64,
    ) -> PyResult<Self> {
        let grid = Grid::new(shape.0, shape.1, cell_size_m).map_err(dnf_err)?;
        let params = params.map_or_else(FieldParams::paper, |p| p.0);
        let (border, engine) = (parse_border(border)?, parse_engine(engine)?);
        let field = match kernel {
            Some(k) => {
                if let Some(k_cell) = k.cell_size_m
                    && (k_cell - cell_size_m).abs() > 1e-9 * cell_size_m
                {
                    return Err(KernelError::new_err(format!(
                        "kernel was discretised for {k_cell} m cells, the field has {cell_size_m} m cells"
                    )));
                }
                Field::new(grid, params, &k.kernel, border, engine)
            }
            None => {
                let kernel = KernelSpec::paper().build(cell_size_m, DEFAULT_CUTOFF).map_err(dnf_err)?;
                Field::new(grid, params, &kernel, border, engine)
            }
        };
        Ok(Self { inner: Inner::Owned(Box::new(field.map_err(dnf_err)?)) })
    }

    /// Advances the field by `dt` seconds under `stimulus`, an array of the field's shape (float32 passes
    /// without a copy; anything else is converted). The GIL is released during the step. On an error the
    /// state is untouched.
    #[pyo3(signature = (stimulus, dt = 0.1))]
    fn step(&mut self, py: Python<'_>, stimulus: &Bound<'_, PyAny>, dt: f64) -> PyResult<()> {
        let field = self.owned_mut()?;
        let array = Self::checked(stimulus, "stimulus", Self::shape_of(field))?;
        let readonly = array.readonly();
        let values = readonly.as_slice()?;
        // The core takes `&mut self` and `&[f32]`: they must not alias, so a stimulus that is a view of
        // this field's own state is copied first.
        let copy;
        let values = if aliases(field, values) {
            copy = values.to_vec();
            &copy[..]
        } else {
            values
        };
        py.detach(|| field.step(values, dt)).map_err(dnf_err)
    }

    /// Back to rest: `u = h`, `u_mem = 0`, and the noise generator reseeded.
    fn reset(&mut self) -> PyResult<()> {
        self.owned_mut()?.reset();
        Ok(())
    }

    /// Replaces the state, e.g. to restore a snapshot taken with `u.copy()` and `u_mem.copy()`.
    #[pyo3(signature = (*, u, u_mem))]
    fn set_state(&mut self, u: &Bound<'_, PyAny>, u_mem: &Bound<'_, PyAny>) -> PyResult<()> {
        let field = self.owned_mut()?;
        let shape = Self::shape_of(field);
        let (u, u_mem) = (Self::checked(u, "u", shape)?, Self::checked(u_mem, "u_mem", shape)?);
        let (u, u_mem) = (u.readonly(), u_mem.readonly());
        // Copied first: the new state may be a view of the old one.
        let (u, u_mem) = (u.as_slice()?.to_vec(), u_mem.as_slice()?.to_vec());
        field.set_state(&u, &u_mem).map_err(dnf_err)
    }

    /// Activation `u`: a read-only float32 view of shape `(rows, cols)` that follows the live state.
    #[getter]
    fn u<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyArray2<f32>>> {
        Self::view(slf, Field::u)
    }

    /// Memory `u_mem`: a read-only float32 view of shape `(rows, cols)` that follows the live state.
    #[getter]
    fn u_mem<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyArray2<f32>>> {
        Self::view(slf, Field::u_mem)
    }

    /// Output `f(u)`: a read-only float32 view of shape `(rows, cols)` that follows the live state.
    #[getter]
    fn output<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyArray2<f32>>> {
        Self::view(slf, Field::output)
    }

    /// Lateral input `w * f(u)` of the last substep: a read-only float32 view of shape `(rows, cols)`.
    #[getter]
    fn lateral<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyArray2<f32>>> {
        Self::view(slf, Field::lateral)
    }

    /// Softmax of `u / temperature` (Eq. 7): a new float32 array of shape `(rows, cols)` summing to 1.
    #[pyo3(signature = (temperature = 1.0))]
    fn softmax<'py>(&self, py: Python<'py>, temperature: f32) -> PyResult<Bound<'py, PyArray2<f32>>> {
        if !(temperature.is_finite() && temperature > 0.0) {
            return Err(InvalidParameterError::new_err(format!(
                "temperature must be finite and > 0, got {temperature}"
            )));
        }
        self.with(py, |field| {
            let out = PyArray2::<f32>::zeros(py, Self::shape_of(field), false);
            field.softmax_into(temperature, out.try_readwrite()?.as_slice_mut()?);
            Ok(out)
        })?
    }

    /// Centre `(x_m, y_m)` of the most active unit, metres.
    #[getter]
    fn peak(&self, py: Python<'_>) -> PyResult<(f64, f64)> {
        self.with(py, |field| {
            let p = field.peak();
            (p.x_m, p.y_m)
        })
    }

    /// `(row, col)` of the most active unit (the first one on ties).
    #[getter]
    fn peak_index(&self, py: Python<'_>) -> PyResult<(usize, usize)> {
        self.with(py, |field| {
            let p = field.peak();
            (p.row, p.col)
        })
    }

    /// Activation `u` at the most active unit.
    #[getter]
    fn peak_value(&self, py: Python<'_>) -> PyResult<f32> {
        self.with(py, |field| field.peak().u)
    }

    /// Highest local maximum of `u` minus the second highest, or None when there is only one.
    #[getter]
    fn margin(&self, py: Python<'_>) -> PyResult<Option<f32>> {
        self.with(py, |field| field.margin())
    }

    /// `(rows, cols)`.
    #[getter]
    fn shape(&self, py: Python<'_>) -> PyResult<(usize, usize)> {
        self.with(py, Self::shape_of)
    }

    /// Edge length of a cell, metres.
    #[getter]
    fn cell_size_m(&self, py: Python<'_>) -> PyResult<f64> {
        self.with(py, |field| field.grid().cell_size_m)
    }

    /// The convolution engine in use: `"direct"`, `"separable"` or `"fft"` (never `"auto"`).
    #[getter]
    fn engine(&self, py: Python<'_>) -> PyResult<&'static str> {
        self.with(py, |field| engine_name(field.plan().engine()))
    }

    /// The border rule: `"zero"` or `"periodic"`.
    #[getter]
    fn border(&self, py: Python<'_>) -> PyResult<&'static str> {
        self.with(py, |field| border_name(field.plan().border()))
    }

    /// The parameters.
    #[getter]
    fn params(&self, py: Python<'_>) -> PyResult<PyFieldParams> {
        self.with(py, |field| PyFieldParams(*field.params()))
    }

    /// The kernel in use (under a zero border, cropped to what can reach across the grid).
    #[getter]
    fn kernel(&self, py: Python<'_>) -> PyResult<PyKernel> {
        self.with(py, |field| PyKernel { kernel: field.plan().kernel().clone(), cell_size_m: None })
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        self.with(py, |field| {
            let (rows, cols) = Self::shape_of(field);
            format!(
                "Field(shape=({rows}, {cols}), cell_size_m={:?}, border='{}', engine='{}')",
                field.grid().cell_size_m,
                border_name(field.plan().border()),
                engine_name(field.plan().engine())
            )
        })
    }
}
