//! Errors of the front door, split by who is at fault: the input (exit 2) or the run (exit 1).

pub use engine::config::Location;
use std::path::PathBuf;

/// Everything `mimic` reports to its user.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum MimicError {
    /// A config value that is wrong, with its place in the file.
    #[error("{location}: {key}: {message}")]
    Config {
        /// Where.
        location: Location,
        /// The dotted key, e.g. `teacher.alpha[3]`.
        key: String,
        /// What is wrong and what is allowed.
        message: String,
    },
    /// A config that is not even valid TOML for our schema (syntax, type, unknown key).
    #[error("{location}: {message}")]
    Syntax {
        /// Where.
        location: Location,
        /// The parser's message.
        message: String,
    },
    /// A config whose values are each in range but cannot work together (e.g. a duration the
    /// network cannot make at the configured time scale), found when the run starts.
    #[error("{}{}: {key}: {message}", file.display(), at.map_or(String::new(), |(l, c)| format!(":{l}:{c}")))]
    Infeasible {
        /// The config file.
        file: PathBuf,
        /// Line and column of the key's value, when the config writes it.
        at: Option<(usize, usize)>,
        /// The key to change.
        key: &'static str,
        /// What is wrong.
        message: String,
    },
    /// A config file that cannot be read.
    #[error("cannot read config {}: {source}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// A bad command-line flag value.
    #[error("{flag}: {message}")]
    Flag {
        /// The flag, e.g. `--alpha`.
        flag: &'static str,
        /// What is wrong and what is allowed.
        message: String,
    },
    /// The network or the learner failed while running.
    #[error(transparent)]
    Network(#[from] wlc::WlcError),
    /// A live stream ended before one cycle of its teacher was seen: nothing was learned
    /// and nothing is written.
    #[error(
        "the stream ended before one cycle of the teacher was seen: {message}; nothing written"
    )]
    NoCycleSeen {
        /// How far it went and its faults.
        message: String,
    },
    /// The learner did not find the teacher's wiring within the periods simulated.
    #[error("the learner did not find the teacher's order within {periods} periods; what it learned is in {}", out.display())]
    NotLearned {
        /// Periods simulated.
        periods: usize,
        /// Where the outputs are.
        out: PathBuf,
    },
    /// Writing an output failed.
    #[error("cannot write {}: {source}", path.display())]
    Write {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The run was stopped (Ctrl-C, SIGTERM); what ran is written.
    #[error("interrupted at {at_s:.3} s of behaviour; what ran is in {}", out.display())]
    Interrupted {
        /// The time reached, s.
        at_s: f64,
        /// Where the outputs are.
        out: PathBuf,
    },
    /// Stopped (Ctrl-C, SIGTERM) while preparing a run, before any output was written.
    #[error("interrupted (Ctrl-C or SIGTERM) while {step}: nothing was written")]
    InterruptedBefore {
        /// What it was doing.
        step: &'static str,
    },
    /// A sweep was stopped (Ctrl-C, SIGTERM); its finished rows are in its CSV.
    #[error("interrupted with {done} of {total} teachers finished; their rows are in {}: run the same command with --resume to finish", out.display())]
    SweepInterrupted {
        /// Rows in the file.
        done: usize,
        /// Rows of this sweep (or shard).
        total: usize,
        /// The CSV.
        out: PathBuf,
    },
    /// A backend that does not fit the run (its motif count, its rate).
    #[error(transparent)]
    Engine(engine::EngineError),
}

impl From<engine::config::ConfigError> for MimicError {
    fn from(e: engine::config::ConfigError) -> Self {
        match e {
            engine::config::ConfigError::Value {
                location,
                key,
                message,
            } => MimicError::Config {
                location,
                key,
                message,
            },
            engine::config::ConfigError::Syntax { location, message } => {
                MimicError::Syntax { location, message }
            }
            other => MimicError::Syntax {
                location: Location {
                    file: PathBuf::new(),
                    line: 0,
                    column: 0,
                },
                message: other.to_string(),
            },
        }
    }
}

impl From<engine::WriteError> for MimicError {
    fn from(e: engine::WriteError) -> Self {
        MimicError::Write {
            path: e.path,
            source: e.source,
        }
    }
}

impl From<engine::EngineError> for MimicError {
    fn from(e: engine::EngineError) -> Self {
        match e {
            engine::EngineError::Network(w) => MimicError::Network(w),
            other => MimicError::Engine(other),
        }
    }
}

impl MimicError {
    /// The process exit status: 2 for bad input, 1 for a run that failed, 130 for a run that
    /// was interrupted (as a shell reports SIGINT).
    pub fn exit_code(&self) -> u8 {
        match self {
            MimicError::Interrupted { .. }
            | MimicError::InterruptedBefore { .. }
            | MimicError::SweepInterrupted { .. }
            | MimicError::Network(wlc::WlcError::Interrupted { .. }) => 130,
            MimicError::Config { .. }
            | MimicError::Syntax { .. }
            | MimicError::Read { .. }
            | MimicError::Infeasible { .. }
            | MimicError::Flag { .. } => 2,
            MimicError::Network(_)
            | MimicError::Write { .. }
            | MimicError::NotLearned { .. }
            | MimicError::NoCycleSeen { .. }
            | MimicError::Engine(_) => 1,
        }
    }
}

/// Result alias of the front door.
pub type Result<T> = std::result::Result<T, MimicError>;
