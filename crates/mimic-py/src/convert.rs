//! Arguments as NumPy users pass them: any real dtype, any strides, lists, tuples, pandas
//! Series — everything `np.asarray` takes — converted once here, with every refusal a
//! `ValueError` that names the argument.

use numpy::{PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

fn numpy(py: Python<'_>) -> PyResult<Bound<'_, PyModule>> {
    py.import("numpy")
}

/// `obj` as a C-contiguous float64 array of `ndim` dimensions (a copy only when needed).
fn float_array<'py>(
    py: Python<'py>,
    obj: &Bound<'py, PyAny>,
    name: &str,
    ndim: usize,
) -> PyResult<Bound<'py, PyAny>> {
    if obj.is_instance_of::<pyo3::types::PyString>() || obj.is_instance_of::<pyo3::types::PyBytes>()
    {
        return Err(PyValueError::new_err(format!(
            "{name}: {} is not a sequence of numbers (give a list or an array)",
            type_name(obj)
        )));
    }
    let np = numpy(py)?;
    let kwargs = pyo3::types::PyDict::new(py);
    kwargs.set_item("dtype", np.getattr("float64")?)?;
    let array = np
        .call_method("ascontiguousarray", (obj,), Some(&kwargs))
        .map_err(|e| {
            PyValueError::new_err(format!(
                "{name}: {} is not an array of real numbers ({})",
                type_name(obj),
                e.value(py)
            ))
        })?;
    let shape: Vec<usize> = array.getattr("shape")?.extract()?;
    if shape.len() != ndim {
        let want = if ndim == 1 {
            "a 1-D array (one value per entry)"
        } else {
            "a 2-D array (one row per time)"
        };
        return Err(PyValueError::new_err(format!(
            "{name} has shape {}: expected {want}",
            shape_text(&shape)
        )));
    }
    Ok(array)
}

fn type_name(obj: &Bound<'_, PyAny>) -> String {
    obj.get_type()
        .name()
        .map_or_else(|_| "the value".into(), |n| format!("a {n}"))
}

fn shape_text(shape: &[usize]) -> String {
    match shape {
        [one] => format!("({one},)"),
        _ => format!(
            "({})",
            shape
                .iter()
                .map(usize::to_string)
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

/// A 1-D sequence of real numbers; `finite` refuses NaN and ±inf, naming the first.
pub fn reals(obj: &Bound<'_, PyAny>, name: &str, finite: bool) -> PyResult<Vec<f64>> {
    let py = obj.py();
    let array = float_array(py, obj, name, 1)?;
    let array: PyReadonlyArray1<'_, f64> = array.extract()?;
    let values = array.as_slice()?.to_vec();
    if finite && let Some(k) = values.iter().position(|v| !v.is_finite()) {
        return Err(PyValueError::new_err(format!(
            "{name}[{k}] = {} is not a finite number",
            values[k]
        )));
    }
    Ok(values)
}

/// A 2-D array of finite real numbers, row-major: `(values, rows, columns)`.
pub fn matrix(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<(Vec<f64>, usize, usize)> {
    let py = obj.py();
    let array = float_array(py, obj, name, 2)?;
    let array: PyReadonlyArray2<'_, f64> = array.extract()?;
    let (rows, columns) = (array.shape()[0], array.shape()[1]);
    let values = array.as_slice()?.to_vec();
    if let Some(k) = values.iter().position(|v| !v.is_finite()) {
        return Err(PyValueError::new_err(format!(
            "{name}[{}, {}] = {} is not a finite number",
            k / columns.max(1),
            k % columns.max(1),
            values[k]
        )));
    }
    Ok((values, rows, columns))
}

/// A whole number (a Python or NumPy integer, or a float with no fraction), in `lo..=hi`.
pub fn whole(obj: &Bound<'_, PyAny>, name: &str, lo: i128, hi: i128) -> PyResult<i128> {
    let bad = || {
        PyValueError::new_err(format!(
            "{name}: {} is not a whole number (allowed {lo}..={hi})",
            obj.repr()
                .map_or_else(|_| "the value".into(), |r| r.to_string())
        ))
    };
    let value: i128 = match obj.py().import("operator")?.call_method1("index", (obj,)) {
        Ok(i) => i.extract().map_err(|_| bad())?,
        Err(_) => {
            let f: f64 = obj.extract().map_err(|_| bad())?;
            if f.fract() != 0.0 || !f.is_finite() || f.abs() > 1e30 {
                return Err(bad());
            }
            f as i128
        }
    };
    if !(lo..=hi).contains(&value) {
        return Err(PyValueError::new_err(format!(
            "{name} = {value} is out of range: allowed {lo}..={hi}"
        )));
    }
    Ok(value)
}

/// A 1-D sequence of whole numbers (integers of any dtype, or floats with no fraction).
pub fn wholes(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Vec<i64>> {
    let values = reals(obj, name, true)?;
    values
        .iter()
        .enumerate()
        .map(|(k, &v)| {
            if v.fract() == 0.0 && v.abs() <= 9.0e15 {
                Ok(v as i64)
            } else {
                Err(PyValueError::new_err(format!(
                    "{name}[{k}] = {v} is not a whole number"
                )))
            }
        })
        .collect()
}

/// Strictly increasing, finite times, each after `after` (the last time seen before, if any).
pub fn increasing(t: &[f64], name: &str, after: Option<f64>) -> PyResult<()> {
    if let (Some(prev), Some(&first)) = (after, t.first())
        && !(first > prev)
    {
        return Err(PyValueError::new_err(format!(
            "{name}[0] = {first} does not come after the last time observed, {prev}: time must increase across calls"
        )));
    }
    if let Some(k) = (1..t.len()).find(|&k| !(t[k] > t[k - 1])) {
        return Err(PyValueError::new_err(format!(
            "{name}[{k}] = {} does not come after {name}[{}] = {}: times must increase strictly",
            t[k],
            k - 1,
            t[k - 1]
        )));
    }
    Ok(())
}
