//! Errors of the run engine.

/// What can stop a run from running.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum EngineError {
    /// The network, the integrator or the learner failed.
    #[error(transparent)]
    Network(#[from] wlc::WlcError),
    /// A backend that does not fit the run.
    #[error("the {role} backend: {source}")]
    Backend {
        /// `teacher` or `learner`.
        role: &'static str,
        /// What is wrong.
        source: wlc::WlcError,
    },
    /// A learner-side backend without a learner network to drive it.
    #[error("a learner backend needs a learner whose own network runs")]
    NoLearnerNetwork,
    /// A run with no way to end: no sample budget, no stop condition, a teacher that plays on.
    #[error("the run has no end: give it a sample budget or a stop condition")]
    Endless,
}

/// Result alias of the engine.
pub type Result<T> = std::result::Result<T, EngineError>;
