//! `mimic drive`: a config's teacher (or what a finished run's learner learned) played at
//! wall-clock pace, one JSON line per control tick on standard output, for a bridge to forward
//! to a real device (see `examples/ros2/bridge.py`).
//!
//! Each line is `{"t": s, …the backend's command…}`; for the robot `{"t": 0.02, "linear_x":
//! 0.1, "angular_z": 0.0, "motif": 1}` (m/s, rad/s counter-clockwise, 1-based). Ctrl-C (or
//! SIGTERM) ends it with a stopping line (zero velocity) and exit status 0; a closed pipe ends
//! it quietly with exit status 0.

use crate::config::Config;
use crate::console::{LineOut, Sent, Wait, json_line};
use crate::error::{MimicError, Result};
use crate::registry::Registry;
use engine::plugin::LiveDevice;
use engine::{Clock, Observer, Run, Sample, TeacherSource};
use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// What to drive and for how long.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct DriveOptions {
    /// A config whose teacher is driven.
    pub config: Option<PathBuf>,
    /// A finished run's folder: drive what its learner learned.
    pub learned: Option<PathBuf>,
    /// Ticks per second (default: the backend's control rate).
    pub rate_hz: Option<f64>,
    /// Stop after this many seconds (default: run until stopped).
    pub seconds: Option<f64>,
    /// Print the camera's poses of the teacher instead of its commands.
    pub poses: bool,
}

/// `mimic drive`.
///
/// # Errors
/// Bad flags or config, a backend without a live mode, a learner that learned no runnable
/// network.
pub fn drive_command(opts: &DriveOptions, registry: &Registry) -> Result<()> {
    let cfg = match (&opts.config, &opts.learned) {
        (Some(path), None) => Config::load_with(path, registry)?,
        (None, Some(dir)) => crate::learned::learned_config(dir, registry)?,
        _ => {
            return Err(MimicError::Flag {
                flag: "drive",
                message: "give a CONFIG or --learned DIR (one of them)".into(),
            });
        }
    };
    let Some(choice) = &cfg.backend else {
        return Err(no_live(&cfg));
    };
    let Some(device) = choice.backend.live() else {
        return Err(no_live(&cfg));
    };
    let rate = opts.rate_hz.unwrap_or_else(|| device.rate_hz());
    if !(rate > 0.0 && rate <= 1000.0) {
        return Err(MimicError::Flag {
            flag: "--rate-hz",
            message: format!("{rate} is out of range: allowed 0 < rate ≤ 1000 Hz"),
        });
    }
    let ticks = match opts.seconds {
        None => usize::MAX,
        Some(s) if s > 0.0 && s <= 1e7 => ((s * rate).round() as usize).max(1),
        Some(s) => {
            return Err(MimicError::Flag {
                flag: "--seconds",
                message: format!("{s} is out of range: allowed 0 < seconds ≤ 1e7"),
            });
        }
    };
    // Ctrl-C and SIGTERM stop the command at its next step; what ran is written.
    let stop = crate::interrupt::install();
    // What `mimic run` would refuse (a time scale of 5e-324 s, a period no sample resolves),
    // `drive` refuses too, before it spins on it.
    let crate::plan::Plan {
        prepared: _,
        teacher,
    } = crate::plan::plan(&cfg, true)?;
    let camera = if opts.poses {
        match device.camera() {
            Some(c) => Some(c),
            None => {
                return Err(MimicError::Flag {
                    flag: "--poses",
                    message: format!(
                        "{}: its backend has no camera (the robot has)",
                        cfg.path.display()
                    ),
                });
            }
        }
    } else {
        None
    };
    let mut live = Live {
        device,
        camera,
        out: LineOut::default(),
        start: Instant::now(),
        stop: stop.clone(),
        t: 0.0,
    };
    Run::new(
        TeacherSource::network(teacher.network.clone(), &teacher.initial_state())?.untracked(),
        Clock::rate(rate, teacher.time_scale_s),
    )
    .observer(&mut live)
    .interrupt(stop)
    .samples(ticks - 1)
    .run()?;
    live.finish();
    match live.out.failed.take() {
        Some(source) => Err(MimicError::Write {
            path: "standard output".into(),
            source,
        }),
        None => Ok(()),
    }
}

fn no_live(cfg: &Config) -> MimicError {
    MimicError::Flag {
        flag: "drive",
        message: format!(
            "{}: its [backend] has no live mode (the robot has: kind = \"robot\")",
            cfg.path.display()
        ),
    }
}

/// Writes each tick's line at its wall-clock time.
struct Live {
    device: Box<dyn LiveDevice>,
    camera: Option<Box<dyn engine::plugin::LiveCamera>>,
    out: LineOut,
    start: Instant,
    stop: Arc<AtomicBool>,
    t: f64,
}

impl Live {
    /// The stopping line, unless the reader has gone.
    fn finish(&mut self) {
        if self.camera.is_none() {
            let line = json_line(self.t, self.device.stop());
            // A reader that stalls gets a second to take the stopping line.
            self.out.write(&line, Wait::For(Duration::from_secs(1)));
        }
    }
}

impl Observer for Live {
    fn sample(&mut self, s: &Sample<'_>) {
        let line = match &mut self.camera {
            Some(c) => match c.see(s.x, s.t_s) {
                Some(fields) => json_line(s.t_s, fields),
                None => return,
            },
            None => json_line(s.t_s, self.device.command(s.x)),
        };
        // Absolute deadlines: no drift however long the drive.
        let due = self.start + Duration::from_secs_f64(s.t_s);
        if let Some(wait) = due.checked_duration_since(Instant::now()) {
            std::thread::sleep(wait);
        }
        self.t = s.t_s;
        // A reader that went away is the normal end (a failure is kept in `out.failed`); one
        // that stalls holds the drive back, but Ctrl-C still stops it.
        if self.out.write(&line, Wait::Until(&self.stop)) == Sent::Closed {
            self.stop.store(true, Ordering::Relaxed);
        }
    }
}
