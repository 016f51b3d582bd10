//! The `mimic` Python module: thin bindings over the Rust crates, NumPy in and out.
//!
//! Every call's logic lives in the Rust crates; this crate converts arguments (`convert`: any
//! real dtype, strides, array-likes), validates them as the CLI validates its flags, and maps
//! errors: bad input (the CLI's exit status 2) raises `ValueError` in Python words (argument
//! names, not flags), a failed run `RuntimeError`, a run that did not learn `NotLearnedError`.
//! Long calls run with the GIL released and stop on Ctrl-C (`stop`): `KeyboardInterrupt`.
// `!(v >= w)` is deliberate: unlike `v < w` it also rejects NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

mod convert;
mod learner;
mod network;
mod run;
mod stop;

pyo3::create_exception!(
    mimic,
    NotLearnedError,
    PyRuntimeError,
    "A run whose learner did not find the teacher's order within its periods (the CLI's exit status 1). Its `result` attribute is the `Run`, for a look at what was learned."
);

/// The CLI's flags whose Python argument has another name.
const RENAMED: [(&str, &str); 2] = [("time-scale", "time_scale_s"), ("durations", "durations_s")];

/// A CLI message in Python words: every flag (`--alpha-min`) named as the argument that
/// carries it (`alpha_min`).
fn python_words(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(k) = rest.find("--") {
        out.push_str(&rest[..k]);
        let after = &rest[k + 2..];
        let len = after
            .find(|c: char| !(c.is_ascii_lowercase() || c == '-'))
            .unwrap_or(after.len());
        let flag = &after[..len];
        if flag.is_empty() {
            out.push_str("--");
        } else {
            match RENAMED.iter().find(|(f, _)| *f == flag) {
                Some((_, arg)) => out.push_str(arg),
                None => out.push_str(&flag.replace('-', "_")),
            }
        }
        rest = &after[len..];
    }
    out.push_str(rest);
    out
}

fn mimic_err(e: app::error::MimicError) -> PyErr {
    let text = python_words(&e.to_string());
    if e.exit_code() == 2 {
        PyValueError::new_err(text)
    } else {
        PyRuntimeError::new_err(text)
    }
}

fn wlc_err(e: wlc::WlcError) -> PyErr {
    match e {
        wlc::WlcError::StepSizeUnderflow { .. }
        | wlc::WlcError::NonFinite { .. }
        | wlc::WlcError::NoSwitching { .. } => PyRuntimeError::new_err(e.to_string()),
        other => PyValueError::new_err(other.to_string()),
    }
}

/// A JSON value as the Python object `json.loads` makes of it.
fn to_py<'py>(py: Python<'py>, v: &serde_json::Value) -> PyResult<Bound<'py, PyAny>> {
    py.import("json")?.call_method1("loads", (v.to_string(),))
}

/// A finite ε, as every call takes it.
fn epsilon_of(epsilon: f64) -> PyResult<f64> {
    if epsilon.is_finite() {
        Ok(epsilon)
    } else {
        Err(PyValueError::new_err(format!(
            "epsilon = {epsilon} is not a finite number"
        )))
    }
}

/// On-times and period of a network (the keys of `mimic durations`). Stops on Ctrl-C.
#[pyfunction]
#[pyo3(signature = (order, alpha, epsilon = 1e-4, time_scale_s = 1.0))]
fn durations<'py>(
    py: Python<'py>,
    order: &Bound<'py, PyAny>,
    alpha: &Bound<'py, PyAny>,
    epsilon: f64,
    time_scale_s: f64,
) -> PyResult<Bound<'py, PyAny>> {
    let order = convert::wholes(order, "order")?;
    let alpha = convert::reals(alpha, "alpha", true)?;
    let v = stop::interruptible(py, |_| {
        app::cli::durations_value(&order, &alpha, epsilon, time_scale_s)
    })?
    .or_interrupt()?
    .map_err(mimic_err)?;
    to_py(py, &v)
}

/// α (and the time scale when not given) for target on-times (the keys of `mimic calibrate`).
/// Stops on Ctrl-C.
#[pyfunction]
#[pyo3(signature = (order, durations_s, epsilon = 1e-4, time_scale_s = None))]
fn calibrate<'py>(
    py: Python<'py>,
    order: &Bound<'py, PyAny>,
    durations_s: &Bound<'py, PyAny>,
    epsilon: f64,
    time_scale_s: Option<f64>,
) -> PyResult<Bound<'py, PyAny>> {
    let order = convert::wholes(order, "order")?;
    let durations_s = convert::reals(durations_s, "durations_s", true)?;
    let v = stop::interruptible(py, |_| {
        app::cli::calibrate_value(&order, &durations_s, epsilon, time_scale_s)
    })?
    .or_interrupt()?
    .map_err(mimic_err)?;
    to_py(py, &v)
}

/// Random teachers learned in parallel: one dict per teacher, the columns of `mimic sweep`.
/// On Ctrl-C it raises `KeyboardInterrupt` whose `rows` attribute holds the rows finished.
#[pyfunction]
#[pyo3(signature = (n, count, seed = None, alpha_min = 0.1, alpha_max = 0.9, epsilon = 1e-4, dt = 0.1))]
#[allow(clippy::too_many_arguments)]
fn sweep<'py>(
    py: Python<'py>,
    n: &Bound<'py, PyAny>,
    count: &Bound<'py, PyAny>,
    seed: Option<&Bound<'py, PyAny>>,
    alpha_min: f64,
    alpha_max: f64,
    epsilon: f64,
    dt: f64,
) -> PyResult<Vec<Bound<'py, PyDict>>> {
    let opts = run::sweep_options_of(n, count, seed, alpha_min, alpha_max, epsilon, dt)?;
    let stopped = stop::interruptible(py, |flag| app::sweep::sweep_stopping(&opts, flag))?;
    let (rows, _) = stopped.value.map_err(mimic_err)?;
    let dicts = rows
        .iter()
        .map(|r| run::row_dict(py, r))
        .collect::<PyResult<Vec<_>>>()?;
    match stopped.interrupt {
        Some(e) => {
            e.value(py).setattr("rows", dicts)?;
            Err(e)
        }
        None => Ok(dicts),
    }
}

/// The module.
#[pymodule]
fn mimic(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(durations, m)?)?;
    m.add_function(wrap_pyfunction!(calibrate, m)?)?;
    m.add_function(wrap_pyfunction!(sweep, m)?)?;
    m.add("NotLearnedError", m.py().get_type::<NotLearnedError>())?;
    network::register(m)?;
    learner::register(m)?;
    run::register(m)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
