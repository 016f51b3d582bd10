//! What mimic is doing, for whoever asks: `RUST_LOG=info mimic run …` (or `debug`, or
//! `mimic=debug,engine=info`) logs the steps of a command on standard error — planning, the
//! run, the outputs, each sweep teacher. Without `RUST_LOG` only errors would show, and mimic
//! logs none (its errors are its messages), so the default output is unchanged.

/// Start the logger from `RUST_LOG` (once; later calls do nothing).
///
/// ```
/// mimic::logging::init();
/// mimic::logging::init();
/// ```
pub fn init() {
    let _ = env_logger::Builder::from_env(env_logger::Env::default())
        .format_timestamp_millis()
        .try_init();
}
