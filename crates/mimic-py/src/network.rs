//! `mimic.Network`: a WLC network, its right-hand side and its activity over time.

use crate::{convert, epsilon_of, stop, wlc_err};
use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use std::sync::atomic::Ordering;

/// The latest time `simulate` integrates to, model units: about a million periods of a
/// 3-neuron network, hours of work — the CLI bounds a run's periods likewise.
pub const MAX_SPAN: f64 = 1e8;

/// The most values (samples × neurons) `simulate` returns: 2 GiB of float64.
pub const MAX_VALUES: usize = 1 << 28;

/// The longest stretch integrated between two looks at the stop flag, model units.
const STRIDE: f64 = 1_000.0;

/// A WLC network: a motif order (1-based), α per motif, ε.
/// What `Network.__reduce__` returns: the class and the arguments that make it again.
type Reduced<'py> = (Bound<'py, PyAny>, (Vec<usize>, Vec<f64>, f64));

#[pyclass(module = "mimic")]
pub struct Network {
    pub net: wlc::Network,
}

impl Network {
    /// The network of this order, α and ε, checked.
    pub fn build(order: &[i64], alpha: Vec<f64>, epsilon: f64) -> PyResult<Self> {
        let pathway = wlc::Pathway::from_order(order).map_err(wlc_err)?;
        if alpha.len() != pathway.len() {
            return Err(PyValueError::new_err(format!(
                "alpha has {} entries but the order has {} motifs",
                alpha.len(),
                pathway.len()
            )));
        }
        let couplings = wlc::Couplings::teacher(alpha).map_err(wlc_err)?;
        let net = wlc::Network::new(pathway, couplings, epsilon_of(epsilon)?).map_err(wlc_err)?;
        Ok(Self { net })
    }
}

#[pymethods]
impl Network {
    #[new]
    #[pyo3(signature = (order, alpha, epsilon = 1e-4))]
    fn new(order: &Bound<'_, PyAny>, alpha: &Bound<'_, PyAny>, epsilon: f64) -> PyResult<Self> {
        let order = convert::wholes(order, "order")?;
        Self::build(&order, convert::reals(alpha, "alpha", true)?, epsilon)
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

    /// x sampled at the times `t` (model units: finite, non-decreasing, from 0 to at most
    /// 1e8) from `x0` (default: the first motif of the order on), from the integrator's dense
    /// output: a float64 array of shape (len(t), n). Stops on Ctrl-C.
    #[pyo3(signature = (t, x0 = None))]
    fn simulate<'py>(
        &self,
        py: Python<'py>,
        t: &Bound<'py, PyAny>,
        x0: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let times = convert::reals(t, "t", true)?;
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
        if let Some(&last) = times.last()
            && last > MAX_SPAN
        {
            return Err(PyValueError::new_err(format!(
                "t reaches {last}: allowed at most {MAX_SPAN:e} model units (simulate in pieces, from the last x, for longer)"
            )));
        }
        let n = self.net.len();
        if times.len().saturating_mul(n) > MAX_VALUES {
            return Err(PyValueError::new_err(format!(
                "t has {} times: {} × {n} neurons is past the limit of {MAX_VALUES} values (2 GiB)",
                times.len(),
                times.len()
            )));
        }
        let x0 = match x0 {
            Some(x0) => {
                let x0 = convert::reals(x0, "x0", true)?;
                if x0.len() != n || x0.iter().any(|&v| !(v > 0.0)) {
                    return Err(PyValueError::new_err(format!(
                        "x0 must hold {n} activities > 0 (one per neuron); got {x0:?}"
                    )));
                }
                x0
            }
            None => wlc::initial_state(n, self.net.pathway().order()[0] - 1, self.net.epsilon()),
        };
        let mut solver = wlc::Solver::new(self.net.clone(), 0.0, &x0, wlc::Tolerances::default())
            .map_err(wlc_err)?;
        let mut out = vec![0.0; times.len() * n];
        let done = stop::interruptible(py, |flag| -> wlc::Result<()> {
            let mut reached = 0.0_f64;
            for (k, &tk) in times.iter().enumerate() {
                // Long gaps between samples are crossed in strides, each followed by a look
                // at the flag.
                while tk - reached > STRIDE {
                    reached += STRIDE;
                    solver.advance_to(reached)?;
                    if flag.load(Ordering::Relaxed) {
                        return Ok(());
                    }
                }
                solver.sample(tk, &mut out[k * n..(k + 1) * n])?;
                reached = reached.max(tk);
                if k % 4096 == 0 && flag.load(Ordering::Relaxed) {
                    return Ok(());
                }
            }
            Ok(())
        })?;
        done.or_interrupt()?.map_err(wlc_err)?;
        PyArray1::from_vec(py, out).reshape([times.len(), n])
    }

    /// dx/dt = x ⊙ (1 − ρx) + ε at `x` (paper eq. 3).
    fn rhs<'py>(
        &self,
        py: Python<'py>,
        x: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let x = convert::reals(x, "x", true)?;
        if x.len() != self.net.len() {
            return Err(PyValueError::new_err(format!(
                "x has {} entries but the network has {} neurons",
                x.len(),
                self.net.len()
            )));
        }
        let mut dx = vec![0.0; x.len()];
        self.net.rhs(&x, &mut dx);
        Ok(PyArray1::from_vec(py, dx))
    }

    /// Pickled as the arguments that make it again.
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Reduced<'py>> {
        let class = py.get_type::<Self>().into_any();
        Ok((class, (self.order(), self.alpha(), self.epsilon())))
    }

    fn __eq__(&self, other: &Self) -> bool {
        self.order() == other.order()
            && self.alpha() == other.alpha()
            && self.epsilon() == other.epsilon()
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

/// Add the class to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Network>()
}
