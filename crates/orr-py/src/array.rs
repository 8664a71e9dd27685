//! Crossing the boundary with arrays: Python array-likes in, read-only numpy views of Rust memory out.

use numpy::ndarray::ArrayView2;
use numpy::npyffi::{_PyArray_GET_ITEM_DATA, NPY_ARRAY_WRITEABLE};
use numpy::prelude::*;
use numpy::{PyArray2, PyUntypedArray};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::IntoPyDict;

static ASCONTIGUOUSARRAY: PyOnceLock<Py<PyAny>> = PyOnceLock::new();

/// A shape written as Python writes a tuple: `(20, 40)`, `(800,)`.
pub(crate) fn shape_str(shape: &[usize]) -> String {
    match shape {
        [one] => format!("({one},)"),
        _ => format!("({})", shape.iter().map(usize::to_string).collect::<Vec<_>>().join(", ")),
    }
}

/// `obj` as a C-contiguous 2-D float32 numpy array.
///
/// Such an array passes through as it is (no copy); anything else (float64, a list of lists, a
/// transposed view) is converted by `numpy.ascontiguousarray(obj, dtype="float32")`. Not being 2-D is
/// reported through `not_2d(message)`, so each caller raises its own exception type.
pub(crate) fn f32_2d<'py>(
    obj: &Bound<'py, PyAny>,
    what: &str,
    not_2d: fn(String) -> PyErr,
) -> PyResult<Bound<'py, PyArray2<f32>>> {
    if let Ok(array) = obj.cast::<PyArray2<f32>>()
        && array.is_c_contiguous()
    {
        return Ok(array.clone());
    }
    let py = obj.py();
    let convert = ASCONTIGUOUSARRAY.import(py, "numpy", "ascontiguousarray")?;
    let kwargs = [("dtype", "float32")].into_py_dict(py)?;
    let array = convert.call((obj,), Some(&kwargs))?.cast_into::<PyUntypedArray>()?;
    if array.ndim() != 2 {
        return Err(not_2d(format!(
            "{what} must be a 2-D array, got {} dimension(s) with shape {}",
            array.ndim(),
            shape_str(array.shape())
        )));
    }
    Ok(array.cast_into::<PyArray2<f32>>()?)
}

/// A read-only numpy view of `data`, row-major `rows x cols`, with `owner` as its base.
///
/// The view's base keeps `owner` alive; numpy refuses to make the view writeable again, because it does not
/// own its data.
///
/// # Safety
/// `data` must stay allocated at the same address, with `rows * cols` values, for as long as `owner` lives.
pub(crate) unsafe fn readonly_view<'py>(
    data: &[f32],
    (rows, cols): (usize, usize),
    owner: Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray2<f32>>> {
    let view = ArrayView2::from_shape((rows, cols), data)
        .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(format!("internal: view of {rows} x {cols}: {e}")))?;
    // SAFETY: the caller guarantees the memory outlives `owner`, which becomes the array's base.
    let array = unsafe { PyArray2::borrow_from_array(&view, owner) };
    // SAFETY: the array was just created and is not shared yet; clearing a flag is what PyArray_CLEARFLAGS does.
    unsafe {
        (*_PyArray_GET_ITEM_DATA(array.as_array_ptr())).flags &= !NPY_ARRAY_WRITEABLE;
    }
    Ok(array)
}
