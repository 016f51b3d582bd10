//! `mimic.run` (a config from a path or a dict, its summary and time series) and the pieces
//! of a sweep that a cluster scheduler hands out one teacher at a time.

use crate::{convert, mimic_err, to_py};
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

    /// Pickled as its summary, arrays, column names and folder.
    #[allow(clippy::type_complexity)]
    fn __reduce__<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(
        Bound<'py, PyAny>,
        (Py<PyAny>, Py<PyDict>, Py<PyDict>, Option<String>),
    )> {
        let rebuild = py.import("mimic")?.getattr("_run_from_state")?;
        Ok((
            rebuild,
            (
                self.summary.clone_ref(py),
                self.arrays.clone_ref(py),
                self.columns.clone_ref(py),
                self.out.clone(),
            ),
        ))
    }
}

/// A pickled run back (`Run.__reduce__`'s reconstructor).
#[pyfunction]
fn _run_from_state(
    summary: Py<PyAny>,
    arrays: Py<PyDict>,
    columns: Py<PyDict>,
    out: Option<String>,
) -> RunResult {
    RunResult {
        summary,
        arrays,
        columns,
        out,
    }
}

/// Where a config came from: a file, or a dict (whose errors are named by key, not by the
/// line of a TOML text the user never saw).
enum ConfigSource {
    File,
    Dict,
}

/// The name `config_source` gives a dict's TOML text.
const DICT_NAME: &str = "<config dict>";

/// The config text and where it came from: a file, or a dict (NumPy scalars and arrays
/// taken as their values) written as TOML.
fn config_source(config: &Bound<'_, PyAny>) -> PyResult<(ConfigSource, PathBuf, String)> {
    if let Ok(dict) = config.cast::<PyDict>() {
        let value = toml_value(dict.as_any(), "config")?;
        let text =
            toml::to_string(&value).map_err(|e| PyValueError::new_err(format!("config: {e}")))?;
        return Ok((ConfigSource::Dict, PathBuf::from(DICT_NAME), text));
    }
    let path: PathBuf = config.extract().map_err(|_| {
        PyValueError::new_err(format!(
            "config: expected a path (str or os.PathLike) or a dict, got {}",
            config
                .get_type()
                .name()
                .map_or_else(|_| "?".into(), |n| n.to_string())
        ))
    })?;
    let text = std::fs::read_to_string(&path).map_err(|e| {
        PyValueError::new_err(format!("cannot read config {}: {e}", path.display()))
    })?;
    Ok((ConfigSource::File, path, text))
}

/// A Python value as TOML: dicts (string keys), lists, tuples and NumPy arrays, bools, ints,
/// floats, strings, and NumPy scalars as their values. `at` names the value for messages
/// (`config['teacher']['alpha'][1]`).
fn toml_value(v: &Bound<'_, PyAny>, at: &str) -> PyResult<toml::Value> {
    let py = v.py();
    if let Ok(d) = v.cast::<PyDict>() {
        let mut table = toml::Table::new();
        for (k, item) in d.iter() {
            let key: String = k.extract().map_err(|_| {
                PyValueError::new_err(format!("{at}: the key {} is not a string", k))
            })?;
            let here = format!("{at}[{key:?}]");
            table.insert(key, toml_value(&item, &here)?);
        }
        return Ok(toml::Value::Table(table));
    }
    // NumPy: arrays become lists, scalars their Python values.
    let np = py.import("numpy")?;
    if v.is_instance(&np.getattr("ndarray")?)? {
        return toml_value(&v.call_method0("tolist")?, at);
    }
    if v.is_instance(&np.getattr("generic")?)? {
        return toml_value(&v.call_method0("item")?, at);
    }
    if let Ok(b) = v.cast::<pyo3::types::PyBool>() {
        return Ok(toml::Value::Boolean(b.is_true()));
    }
    if v.is_instance_of::<pyo3::types::PyInt>() {
        let i: i64 = v
            .extract()
            .map_err(|_| PyValueError::new_err(format!("{at} = {v} does not fit in 64 bits")))?;
        return Ok(toml::Value::Integer(i));
    }
    if let Ok(f) = v.cast::<pyo3::types::PyFloat>() {
        return Ok(toml::Value::Float(f.value()));
    }
    if let Ok(s) = v.cast::<pyo3::types::PyString>() {
        return Ok(toml::Value::String(s.extract::<String>()?));
    }
    if v.is_instance_of::<pyo3::types::PyList>() || v.is_instance_of::<pyo3::types::PyTuple>() {
        let items = v
            .try_iter()?
            .enumerate()
            .map(|(k, item)| toml_value(&item?, &format!("{at}[{k}]")))
            .collect::<PyResult<Vec<_>>>()?;
        return Ok(toml::Value::Array(items));
    }
    if v.is_instance_of::<pyo3::types::PyString>() || v.hasattr("__fspath__")? {
        let s: PathBuf = v.extract()?;
        return Ok(toml::Value::String(s.display().to_string()));
    }
    Err(PyValueError::new_err(format!(
        "{at}: a {} is not a config value (allowed: dict, list, number, bool, str, NumPy arrays and scalars)",
        v.get_type()
            .name()
            .map_or_else(|_| "?".into(), |n| n.to_string())
    )))
}

/// A config error in the words of its source: for a dict, the key as Python indexes it
/// (`config['teacher']['alpha'][1]`), never a line of the TOML made of it.
fn config_err(source: &ConfigSource, e: app::error::MimicError) -> PyErr {
    use app::error::MimicError;
    if let ConfigSource::Dict = source {
        let key_text = |key: &str| {
            let mut out = String::from("config");
            for part in key.split('.') {
                let (name, index) = part.split_once('[').unwrap_or((part, ""));
                out.push_str(&format!("[{name:?}]"));
                if !index.is_empty() {
                    out.push('[');
                    out.push_str(index);
                }
            }
            out
        };
        let text = match &e {
            MimicError::Config { key, message, .. } => format!("{}: {message}", key_text(key)),
            MimicError::Infeasible { key, message, .. } => {
                format!("{}: {message}", key_text(key))
            }
            MimicError::Syntax { message, .. } => format!("config: {message}"),
            _ => e.to_string().replace(&format!("{DICT_NAME}: "), "config: "),
        };
        let text = text.replace(DICT_NAME, "config");
        return if e.exit_code() == 2 {
            PyValueError::new_err(text)
        } else {
            pyo3::exceptions::PyRuntimeError::new_err(text)
        };
    }
    mimic_err(e)
}

/// A temporary folder for a run without `out=`, removed on every way out (an error, a
/// `KeyboardInterrupt`, a panic): the run's folder and its staging folder both live inside.
struct TempFolder(PathBuf);

impl TempFolder {
    fn new() -> PyResult<Self> {
        let root = std::env::temp_dir();
        for _ in 0..1000 {
            let k = NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            let dir = root.join(format!("mimic-py-{}-{k}", std::process::id()));
            match std::fs::create_dir(&dir) {
                Ok(()) => return Ok(Self(dir)),
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {}
                Err(e) => {
                    return Err(PyValueError::new_err(format!(
                        "cannot make a temporary folder in {}: {e}",
                        root.display()
                    )));
                }
            }
        }
        Err(PyValueError::new_err("no free name for a temporary folder"))
    }
}

impl Drop for TempFolder {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Run a config given as a path or as a dict with the TOML's structure (NumPy values taken).
/// Outputs are written to `out` only when it is given (else to a temporary folder, removed
/// on every way out). A run whose learner did not learn the teacher's order raises
/// `NotLearnedError` (the CLI's exit status 1) carrying the result, unless
/// `require_learned=False`. Ctrl-C stops the run at its next sample and raises
/// `KeyboardInterrupt` (with `out=`, what ran is written there, as the CLI writes it).
#[pyfunction]
#[pyo3(signature = (config, out = None, periods = None, seed = None, require_learned = true))]
fn run(
    py: Python<'_>,
    config: &Bound<'_, PyAny>,
    out: Option<PathBuf>,
    periods: Option<&Bound<'_, PyAny>>,
    seed: Option<&Bound<'_, PyAny>>,
    require_learned: bool,
) -> PyResult<RunResult> {
    let (source, path, text) = config_source(config)?;
    let mut cfg = app::config::Config::parse(&path, &text).map_err(|e| config_err(&source, e))?;
    if let Some(p) = periods {
        cfg.run.periods = convert::whole(p, "periods", 1, 100_000)? as usize;
    }
    if let Some(s) = seed {
        let s = convert::whole(s, "seed", 0, u64::MAX as i128)? as u64;
        match cfg.learner.as_mut() {
            Some(l) => l.seed = s,
            None => {
                return Err(PyValueError::new_err(
                    "seed: the config has no [learner] to seed",
                ));
            }
        }
    }
    let temp = match out {
        Some(_) => None,
        None => Some(TempFolder::new()?),
    };
    let folder = match (&out, &temp) {
        (Some(o), _) => o.clone(),
        (None, Some(t)) => t.0.join("run"),
        (None, None) => unreachable!("a temporary folder when there is no out"),
    };
    let stopped = crate::stop::interruptible(py, |flag| {
        let options = app::session::RunOptions {
            interrupt: Some(flag.clone()),
            discard_interrupted: temp.is_some(),
            ..Default::default()
        };
        app::session::run_observed(&cfg, &folder, &options, &mut [])
    })?;
    let r = match (stopped.value, stopped.interrupt) {
        (_, Some(e)) => return Err(e),
        (value, None) => value.map_err(|e| config_err(&source, e))?,
    };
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
    let result = RunResult {
        summary: to_py(py, &summary)?.unbind(),
        arrays: arrays.unbind(),
        columns: columns.unbind(),
        out: out.as_ref().map(|p| p.display().to_string()),
    };
    if require_learned && r.summary.rewiring.as_ref().is_some_and(|w| !w.converged) {
        let e = crate::NotLearnedError::new_err(format!(
            "the learner did not find the teacher's order within {} periods{}: pass more periods, or require_learned=False to take the run as it is (the error's `result`)",
            cfg.run.periods,
            out.as_ref().map_or(String::new(), |o| format!(
                "; what it learned is in {}",
                o.display()
            ))
        ));
        e.value(py).setattr("result", Py::new(py, result)?)?;
        return Err(e);
    }
    Ok(result)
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

/// The options of a sweep from Python arguments: `n` a size or a list of sizes, whole numbers
/// checked as `mimic sweep` checks its flags (then `ValueError`, never `OverflowError`).
#[allow(clippy::too_many_arguments)]
pub fn sweep_options_of(
    n: &Bound<'_, PyAny>,
    count: &Bound<'_, PyAny>,
    seed: Option<&Bound<'_, PyAny>>,
    alpha_min: f64,
    alpha_max: f64,
    epsilon: f64,
    dt: f64,
) -> PyResult<app::sweep::SweepOptions> {
    let max = app::sweep::MAX_SIZE as i128;
    let sizes = match convert::whole(n, "n", 3, max) {
        Ok(one) => vec![one as usize],
        Err(_) if !n.hasattr("__index__")? => convert::wholes(n, "n")?
            .iter()
            .map(|&k| {
                if (3..=max as i64).contains(&k) {
                    Ok(k as usize)
                } else {
                    Err(PyValueError::new_err(format!(
                        "n: size {k} is out of range: allowed 3..={max}"
                    )))
                }
            })
            .collect::<PyResult<Vec<_>>>()?,
        Err(e) => return Err(e),
    };
    let count = convert::whole(count, "count", 1, 1_000_000)? as usize;
    let seed = match seed {
        Some(s) => convert::whole(s, "seed", 0, u64::MAX as i128)? as u64,
        None => 0,
    };
    let opts = sweep_options(sizes, count, seed, alpha_min, alpha_max, epsilon, dt);
    app::sweep::check(&opts).map_err(mimic_err)?;
    Ok(opts)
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
#[pyo3(signature = (n, count, seed = None))]
fn sweep_teachers(
    n: &Bound<'_, PyAny>,
    count: &Bound<'_, PyAny>,
    seed: Option<&Bound<'_, PyAny>>,
) -> PyResult<Vec<(usize, u64)>> {
    let opts = sweep_options_of(n, count, seed, 0.1, 0.9, 1e-4, 0.1)?;
    Ok(app::sweep::teachers(&opts))
}

/// One teacher of a sweep: the row `mimic sweep` writes for it.
#[pyfunction]
#[pyo3(signature = (n, teacher_seed, alpha_min = 0.1, alpha_max = 0.9, epsilon = 1e-4, dt = 0.1))]
fn sweep_teacher<'py>(
    py: Python<'py>,
    n: &Bound<'py, PyAny>,
    teacher_seed: &Bound<'py, PyAny>,
    alpha_min: f64,
    alpha_max: f64,
    epsilon: f64,
    dt: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let one = n.py().import("builtins")?.getattr("int")?.call1((1,))?;
    let opts = sweep_options_of(n, &one, None, alpha_min, alpha_max, epsilon, dt)?;
    let teacher_seed = convert::whole(teacher_seed, "teacher_seed", 0, u64::MAX as i128)? as u64;
    let size = opts.sizes[0];
    let row = crate::stop::interruptible(py, |flag| {
        let stop = engine::watch::StopFlag(Some(flag.clone()));
        app::sweep::one_teacher_stopping(size, teacher_seed, &opts, false, stop)
    })?
    .or_interrupt()?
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
    m.add_function(wrap_pyfunction!(_run_from_state, m)?)?;
    m.add_function(wrap_pyfunction!(sweep_teachers, m)?)?;
    m.add_function(wrap_pyfunction!(sweep_teacher, m)?)?;
    m.add_function(wrap_pyfunction!(sweep_csv, m)?)?;
    m.add_class::<RunResult>()?;
    Ok(())
}
