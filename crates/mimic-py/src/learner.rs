//! `mimic.Learner`: the learner of paper sec. IV, fed observations of a teacher's activity.

use crate::network::Network;
use crate::{convert, epsilon_of, stop, to_py, wlc_err};
use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use std::sync::atomic::Ordering;

/// The learner of paper sec. IV, fed observations of a teacher's activity.
#[pyclass(module = "mimic")]
pub struct Learner {
    inner: learning::Learner,
    /// The arguments it was made with (for pickling and `repr`).
    epsilon: f64,
    gamma0: Vec<f64>,
    initial_order: Option<Vec<usize>>,
    /// The last time observed: every next one must come after it.
    last_t: Option<f64>,
    /// The learner's own network y(t), when asked for (`own_activity=True`), and y at every
    /// observed time.
    own: Option<std::sync::Mutex<OwnActivity>>,
}

/// A time series as NumPy arrays: the times and one row per time.
type TimesAndRows<'py> = (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray2<f64>>);

struct OwnActivity {
    network: Option<engine::OwnNetwork>,
    t: Vec<f64>,
    y: Vec<f64>,
}

/// What a pickled learner keeps: the learner's whole state (postcard bytes of it), the
/// arguments it was made with, the last time observed and its own activity so far. Its own
/// network's integrator is not kept: an unpickled learner restarts it at the next
/// observation (as `mimic run` restarts it after a failed step).
#[derive(serde::Serialize, serde::Deserialize)]
struct PickledLearner {
    inner: learning::Learner,
    epsilon: f64,
    gamma0: Vec<f64>,
    initial_order: Option<Vec<usize>>,
    last_t: Option<f64>,
    own: Option<(Vec<f64>, Vec<f64>)>,
}

impl OwnActivity {
    /// Follow the learner to `t` and keep y there.
    fn follow(&mut self, learner: &learning::Learner, t: f64) -> wlc::Result<()> {
        let network = match &mut self.network {
            Some(nw) => nw,
            none => none.insert(engine::OwnNetwork::new(learner)?),
        };
        network.follow(t, learner.sigma(), learner.gamma())?;
        self.t.push(t);
        self.y.extend(network.y());
        Ok(())
    }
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

impl Learner {
    fn make(
        epsilon: f64,
        gamma0: Vec<f64>,
        initial_order: Option<Vec<usize>>,
        own_activity: bool,
    ) -> PyResult<Self> {
        let n = gamma0.len();
        let mut cfg = learning::LearnerConfig::new(epsilon_of(epsilon)?, gamma0.clone());
        if let Some(order) = &initial_order {
            if let Some(&bad) = order.iter().find(|&&j| j == 0 || j > n) {
                return Err(PyValueError::new_err(format!(
                    "initial_order: motif {bad} is out of range: allowed 1..={n} (1-based, like configs)"
                )));
            }
            cfg.initial_order = Some(order.iter().map(|j| j - 1).collect());
        }
        Ok(Self {
            inner: learning::Learner::new(cfg).map_err(wlc_err)?,
            epsilon,
            gamma0,
            initial_order,
            last_t: None,
            own: own_activity.then(|| {
                std::sync::Mutex::new(OwnActivity {
                    network: None,
                    t: Vec::new(),
                    y: Vec::new(),
                })
            }),
        })
    }

    /// Whether the wiring is learned: S1 found a wiring every edge of which holds, and it is
    /// one cycle through every motif.
    fn wiring_learned(&self) -> bool {
        self.inner.iterations().is_some() && self.wiring().is_some()
    }

    fn wiring(&self) -> Option<Vec<usize>> {
        let p = wlc::Pathway::from_successors(self.inner.sigma().to_vec()).ok()?;
        p.is_hamiltonian()
            .then(|| app::metrics::order_from(self.inner.sigma(), 0))
    }

    fn observe_one(&mut self, t: f64, x: &[f64]) -> PyResult<Option<serde_json::Value>> {
        let r = self.inner.observe(t, x).map_err(wlc_err)?;
        if let Some(own) = &mut self.own {
            let own = own.get_mut().unwrap_or_else(|p| p.into_inner());
            own.follow(&self.inner, t).map_err(wlc_err)?;
        }
        self.last_t = Some(t);
        Ok(r.map(|r| report_json(&r)))
    }
}

#[pymethods]
impl Learner {
    /// A learner of ε `epsilon` starting from the couplings `gamma0` (one per motif) and the
    /// wiring `initial_order` (1-based; default 1 → 2 → … → n). With `own_activity=True` it
    /// also runs its own network y(t) as `mimic run` does (`y`, `activity`).
    #[new]
    #[pyo3(signature = (epsilon, gamma0, initial_order = None, own_activity = false))]
    fn new(
        epsilon: f64,
        gamma0: &Bound<'_, PyAny>,
        initial_order: Option<&Bound<'_, PyAny>>,
        own_activity: bool,
    ) -> PyResult<Self> {
        let gamma0 = convert::reals(gamma0, "gamma0", true)?;
        let initial_order = initial_order
            .map(|o| {
                convert::wholes(o, "initial_order")
                    .map(|v| v.iter().map(|&j| j.max(0) as usize).collect::<Vec<_>>())
            })
            .transpose()?;
        Self::make(epsilon, gamma0, initial_order, own_activity)
    }

    /// Observe the teacher's activity `x` (n finite values) at model time `t` (finite, after
    /// every time observed before); returns the report of a learning interval that ended with
    /// this sample, else `None`.
    fn observe<'py>(
        &mut self,
        py: Python<'py>,
        t: f64,
        x: &Bound<'py, PyAny>,
    ) -> PyResult<Option<Bound<'py, PyAny>>> {
        if !t.is_finite() {
            return Err(PyValueError::new_err(format!(
                "t = {t} is not a finite number"
            )));
        }
        convert::increasing(&[t], "t", self.last_t)?;
        let x = convert::reals(x, "x", true)?;
        if x.len() != self.inner.len() {
            return Err(PyValueError::new_err(format!(
                "x has {} entries: allowed {}, one per neuron",
                x.len(),
                self.inner.len()
            )));
        }
        self.observe_one(t, &x)?.map(|r| to_py(py, &r)).transpose()
    }

    /// Observe a whole recording: `t` (length m, model units, finite and increasing, after
    /// every time observed before) and `X` (m × n); returns the reports of the intervals that
    /// ended in it. Any real dtype and any strides are taken. Stops on Ctrl-C: the samples
    /// before it are learned, and `KeyboardInterrupt` is raised.
    #[allow(non_snake_case)]
    fn observe_many<'py>(
        &mut self,
        py: Python<'py>,
        t: &Bound<'py, PyAny>,
        X: &Bound<'py, PyAny>,
    ) -> PyResult<Vec<Bound<'py, PyAny>>> {
        let times = convert::reals(t, "t", true)?;
        convert::increasing(&times, "t", self.last_t)?;
        let (xs, rows, n) = convert::matrix(X, "X")?;
        if rows != times.len() || n != self.inner.len() {
            return Err(PyValueError::new_err(format!(
                "X has shape ({rows}, {n}): allowed ({}, {}), one row of n = {} activities per time",
                times.len(),
                self.inner.len(),
                self.inner.len()
            )));
        }
        let stopped = stop::interruptible(py, |flag| -> PyResult<Vec<serde_json::Value>> {
            let mut out = Vec::new();
            for (k, &tk) in times.iter().enumerate() {
                if k % 1024 == 0 && flag.load(Ordering::Relaxed) {
                    break;
                }
                if let Some(r) = self.observe_one(tk, &xs[k * n..(k + 1) * n])? {
                    out.push(r);
                }
            }
            Ok(out)
        })?;
        let got = stopped.value?;
        if let Some(e) = stopped.interrupt {
            return Err(e);
        }
        got.iter().map(|r| to_py(py, r)).collect()
    }

    /// The wiring σ: each neuron's successor, 0-based (like NumPy indexes).
    #[getter]
    fn sigma(&self) -> Vec<usize> {
        self.inner.sigma().to_vec()
    }

    /// The learned cycle, 1-based like configs, from motif 1: `None` until the wiring is
    /// learned (phase `tuning` or `converged`). While rewiring, `wiring` shows the wiring
    /// under test.
    #[getter]
    fn order(&self) -> Option<Vec<usize>> {
        self.wiring_learned().then(|| self.wiring()).flatten()
    }

    /// The wiring under test as a cycle (1-based, from motif 1) when it is one cycle through
    /// every motif, else `None` — not yet the learned order (see `order`).
    #[getter(wiring)]
    fn wiring_now(&self) -> Option<Vec<usize>> {
        self.wiring()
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

    /// The learned network (order, α = γ, ε), `None` until the wiring is learned.
    #[getter]
    fn network(&self, py: Python<'_>) -> PyResult<Option<Py<Network>>> {
        let Some(order) = self.order() else {
            return Ok(None);
        };
        let order: Vec<i64> = order.iter().map(|&j| j as i64).collect();
        // γ in motif order: the network's α_j belongs to motif j + 1 as γ_j does.
        let net = Network::build(&order, self.inner.gamma().to_vec(), self.epsilon)?;
        Py::new(py, net).map(Some)
    }

    /// The learner's own activity y at the last time observed (`own_activity=True` only).
    #[getter]
    fn y<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyArray1<f64>>>> {
        let own = self.own_activity()?;
        let own = own.lock().unwrap_or_else(|p| p.into_inner());
        let n = self.inner.len();
        Ok((!own.t.is_empty()).then(|| PyArray1::from_slice(py, &own.y[own.y.len() - n..])))
    }

    /// The learner's own activity at every time observed, `(t, Y)`: Y of shape (len(t), n)
    /// (`own_activity=True` only).
    #[getter]
    fn activity<'py>(&self, py: Python<'py>) -> PyResult<TimesAndRows<'py>> {
        let own = self.own_activity()?;
        let own = own.lock().unwrap_or_else(|p| p.into_inner());
        let y = PyArray1::from_slice(py, &own.y).reshape([own.t.len(), self.inner.len()])?;
        Ok((PyArray1::from_slice(py, &own.t), y))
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

    /// κ = min_j ⟨p_j⟩ of the last full interval (paper eq. 13), once the wiring is learned
    /// (before, the intervals are not the teacher's periods and κ says nothing of them).
    #[getter]
    fn kappa(&self) -> Option<f64> {
        self.inner.kappa().filter(|_| self.wiring_learned())
    }

    /// The teacher's period as the learner estimates it (model units): the spacing of the
    /// reference neuron's last two onsets.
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

    /// Pickled whole: the learner's state, not its history of calls.
    fn __reduce__<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(Bound<'py, PyAny>, (Bound<'py, pyo3::types::PyBytes>,))> {
        let own = self.own.as_ref().map(|o| {
            let o = o.lock().unwrap_or_else(|p| p.into_inner());
            (o.t.clone(), o.y.clone())
        });
        let state = PickledLearner {
            inner: self.inner.clone(),
            epsilon: self.epsilon,
            gamma0: self.gamma0.clone(),
            initial_order: self.initial_order.clone(),
            last_t: self.last_t,
            own,
        };
        let bytes = postcard::to_allocvec(&state)
            .map_err(|e| PyValueError::new_err(format!("this learner cannot be pickled: {e}")))?;
        let rebuild = py.import("mimic")?.getattr("_learner_from_state")?;
        Ok((rebuild, (pyo3::types::PyBytes::new(py, &bytes),)))
    }

    fn __repr__(&self) -> String {
        format!(
            "Learner(phase={:?}, sigma={:?})",
            self.phase(),
            self.sigma()
        )
    }
}

/// A pickled learner back (`Learner.__reduce__`'s reconstructor).
#[pyfunction]
fn _learner_from_state(state: &[u8]) -> PyResult<Learner> {
    let p: PickledLearner = postcard::from_bytes(state).map_err(|e| {
        PyValueError::new_err(format!("not a pickled mimic.Learner of this version: {e}"))
    })?;
    Ok(Learner {
        inner: p.inner,
        epsilon: p.epsilon,
        gamma0: p.gamma0,
        initial_order: p.initial_order,
        last_t: p.last_t,
        own: p.own.map(|(t, y)| {
            std::sync::Mutex::new(OwnActivity {
                network: None,
                t,
                y,
            })
        }),
    })
}

impl Learner {
    fn own_activity(&self) -> PyResult<&std::sync::Mutex<OwnActivity>> {
        self.own.as_ref().ok_or_else(|| {
            PyValueError::new_err(
                "the learner runs no network of its own: make it with own_activity=True",
            )
        })
    }
}

/// Add the class to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(_learner_from_state, m)?)?;
    m.add_class::<Learner>()
}
