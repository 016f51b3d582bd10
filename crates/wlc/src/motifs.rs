//! The `Motifs` trait: how a backend turns network activity into behaviour.
//!
//! The network decides *which* motif runs and for how long; a backend decides what a motif
//! *is* (a wheel command, a sound, a blinking LED). The two meet only here: the run engine (the
//! `engine` crate) samples the activity `x(t)` at the backend's own rate and calls
//! [`Motifs::advance`] with it and the time step in seconds. See `examples/custom_backend.rs`
//! in the repository for a whole new backend in one file.

use crate::durations::argmax;
use crate::error::{Result, WlcError};

/// A motif backend: `n` motifs, one per neuron, driven by the activity of a network.
///
/// Three required methods; the rest have documented defaults.
///
/// ```
/// use wlc::Motifs;
///
/// /// Counts how many seconds each motif was the winner.
/// struct Stopwatch { seconds: Vec<f64> }
///
/// impl Motifs for Stopwatch {
///     type Behaviour = Vec<f64>;
///     fn motif_count(&self) -> usize { self.seconds.len() }
///     fn advance(&mut self, x: &[f64], dt: f64) {
///         let on = wlc::argmax(x);
///         self.seconds[on] += dt;
///     }
///     fn behaviour(&self) -> &Vec<f64> { &self.seconds }
/// }
///
/// let mut watch = Stopwatch { seconds: vec![0.0; 3] };
/// watch.advance(&[0.1, 0.9, 0.0], 0.5);
/// assert_eq!(watch.behaviour(), &vec![0.0, 0.5, 0.0]);
/// ```
pub trait Motifs {
    /// What the backend produces: a path, audio samples, a log of events.
    type Behaviour;

    /// Number of motifs; must equal the network's number of neurons.
    fn motif_count(&self) -> usize;

    /// Perform the motifs for `dt` seconds under the activity `x` (sampled at the start of the
    /// interval, `x.len() == motif_count()`). Most backends run motif `argmax(x)` (paper eq. 24).
    fn advance(&mut self, x: &[f64], dt: f64);

    /// The behaviour produced so far.
    fn behaviour(&self) -> &Self::Behaviour;

    /// How often the backend wants to see the activity, in Hz: the control rate at which the
    /// engine calls [`Motifs::advance`], not the rate of what it produces (a synthesiser's
    /// audio rate is its own). Default: 100 Hz.
    fn sample_rate_hz(&self) -> f64 {
        100.0
    }

    /// Forget the behaviour and start again: after `reset()`, the same inputs must reproduce
    /// the same behaviour bit for bit (phases, noise generators, clocks restored; checked by
    /// the conformance suite). Default: does nothing, right only for a backend without state.
    fn reset(&mut self) {}
}

/// The object-safe twin of [`Motifs`], for backends chosen at run time (`Box<dyn DynMotifs>`):
/// every `Motifs` is one through the blanket impl, with its behaviour reachable by
/// [`DynMotifs::as_any`] for the code that knows the concrete type.
///
/// ```
/// use wlc::{DynMotifs, Motifs, WinnerLog};
/// let mut backends: Vec<Box<dyn DynMotifs>> = vec![Box::new(WinnerLog::new(3, 10.0))];
/// backends[0].advance(&[0.1, 0.8, 0.1], 0.1);
/// let log = backends[0].as_any().downcast_ref::<WinnerLog>().unwrap();
/// assert_eq!(log.behaviour(), &vec![1]);
/// ```
pub trait DynMotifs {
    /// [`Motifs::motif_count`].
    fn motif_count(&self) -> usize;
    /// [`Motifs::advance`].
    fn advance(&mut self, x: &[f64], dt: f64);
    /// [`Motifs::sample_rate_hz`].
    fn sample_rate_hz(&self) -> f64;
    /// [`Motifs::reset`].
    fn reset(&mut self);
    /// The backend itself, to recover its concrete type and behaviour.
    fn as_any(&self) -> &dyn std::any::Any;
}

impl<M: Motifs + 'static> DynMotifs for M {
    fn motif_count(&self) -> usize {
        Motifs::motif_count(self)
    }
    fn advance(&mut self, x: &[f64], dt: f64) {
        Motifs::advance(self, x, dt);
    }
    fn sample_rate_hz(&self) -> f64 {
        Motifs::sample_rate_hz(self)
    }
    fn reset(&mut self) {
        Motifs::reset(self);
    }
    fn as_any(&self) -> &dyn std::any::Any {
        self
    }
}

/// Check that a backend fits a network of `n` neurons and wants a usable rate.
///
/// # Errors
/// [`WlcError::LengthMismatch`] when `motif_count() != n`, [`WlcError::ParameterOutOfRange`]
/// for a sample rate that is not finite and positive.
pub fn check_backend(backend: &dyn DynMotifs, n: usize) -> Result<()> {
    if backend.motif_count() != n {
        return Err(WlcError::LengthMismatch {
            what: "the backend's motif table",
            got: backend.motif_count(),
            n,
        });
    }
    let rate = backend.sample_rate_hz();
    if !(rate > 0.0 && rate.is_finite()) {
        return Err(WlcError::ParameterOutOfRange {
            what: "the backend's sample_rate_hz",
            value: rate,
            allowed: "a finite rate > 0 Hz",
        });
    }
    Ok(())
}

/// A recorded activity: samples `x[k]` at times `t[k]` (seconds).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ActivityTrace {
    /// Sample times, seconds, increasing.
    pub t: Vec<f64>,
    /// Activity estimate per sample, one value per motif.
    pub x: Vec<Vec<f64>>,
}

/// Backends whose behaviour can be read back into an activity estimate x̂(t) (audio can: each
/// motif has its own sound; a path cannot tell two "go straight" motifs apart).
///
/// ```
/// use wlc::{ActivityTrace, ReadActivity};
/// /// Behaviour is a list of (seconds, motif) events; read it back as one-hot activity.
/// struct Events;
/// impl ReadActivity for Events {
///     type Behaviour = Vec<(f64, usize)>;
///     fn read_activity(&self, b: &Self::Behaviour) -> wlc::Result<ActivityTrace> {
///         Ok(ActivityTrace {
///             t: b.iter().map(|e| e.0).collect(),
///             x: b.iter().map(|e| { let mut x = vec![0.0; 2]; x[e.1] = 1.0; x }).collect(),
///         })
///     }
/// }
/// let trace = Events.read_activity(&vec![(0.0, 1), (0.5, 0)]).unwrap();
/// assert_eq!(trace.x[0], vec![0.0, 1.0]);
/// ```
pub trait ReadActivity {
    /// The behaviour type read (e.g. audio samples).
    type Behaviour;

    /// Estimate the activity that produced `behaviour`.
    ///
    /// # Errors
    /// When the behaviour cannot be interpreted (wrong format, too short, …).
    fn read_activity(&self, behaviour: &Self::Behaviour) -> Result<ActivityTrace>;
}

/// The simplest backend: logs the winning motif (0-based) of every sample. Used when a config
/// has no backend, and in doc examples.
#[derive(Debug, Clone, PartialEq)]
pub struct WinnerLog {
    n: usize,
    rate_hz: f64,
    winners: Vec<usize>,
}

impl WinnerLog {
    /// `n` motifs sampled at `rate_hz`.
    pub fn new(n: usize, rate_hz: f64) -> Self {
        Self {
            n,
            rate_hz,
            winners: Vec::new(),
        }
    }
}

impl Motifs for WinnerLog {
    type Behaviour = Vec<usize>;
    fn motif_count(&self) -> usize {
        self.n
    }
    fn advance(&mut self, x: &[f64], _dt: f64) {
        self.winners.push(argmax(x));
    }
    fn behaviour(&self) -> &Vec<usize> {
        &self.winners
    }
    fn sample_rate_hz(&self) -> f64 {
        self.rate_hz
    }
    fn reset(&mut self) {
        self.winners.clear();
    }
}
