//! The `mimic` Python module: thin bindings over the Rust crates, NumPy in and out.
//!
//! Every call's logic lives in the Rust crates; this file converts arguments and results and
//! maps errors: bad input (the CLI's exit status 2) raises `ValueError` with the CLI's message,
//! a failed run `RuntimeError`. Long calls release the GIL and check for Ctrl-C between chunks
//! (`KeyboardInterrupt`).
// `!(v >= w)` is deliberate: unlike `v < w` it also rejects NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use numpy::{
    PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods,
};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

mod run;

/// Samples integrated or observed between two checks for Ctrl-C.
const CHUNK: usize = 20_000;

fn mimic_err(e: app::error::MimicError) -> PyErr {
    if e.exit_code() == 2 {
        PyValueError::new_err(e.to_string())
    } else {
        PyRuntimeError::new_err(e.to_string())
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

/// On-times and period of a network (the keys of `mimic durations`).
#[pyfunction]
#[pyo3(signature = (order, alpha, epsilon = 1e-4, time_scale_s = 1.0))]
fn durations<'py>(
    py: Python<'py>,
    order: Vec<i64>,
    alpha: Vec<f64>,
    epsilon: f64,
    time_scale_s: f64,
) -> PyResult<Bound<'py, PyAny>> {
    let v = py
        .detach(|| app::cli::durations_value(&order, &alpha, epsilon, time_scale_s))
        .map_err(mimic_err)?;
    to_py(py, &v)
}

/// α (and the time scale when not given) for target on-times (the keys of `mimic calibrate`).
#[pyfunction]
#[pyo3(signature = (order, durations_s, epsilon = 1e-4, time_scale_s = None))]
fn calibrate<'py>(
    py: Python<'py>,
    order: Vec<i64>,
    durations_s: Vec<f64>,
    epsilon: f64,
    time_scale_s: Option<f64>,
) -> PyResult<Bound<'py, PyAny>> {
    let v = py
        .detach(|| app::cli::calibrate_value(&order, &durations_s, epsilon, time_scale_s))
        .map_err(mimic_err)?;
    to_py(py, &v)
}

/// A WLC network: a motif order (1-based), α per motif, ε.
#[pyclass(module = "mimic")]
struct Network {
    net: wlc::Network,
}

#[pymethods]
impl Network {
    #[new]
    #[pyo3(signature = (order, alpha, epsilon = 1e-4))]
    fn new(order: Vec<i64>, alpha: Vec<f64>, epsilon: f64) -> PyResult<Self> {
        let pathway = wlc::Pathway::from_order(&order).map_err(wlc_err)?;
        if alpha.len() != pathway.len() {
            return Err(PyValueError::new_err(format!(
                "alpha has {} entries but the order has {} motifs",
                alpha.len(),
                pathway.len()
            )));
        }
        let couplings = wlc::Couplings::teacher(alpha).map_err(wlc_err)?;
        let net = wlc::Network::new(pathway, couplings, epsilon).map_err(wlc_err)?;
        Ok(Self { net })
    }

    /// Number of neurons.
    #[getter]
    fn n(&self) -> usize {
        self.net.len()
    }

    /// The motif order, 1-based.
    #[getter]
    fn order(&self) -> Vec<usize> {
        self.net.pathway().order()
    }

    /// α per motif.
    #[getter]
    fn alpha(&self) -> Vec<f64> {
        self.net.couplings().to_vec()
    }

    /// ε.
    #[getter]
    fn epsilon(&self) -> f64 {
        self.net.epsilon()
    }

    /// x sampled at the times `t` (model units, non-decreasing, ≥ 0) from `x0` (default: the
    /// first motif of the order on), from the integrator's dense output: shape (len(t), n).
    #[pyo3(signature = (t, x0 = None))]
    fn simulate<'py>(
        &self,
        py: Python<'py>,
        t: PyReadonlyArray1<'py, f64>,
        x0: Option<Vec<f64>>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let times = t.as_slice()?.to_vec();
        if let Some(k) = (1..times.len()).find(|&k| !(times[k] >= times[k - 1])) {
            return Err(PyValueError::new_err(format!(
                "t[{k}] = {} comes before t[{}] = {}: times must not decrease",
                times[k],
                k - 1,
                times[k - 1]
            )));
        }
        if times.first().is_some_and(|&t0| !(t0 >= 0.0)) {
            return Err(PyValueError::new_err(
                "t[0] must be ≥ 0 (the start is t = 0)",
            ));
        }
        let n = self.net.len();
        let x0 = x0.unwrap_or_else(|| {
            wlc::initial_state(n, self.net.pathway().order()[0] - 1, self.net.epsilon())
        });
        let mut solver = wlc::Solver::new(self.net.clone(), 0.0, &x0, wlc::Tolerances::default())
            .map_err(wlc_err)?;
        let mut out = vec![0.0; times.len() * n];
        for (chunk_t, chunk_x) in times.chunks(CHUNK).zip(out.chunks_mut(CHUNK * n)) {
            py.detach(|| -> wlc::Result<()> {
                for (k, &tk) in chunk_t.iter().enumerate() {
                    solver.sample(tk, &mut chunk_x[k * n..(k + 1) * n])?;
                }
                Ok(())
            })
            .map_err(wlc_err)?;
            py.check_signals()?;
        }
        PyArray1::from_vec(py, out).reshape([times.len(), n])
    }

    /// dx/dt = x ⊙ (1 − ρx) + ε at `x` (paper eq. 3).
    fn rhs<'py>(
        &self,
        py: Python<'py>,
        x: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let x = x.as_slice()?;
        if x.len() != self.net.len() {
            return Err(PyValueError::new_err(format!(
                "x has {} entries but the network has {} neurons",
                x.len(),
                self.net.len()
            )));
        }
        let mut dx = vec![0.0; x.len()];
        self.net.rhs(x, &mut dx);
        Ok(PyArray1::from_vec(py, dx))
    }

    fn __repr__(&self) -> String {
        format!(
            "Network(order={:?}, alpha={:?}, epsilon={})",
            self.order(),
            self.alpha(),
            self.epsilon()
        )
    }
}

/// The learner of paper sec. IV, fed observations of a teacher's activity.
#[pyclass(module = "mimic")]
struct Learner {
    inner: learning::Learner,
}

fn report_json(r: &learning::IterationReport) -> serde_json::Value {
    let edges = |e: &[(usize, usize)]| -> Vec<[usize; 2]> {
        e.iter().map(|&(a, b)| [a + 1, b + 1]).collect()
    };
    serde_json::json!({
        "iteration": r.iteration,
        "phase": app::summary::phase_name(r.phase),
        "t_start": r.t_start,
        "t_end": r.t_end,
        "sigma": r.sigma,
        "fits": r.fits.iter().map(|f| serde_json::json!({
            "residual": f.residual, "intercept": f.intercept, "mean_p": f.mean_p,
        })).collect::<Vec<_>>(),
        "newly_found": edges(&r.newly_found),
        "confirmed_before": edges(&r.confirmed_before),
        "wrong": edges(&r.wrong),
    })
}

#[pymethods]
impl Learner {
    #[new]
    #[pyo3(signature = (epsilon, gamma0, initial_order = None))]
    fn new(epsilon: f64, gamma0: Vec<f64>, initial_order: Option<Vec<usize>>) -> PyResult<Self> {
        let n = gamma0.len();
        let mut cfg = learning::LearnerConfig::new(epsilon, gamma0);
        if let Some(order) = initial_order {
            if let Some(&bad) = order.iter().find(|&&j| j == 0 || j > n) {
                return Err(PyValueError::new_err(format!(
                    "initial_order: motif {bad} is out of range: allowed 1..={n} (1-based, like configs)"
                )));
            }
            cfg.initial_order = Some(order.iter().map(|j| j - 1).collect());
        }
        Ok(Self {
            inner: learning::Learner::new(cfg).map_err(wlc_err)?,
        })
    }

    /// Observe the teacher's activity `x` at model time `t`; returns the report of a learning
    /// interval that ended with this sample, else `None`.
    fn observe<'py>(
        &mut self,
        py: Python<'py>,
        t: f64,
        x: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Option<Bound<'py, PyAny>>> {
        let r = self.inner.observe(t, x.as_slice()?).map_err(wlc_err)?;
        r.map(|r| to_py(py, &report_json(&r))).transpose()
    }

    /// Observe a whole recording: `t` (len m, model units) and `X` (m × n); returns the
    /// reports of the intervals that ended in it. The GIL is released; Ctrl-C is honoured
    /// between chunks.
    #[allow(non_snake_case)]
    fn observe_many<'py>(
        &mut self,
        py: Python<'py>,
        t: PyReadonlyArray1<'py, f64>,
        X: PyReadonlyArray2<'py, f64>,
    ) -> PyResult<Vec<Bound<'py, PyAny>>> {
        let times = t.as_slice()?.to_vec();
        let shape = X.shape().to_vec();
        let n = self.inner.len();
        if shape[0] != times.len() || shape[1] != n {
            return Err(PyValueError::new_err(format!(
                "X has shape {shape:?}: allowed ({}, {n}), one row of n = {n} activities per time",
                times.len()
            )));
        }
        let xs = X.as_array().as_standard_layout().to_owned();
        let xs = xs.as_slice().unwrap_or(&[]).to_vec();
        let mut reports = Vec::new();
        for (chunk_t, chunk_x) in times.chunks(CHUNK).zip(xs.chunks(CHUNK * n)) {
            let inner = &mut self.inner;
            let got = py
                .detach(|| -> wlc::Result<Vec<serde_json::Value>> {
                    let mut out = Vec::new();
                    for (k, &tk) in chunk_t.iter().enumerate() {
                        if let Some(r) = inner.observe(tk, &chunk_x[k * n..(k + 1) * n])? {
                            out.push(report_json(&r));
                        }
                    }
                    Ok(out)
                })
                .map_err(wlc_err)?;
            for r in &got {
                reports.push(to_py(py, r)?);
            }
            py.check_signals()?;
        }
        Ok(reports)
    }

    /// The wiring σ: each neuron's successor, 0-based (like NumPy indexes).
    #[getter]
    fn sigma(&self) -> Vec<usize> {
        self.inner.sigma().to_vec()
    }

    /// The learned cycle, 1-based like configs, from motif 1 (`None` while σ is no cycle).
    #[getter]
    fn order(&self) -> Option<Vec<usize>> {
        let p = wlc::Pathway::from_successors(self.inner.sigma().to_vec()).ok()?;
        p.is_hamiltonian()
            .then(|| app::metrics::order_from(self.inner.sigma(), 0))
    }

    /// γ per motif (`gamma[j]` belongs to motif j + 1).
    #[getter]
    fn gamma<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.inner.gamma())
    }

    /// `warmup`, `rewiring (iteration k)`, `tuning` or `converged`.
    #[getter]
    fn phase(&self) -> String {
        app::summary::phase_name(self.inner.phase())
    }

    /// Every finished interval's report, as dicts.
    #[getter]
    fn reports<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyAny>>> {
        self.inner
            .events()
            .iter()
            .map(|r| to_py(py, &report_json(r)))
            .collect()
    }

    /// S1 iterations to the complete wiring, once found.
    #[getter]
    fn iterations(&self) -> Option<usize> {
        self.inner.iterations()
    }

    /// κ = min_j ⟨p_j⟩ of the last full interval (paper eq. 13).
    #[getter]
    fn kappa(&self) -> Option<f64> {
        self.inner.kappa()
    }

    /// The teacher's period as the learner estimates it (model units).
    #[getter]
    fn period(&self) -> Option<f64> {
        self.inner.period()
    }

    /// The sensor's noise as the learner estimated it from what it observed, a dict with the
    /// keys of `summary.json`'s `learner.noise`: `additive`, `proportional`, `clipped_at_zero`,
    /// `zero_share`, `quiet_level`, `quantum`, `readings`.
    #[getter]
    fn noise<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let summary = app::summary::NoiseSummary::from(self.inner.noise());
        to_py(
            py,
            &serde_json::to_value(summary).map_err(|e| PyValueError::new_err(e.to_string()))?,
        )
    }

    /// The teacher's on-times as observed, the median per motif (model units; `None` until
    /// every motif was seen on twice).
    #[getter]
    fn observed_durations(&self) -> Option<Vec<f64>> {
        self.inner.observed_durations()
    }

    /// The edge thresholds in force at the end of the last interval, per edge.
    #[getter]
    fn thresholds(&self) -> Vec<f64> {
        self.inner.thresholds().to_vec()
    }

    fn __repr__(&self) -> String {
        format!(
            "Learner(phase={:?}, sigma={:?})",
            self.phase(),
            self.sigma()
        )
    }
}

/// Random teachers learned in parallel: one dict per teacher, the columns of `mimic sweep`.
#[pyfunction]
#[pyo3(signature = (n, count, seed = 0, alpha_min = 0.1, alpha_max = 0.9, epsilon = 1e-4, dt = 0.1))]
#[allow(clippy::too_many_arguments)]
fn sweep<'py>(
    py: Python<'py>,
    n: Vec<usize>,
    count: usize,
    seed: u64,
    alpha_min: f64,
    alpha_max: f64,
    epsilon: f64,
    dt: f64,
) -> PyResult<Vec<Bound<'py, PyDict>>> {
    let opts = run::sweep_options(n, count, seed, alpha_min, alpha_max, epsilon, dt);
    let rows = py.detach(|| app::sweep::sweep(&opts)).map_err(mimic_err)?;
    rows.iter().map(|r| run::row_dict(py, r)).collect()
}

/// The module.
#[pymodule]
fn mimic(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(durations, m)?)?;
    m.add_function(wrap_pyfunction!(calibrate, m)?)?;
    m.add_function(wrap_pyfunction!(sweep, m)?)?;
    m.add_class::<Network>()?;
    m.add_class::<Learner>()?;
    run::register(m)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
