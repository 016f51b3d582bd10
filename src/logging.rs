//! What mimic is doing, for whoever asks: `RUST_LOG=info mimic run …` (or `debug`, or
//! `mimic=debug,engine=info`) logs the steps of a command on standard error — planning, the
//! run, the outputs, each sweep teacher. Without `RUST_LOG` only errors would show, and mimic
//! logs none (its errors are its messages), so the default output is unchanged.

/// Start the logger from `RUST_LOG` (once; later calls do nothing).
pub fn init() {
    let _ = env_logger::Builder::from_env(env_logger::Env::default())
        .format_timestamp_millis()
        .try_init();
}

/// The examples of this module's items, run as tests (the module is private, so
/// rustdoc cannot run them).
#[cfg(test)]
mod examples {
    #[test]
    fn example_init() {
        crate::logging::init();
        crate::logging::init();
    }
}
