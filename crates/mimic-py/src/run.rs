//! `mimic.run` (a config from a path or a dict, its summary and time series) and the pieces
//! of a sweep that a cluster scheduler hands out one teacher at a time.

use crate::{mimic_err, to_py};
use numpy::{PyArray1, PyArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::{Path, PathBuf};

/// A finished run: `summary` (the `summary.json` dict), `arrays` (every CSV output as a NumPy
/// array, by file stem: `activity`, `gamma`, `learner_activity`, `teacher_path`, …, also as
/// attributes) and `columns` (each array's column names).
#[pyclass(module = "mimic", name = "Run")]
struct RunResult {
    #[pyo3(get)]
    summary: Py<PyAny>,
    #[pyo3(get)]
    arrays: Py<PyDict>,
    #[pyo3(get)]
    columns: Py<PyDict>,
    #[pyo3(get)]
    out: Option<String>,
}

#[pymethods]
impl RunResult {
    fn __getattr__(&self, py: Python<'_>, name: &str) -> PyResult<Py<PyAny>> {
        match self.arrays.bind(py).get_item(name)? {
            Some(a) => Ok(a.unbind()),
            None => Err(pyo3::exceptions::PyAttributeError::new_err(format!(
                "the run has no {name:?}: arrays are {:?}",
                self.arrays.bind(py).keys()
            ))),
        }
    }

    fn __repr__(&self, py: Python<'_>) -> String {
        format!("Run(arrays={:?})", self.arrays.bind(py).keys())
    }
}

/// The config text and the path its messages name: a file, or a dict written as TOML.
fn config_source(py: Python<'_>, config: &Bound<'_, PyAny>) -> PyResult<(PathBuf, String)> {
    if config.is_instance_of::<PyDict>() {
        let json: String = py
            .import("json")?
            .call_method1("dumps", (config,))?
            .extract()?;
        let value: serde_json::Value = serde_json::from_str(&json)
            .map_err(|e| PyValueError::new_err(format!("config dict: {e}")))?;
        let text = toml::to_string(&value)
            .map_err(|e| PyValueError::new_err(format!("config dict as TOML: {e}")))?;
        return Ok((PathBuf::from("<dict>.toml"), text));
    }
    let path: PathBuf = config.extract()?;
    let text = std::fs::read_to_string(&path).map_err(|e| {
        PyValueError::new_err(format!("cannot read config {}: {e}", path.display()))
    })?;
    Ok((path, text))
}

/// Run a config given as a path or as a dict with the TOML's structure. Outputs are written
/// to `out` only when it is given (else to a temporary folder, removed after).
#[pyfunction]
#[pyo3(signature = (config, out = None, periods = None, seed = None))]
fn run(
    py: Python<'_>,
    config: &Bound<'_, PyAny>,
    out: Option<PathBuf>,
    periods: Option<usize>,
    seed: Option<u64>,
) -> PyResult<RunResult> {
    let (path, text) = config_source(py, config)?;
    let mut cfg = app::config::Config::parse(&path, &text).map_err(mimic_err)?;
    if let Some(p) = periods {
        if !(1..=100_000).contains(&p) {
            return Err(PyValueError::new_err(format!(
                "periods: {p} is out of range: allowed 1..=100000"
            )));
        }
        cfg.run.periods = p;
    }
    if let Some(s) = seed {
        match cfg.learner.as_mut() {
            Some(l) => l.seed = s,
            None => {
                return Err(PyValueError::new_err(
                    "seed: the config has no [learner] to seed",
                ));
            }
        }
    }
    let temp = out.is_none();
    let folder = out.clone().unwrap_or_else(|| {
        std::env::temp_dir().join(format!(
            "mimic-py-{}-{}",
            std::process::id(),
            NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed)
        ))
    });
    let result = py.detach(|| app::session::run(&cfg, &folder));
    let collected = result.map_err(mimic_err).and_then(|r| {
        let arrays = PyDict::new(py);
        let columns = PyDict::new(py);
        for file in &r.summary.files {
            if let Some(stem) = file.strip_suffix(".csv") {
                let (header, values, rows) = read_csv(&folder.join(file))?;
                let array = PyArray1::from_vec(py, values).reshape([rows, header.len()])?;
                arrays.set_item(stem, array)?;
                columns.set_item(stem, header)?;
            }
        }
        let summary = serde_json::to_value(&r.summary).unwrap_or_default();
        Ok(RunResult {
            summary: to_py(py, &summary)?.unbind(),
            arrays: arrays.unbind(),
            columns: columns.unbind(),
            out: out.as_ref().map(|p| p.display().to_string()),
        })
    });
    if temp {
        let _ = std::fs::remove_dir_all(&folder);
    }
    collected
}

static NEXT: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);

/// A numeric CSV with a header (one a run wrote): column names, row-major values, row count.
/// A cell that is not a number is an error that names the file, the line and the column.
fn read_csv(file: &Path) -> PyResult<(Vec<String>, Vec<f64>, usize)> {
    let table = |e: String| PyValueError::new_err(e);
    let mut reader = engine::table::Table::open(file, engine::input::TABLE_BYTES).map_err(table)?;
    let header = reader.header().to_vec();
    let (mut values, mut rows) = (Vec::new(), 0);
    while let Some(row) = reader.next_row().map_err(table)? {
        if row.len() != header.len() {
            return Err(table(row.error(&format!(
                "has {} cells where the header has {}",
                row.len(),
                header.len()
            ))));
        }
        for (k, name) in header.iter().enumerate() {
            // NaN (a missing value) and inf are a run's own words: kept.
            let cell = row.cell(k);
            let v = cell
                .parse::<f64>()
                .map_err(|_| table(row.error(&format!("{name} = {cell:?} is not a number"))))?;
            values.push(v);
        }
        rows += 1;
    }
    Ok((header, values, rows))
}

/// The options of a sweep, as `mimic sweep`'s flags give them.
pub fn sweep_options(
    sizes: Vec<usize>,
    count: usize,
    seed: u64,
    alpha_min: f64,
    alpha_max: f64,
    epsilon: f64,
    dt: f64,
) -> app::sweep::SweepOptions {
    app::sweep::SweepOptions {
        sizes,
        count,
        seed,
        alpha_range: (alpha_min, alpha_max),
        epsilon,
        dt,
        progress: false,
        integration: wlc::Integration::Auto,
    }
}

/// A sweep row as a dict with the CSV's column names (`None` where the CSV has NaN).
pub fn row_dict<'py>(py: Python<'py>, r: &app::sweep::SweepRow) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("n", r.n)?;
    d.set_item("seed", r.seed)?;
    d.set_item("iterations", r.iterations)?;
    d.set_item("wiring_correct", r.wiring_correct)?;
    d.set_item("periods_to_1e-3", r.periods_to_1e_3)?;
    d.set_item("kappa", r.kappa)?;
    d.set_item("max_true_residual", r.max_true_residual)?;
    d.set_item("min_false_residual", r.min_false_residual)?;
    Ok(d)
}

fn row_of(d: &Bound<'_, PyDict>) -> PyResult<app::sweep::SweepRow> {
    let get = |k: &str| -> PyResult<Bound<'_, PyAny>> {
        d.get_item(k)?
            .ok_or_else(|| PyValueError::new_err(format!("a sweep row needs the key {k:?}")))
    };
    Ok(app::sweep::SweepRow {
        n: get("n")?.extract()?,
        seed: get("seed")?.extract()?,
        iterations: get("iterations")?.extract()?,
        wiring_correct: get("wiring_correct")?.extract()?,
        periods_to_1e_3: get("periods_to_1e-3")?.extract()?,
        kappa: get("kappa")?.extract()?,
        max_true_residual: get("max_true_residual")?.extract()?,
        min_false_residual: get("min_false_residual")?.extract()?,
    })
}

/// The teachers of a sweep, in row order: `(n, seed)` pairs, so that a scheduler can hand
/// them out one by one ([`sweep_teacher`]).
#[pyfunction]
#[pyo3(signature = (n, count, seed = 0))]
fn sweep_teachers(n: Vec<usize>, count: usize, seed: u64) -> Vec<(usize, u64)> {
    app::sweep::teachers(&sweep_options(n, count, seed, 0.1, 0.9, 1e-4, 0.1))
}

/// One teacher of a sweep: the row `mimic sweep` writes for it.
#[pyfunction]
#[pyo3(signature = (n, teacher_seed, alpha_min = 0.1, alpha_max = 0.9, epsilon = 1e-4, dt = 0.1))]
fn sweep_teacher<'py>(
    py: Python<'py>,
    n: usize,
    teacher_seed: u64,
    alpha_min: f64,
    alpha_max: f64,
    epsilon: f64,
    dt: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let opts = sweep_options(vec![n], 1, 0, alpha_min, alpha_max, epsilon, dt);
    app::sweep::check(&opts).map_err(mimic_err)?;
    let row = py
        .detach(|| app::sweep::one_teacher(n, teacher_seed, &opts))
        .map_err(mimic_err)?;
    row_dict(py, &row)
}

/// The CSV text `mimic sweep --out` writes for these rows (byte for byte), the rows of a
/// whole sweep in row order made with these α range, ε and step.
#[pyfunction]
#[pyo3(signature = (rows, alpha_min = 0.1, alpha_max = 0.9, epsilon = 1e-4, dt = 0.1))]
fn sweep_csv(
    rows: Vec<Bound<'_, PyDict>>,
    alpha_min: f64,
    alpha_max: f64,
    epsilon: f64,
    dt: f64,
) -> PyResult<String> {
    let rows = rows.iter().map(row_of).collect::<PyResult<Vec<_>>>()?;
    let opts = sweep_options(Vec::new(), 0, 0, alpha_min, alpha_max, epsilon, dt);
    Ok(app::sweep::rows_csv(&opts, &rows))
}

/// Add this file's functions and classes to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add_function(wrap_pyfunction!(sweep_teachers, m)?)?;
    m.add_function(wrap_pyfunction!(sweep_teacher, m)?)?;
    m.add_function(wrap_pyfunction!(sweep_csv, m)?)?;
    m.add_class::<RunResult>()?;
    Ok(())
}
