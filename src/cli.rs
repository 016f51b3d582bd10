//! The `mimic` command line: verbs, flags, exit codes (0 success, 2 bad input, 1 failed run).

use crate::error::{MimicError, Result};
pub use crate::rhythm::{calibrate_json, calibrate_value, durations_json, durations_value};
use crate::rhythm::{check_epsilon, parse_list};
use clap::{Args, FromArgMatches, Parser, Subcommand};
use std::path::PathBuf;

/// Learn a sequence of behaviours by watching another machine.
#[derive(Debug, Parser)]
#[command(name = "mimic", version, about, long_about = None)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// What `run` and `render` share: the config, where to write, how long, how loud.
#[derive(Debug, Args)]
pub struct Target {
    /// The config file.
    pub config: PathBuf,
    /// Output folder (default: `run.out` of the config, else `out/<config name>/`).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Teacher periods to simulate (overrides `run.periods`).
    #[arg(long)]
    pub periods: Option<usize>,
    /// Print nothing but errors.
    #[arg(long)]
    pub quiet: bool,
    /// Run past the documented work and output limits (see `mimic check`).
    #[arg(long = "allow-large")]
    pub allow_large: bool,
}

impl Target {
    /// The session flags for this target.
    fn flags(
        &self,
        seed: Option<u64>,
        json: bool,
        teacher_only: bool,
    ) -> crate::command::RunFlags<'_> {
        crate::command::RunFlags {
            out: self.out.as_deref(),
            periods: self.periods,
            seed,
            quiet: self.quiet,
            json,
            teacher_only,
            allow_large: self.allow_large,
        }
    }
}

/// The verbs.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run a teacher/learner pair from a TOML config and write every output.
    ///
    /// Example: mimic run configs/robot-flower.toml --out out/flower
    Run {
        /// Config, output folder, periods, quiet.
        #[command(flatten)]
        target: Target,
        /// The learner's seed (overrides `learner.seed`), an integer ≥ 0.
        #[arg(long, allow_hyphen_values = true)]
        seed: Option<u64>,
        /// Print the summary as JSON on stdout.
        #[arg(long)]
        json: bool,
    },
    /// Render the teacher's behaviour alone (activity, path or WAV), without a learner.
    ///
    /// Example: mimic render configs/audio-melody.toml --out out/melody-teacher
    Render {
        /// Config, output folder, periods, quiet.
        #[command(flatten)]
        target: Target,
        /// Print the summary as JSON on stdout.
        #[arg(long)]
        json: bool,
    },
    /// Validate a config without running it.
    ///
    /// Example: mimic check configs/robot-flower.toml
    Check {
        /// The config file.
        config: PathBuf,
        /// Accept runs past the documented work and output limits.
        #[arg(long = "allow-large")]
        allow_large: bool,
        /// Print what was checked as JSON on stdout: the config, its motifs, the teacher's
        /// order and period.
        #[arg(long)]
        json: bool,
    },
    /// Play a config's teacher (or what a run's learner learned) at wall-clock pace: one JSON
    /// line per control tick on stdout, for a bridge to a real robot; Ctrl-C or a closed pipe
    /// stops it (a zero-velocity line last after Ctrl-C).
    ///
    /// Example: mimic drive configs/robot-flower.toml --seconds 10 | head
    Drive {
        /// The config file (a backend with a live mode: kind = "robot").
        config: Option<PathBuf>,
        /// A finished run's output folder: drive what its learner learned.
        #[arg(long)]
        learned: Option<PathBuf>,
        /// Ticks per second (default: the backend's control rate).
        #[arg(long = "rate-hz", allow_hyphen_values = true)]
        rate_hz: Option<f64>,
        /// Stop after this many seconds (default: until Ctrl-C or a closed pipe).
        #[arg(long, allow_hyphen_values = true)]
        seconds: Option<f64>,
        /// Print what a camera sees of the teacher instead of its commands: one pose line
        /// `{"t": s, "x": m, "y": m, "heading": rad}` per camera frame (the backend's
        /// camera_rate_hz and camera_noise_m), for `mimic live`.
        #[arg(long)]
        poses: bool,
    },
    /// Learn while watching: read the teacher from standard input as it comes (`[teacher] live =
    /// "poses" | "pcm" | "activity"`), act on every sample (the learner's commands as JSON
    /// lines on stdout), write the run folder at the end of the stream or on Ctrl-C.
    ///
    /// Example: mimic drive configs/robot-flower.toml --poses --seconds 400 | mimic live configs/robot-flower-live.toml --clock stream
    Live {
        /// The config file (its `[teacher]` has `live = ...`).
        config: PathBuf,
        /// Whose clock: "wall" (the learner acts in real time) or "stream" (as fast as the
        /// stream comes: tests, replays).
        #[arg(long, default_value = "wall")]
        clock: String,
        /// Output folder (default: `run.out`, else `out/NAME/` after the config file).
        #[arg(long)]
        out: Option<PathBuf>,
        /// No closing line on standard error.
        #[arg(long)]
        quiet: bool,
        /// The closing report as JSON: the run's summary, one line on standard error
        /// (standard output carries the commands).
        #[arg(long)]
        json: bool,
        /// Read the default microphone instead of standard input (`live = "pcm"`; feature
        /// `microphone`).
        #[cfg(feature = "microphone")]
        #[arg(long)]
        microphone: bool,
    },
    /// Print the on-times and period of a network as JSON.
    ///
    /// Example: mimic durations --order 1,3,2 --alpha 0.2,0.6,0.8 --epsilon 1e-4
    Durations {
        /// Motif order, 1-based, comma-separated.
        #[arg(long)]
        order: String,
        /// α per motif (motif 1 first), each in (0, 1).
        #[arg(long, allow_hyphen_values = true)]
        alpha: String,
        /// ε.
        #[arg(long, default_value_t = crate::config::DEFAULT_EPSILON, allow_hyphen_values = true)]
        epsilon: f64,
        /// Seconds per model time unit.
        #[arg(long = "time-scale", default_value_t = crate::config::DEFAULT_TIME_SCALE_S, allow_hyphen_values = true)]
        time_scale: f64,
    },
    /// Find α (and the time scale, if not given) for target durations; prints JSON.
    ///
    /// Example: mimic calibrate --order 1,3,6,4,2,5 --durations 7.0,7.1,4.1,4.1,9.4,11.0
    Calibrate {
        /// Motif order, 1-based, comma-separated.
        #[arg(long)]
        order: String,
        /// Target on-time per motif in seconds (motif 1 first).
        #[arg(long, allow_hyphen_values = true)]
        durations: String,
        /// ε.
        #[arg(long, default_value_t = crate::config::DEFAULT_EPSILON, allow_hyphen_values = true)]
        epsilon: f64,
        /// Seconds per model time unit; free (chosen so that min α + max α = 1) when absent.
        #[arg(long = "time-scale", allow_hyphen_values = true)]
        time_scale: Option<f64>,
    },
    /// Run an audio config, then play the teacher's and the learner's sound (feature `playback`).
    ///
    /// Example: mimic play configs/audio-melody.toml
    #[cfg(feature = "playback")]
    Play {
        /// The config file (with `[backend] kind = "audio"`).
        config: PathBuf,
    },
    /// Learn many random teachers in parallel: iterations (Theorem 3) and timing (Theorem 1).
    ///
    /// Example: mimic sweep --n 3,6,13 --count 200 --seed 1 --out sweep.csv
    ///
    /// On a cluster: mimic sweep … --shard 2/4 --out part-2.csv on each of four machines (or a
    /// Slurm job array / Kubernetes Indexed Job, read from the environment), then
    /// mimic sweep merge part-*.csv --out all.csv.
    Sweep(SweepArgs),
    /// Shell completions of this command line, on stdout.
    ///
    /// Example: mimic completions bash > ~/.local/share/bash-completion/completions/mimic
    Completions {
        /// bash, zsh, fish, elvish or powershell.
        shell: clap_complete::Shell,
    },
    /// The manual page (roff, section 1), on stdout.
    ///
    /// Example: mimic manpage > mimic.1 && man ./mimic.1
    Manpage,
}

/// `mimic sweep`: a sweep (or one shard of it), or `merge` of shards.
#[derive(Debug, Args)]
#[command(args_conflicts_with_subcommands = true)]
pub struct SweepArgs {
    /// `merge`: join shards.
    #[command(subcommand)]
    pub action: Option<SweepAction>,
    /// The sweep's flags.
    #[command(flatten)]
    pub run: SweepFlags,
}

/// What `mimic sweep` can do besides sweeping.
#[derive(Debug, Subcommand)]
pub enum SweepAction {
    /// Join the CSVs of a sweep's shards into the CSV the unsharded sweep writes.
    ///
    /// Example: mimic sweep merge part-1.csv part-2.csv part-3.csv part-4.csv --out all.csv
    Merge {
        /// The shards' CSVs.
        #[arg(required = true)]
        parts: Vec<PathBuf>,
        /// The joined CSV.
        #[arg(long)]
        out: PathBuf,
    },
}

/// The flags of a sweep.
#[derive(Debug, Args)]
pub struct SweepFlags {
    /// Network sizes, comma-separated.
    #[arg(long, default_value = "3,4,5,6,8,10,13")]
    pub n: String,
    /// Teachers per size.
    #[arg(long, default_value_t = 200)]
    pub count: usize,
    /// Base seed (each teacher's seed is derived from it, its size and its index).
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Smallest α drawn.
    #[arg(long = "alpha-min", default_value_t = 0.1, allow_hyphen_values = true)]
    pub alpha_min: f64,
    /// Largest α drawn.
    #[arg(long = "alpha-max", default_value_t = 0.9, allow_hyphen_values = true)]
    pub alpha_max: f64,
    /// ε.
    #[arg(long, default_value_t = crate::config::DEFAULT_EPSILON, allow_hyphen_values = true)]
    pub epsilon: f64,
    /// Observation step in model time units.
    #[arg(long, default_value_t = 0.1, allow_hyphen_values = true)]
    pub dt: f64,
    /// How each teacher is integrated: full (every neuron under DOP853), active-set (the
    /// moving neurons in full, the quiescent ones by their shared law) or auto (active-set
    /// where ε ≤ 1e-4 and n ≥ 16).
    #[arg(long, default_value = "auto", value_parser = parse_integration)]
    pub integration: wlc::Integration,
    /// CSV file of one row per teacher, written as each finishes.
    #[arg(long, default_value = "sweep.csv")]
    pub out: PathBuf,
    /// Run only part i of N (1 ≤ i ≤ N; teacher j is in part j mod N + 1). Without it, a
    /// Slurm job array (SLURM_ARRAY_TASK_ID, SLURM_ARRAY_TASK_COUNT) or a Kubernetes Indexed
    /// Job (JOB_COMPLETION_INDEX with --shards) picks the part.
    #[arg(long)]
    pub shard: Option<String>,
    /// The number of parts when a Kubernetes Indexed Job's JOB_COMPLETION_INDEX picks one.
    #[arg(long)]
    pub shards: Option<usize>,
    /// Keep the rows already in --out (from a run that was interrupted) and run the rest.
    #[arg(long)]
    pub resume: bool,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
    /// Print the rows as JSON on stdout (an array of objects with the CSV's columns) instead
    /// of the table.
    #[arg(long)]
    pub json: bool,
}

/// `--integration`'s value, or an error naming the choices.
fn parse_integration(value: &str) -> std::result::Result<wlc::Integration, String> {
    wlc::Integration::parse(value).ok_or_else(|| {
        format!(
            "unknown integration \"{value}\"; expected one of {}",
            wlc::Integration::NAMES.join(", ")
        )
    })
}

fn sweep_command(args: SweepArgs) -> Result<()> {
    if let Some(SweepAction::Merge { parts, out }) = args.action {
        let parts: Vec<&std::path::Path> = parts.iter().map(PathBuf::as_path).collect();
        refuse_non_file(&out)?;
        let _lock = crate::lock::OutputLock::take(&out, "--out")?;
        if let Some(p) = parts.iter().find(|p| same_path(p, &out)) {
            return Err(MimicError::Flag {
                flag: "--out",
                message: format!(
                    "{} is also a part being merged: merging into it would replace a part; give another --out",
                    p.display()
                ),
            });
        }
        let text = crate::sweep::merge(&parts)?;
        let rows = text.lines().count() - 1;
        crate::sweep::replace_file(&out, &text)?;
        crate::console::outln!(
            "wrote {} ({rows} teachers from {} parts)",
            out.display(),
            parts.len()
        )?;
        return Ok(());
    }
    let f = args.run;
    check_epsilon(f.epsilon)?;
    let sizes: Vec<usize> = parse_list("--n", &f.n)?;
    if let Some((_, &n)) = sizes
        .iter()
        .enumerate()
        .find(|(i, n)| sizes[..*i].contains(n))
    {
        return Err(MimicError::Flag {
            flag: "--n",
            message: format!(
                "lists {n} twice: give each size once (--count sets how many teachers of each)"
            ),
        });
    }
    let opts = crate::sweep::SweepOptions {
        sizes: sizes.clone(),
        count: f.count,
        seed: f.seed,
        alpha_range: (f.alpha_min, f.alpha_max),
        epsilon: f.epsilon,
        dt: f.dt,
        progress: !f.quiet,
        integration: f.integration,
    };
    let shard = match &f.shard {
        Some(s) => s.parse()?,
        None => {
            crate::sweep::Shard::from_env(|k| std::env::var(k).ok(), f.shards)?.unwrap_or_default()
        }
    };
    refuse_non_file(&f.out)?;
    // Ctrl-C and SIGTERM stop the command at its next step; what ran is written.
    let interrupt = crate::interrupt::install();
    let outcome = crate::sweep::run_to_file(&opts, shard, &f.out, f.resume, &interrupt)?;
    if outcome.interrupted {
        return Err(MimicError::SweepInterrupted {
            done: outcome.rows.len(),
            total: outcome.total,
            out: f.out.clone(),
        });
    }
    let rows: Vec<crate::sweep::SweepRow> = outcome.rows.into_iter().map(|(_, r)| r).collect();
    if f.json {
        let list: Vec<serde_json::Value> = rows.iter().map(crate::sweep::row_json).collect();
        crate::console::outln!(
            "{}",
            serde_json::to_string_pretty(&list).unwrap_or_default()
        )?;
    } else {
        crate::console::out(&crate::sweep::table(&rows, &sizes))?;
    }
    if !f.quiet {
        let part = if shard.count > 1 {
            format!(", shard {}", shard.label())
        } else {
            String::new()
        };
        let kept = if outcome.resumed > 0 {
            format!(", {} kept from before", outcome.resumed)
        } else {
            String::new()
        };
        crate::console::outln!(
            "wrote {} ({} teachers{part}{kept})",
            f.out.display(),
            rows.len()
        )?;
    }
    Ok(())
}

/// `mimic check`: the config planned as `run` would plan it, nothing run.
fn check_command(
    path: &std::path::Path,
    allow_large: bool,
    json: bool,
    registry: &crate::Registry,
) -> Result<()> {
    let cfg = crate::config::Config::load_with(path, registry)?;
    let plan = crate::plan::plan(&cfg, allow_large)?;
    // The devices built as `run` builds them: a backend that disagrees with itself fails here.
    drop(crate::session::staged(
        &cfg,
        cfg.learner.is_some(),
        plan.teacher.network.len(),
    )?);
    if json {
        let t = &plan.teacher;
        let order = t.network.pathway().order();
        let v = serde_json::json!({
            "config": cfg.path,
            "ok": true,
            "motifs": cfg.n(),
            "teacher": {
                "order": order,
                "period_s": t.period_s(),
                "durations_s": t.durations.seconds(t.time_scale_s),
            },
            // As `summary.json`'s `network.time_unit`: the unit of every `_s` value here.
            "time_unit": crate::session::time_unit(&cfg, &plan.prepared).short(),
        });
        crate::console::outln!("{}", serde_json::to_string_pretty(&v).unwrap_or_default())
    } else {
        crate::console::outln!("{}: ok ({} motifs)", cfg.path.display(), cfg.n())
    }
}

/// `--out` must be a regular file or nothing: never a folder, a device, a FIFO or a link.
fn refuse_non_file(out: &std::path::Path) -> Result<()> {
    if let Ok(meta) = std::fs::symlink_metadata(out)
        && !meta.is_file()
    {
        return Err(MimicError::Flag {
            flag: "--out",
            message: format!(
                "{}: is not a regular file (a folder, a device, a FIFO or a link): refusing to replace it",
                out.display()
            ),
        });
    }
    // Only a sweep CSV mimic wrote (its header) is replaced: never a user's other file.
    if std::fs::metadata(out).is_ok_and(|m| m.len() > 0) {
        let first = engine::input::first_line(out).unwrap_or_default();
        if ![crate::sweep::HEADER, crate::sweep::LEGACY_HEADER].contains(&first.trim_end()) {
            return Err(MimicError::Flag {
                flag: "--out",
                message: format!(
                    "{}: exists and is not a sweep CSV mimic wrote (its first line is {:?}, not the header {:?}): refusing to replace it; give another --out or move the file",
                    out.display(),
                    first.trim_end().chars().take(60).collect::<String>(),
                    crate::sweep::HEADER
                ),
            });
        }
    }
    Ok(())
}

/// Two names of one file (a file that does not exist yet is only itself).
fn same_path(a: &std::path::Path, b: &std::path::Path) -> bool {
    match (a.canonicalize(), b.canonicalize()) {
        (Ok(a), Ok(b)) => a == b,
        _ => a == b,
    }
}

#[cfg(feature = "playback")]
fn play_command(path: &std::path::Path) -> Result<()> {
    let cfg = crate::config::Config::load(path)?;
    if cfg.backend.as_ref().is_none_or(|b| b.kind != "audio") {
        return Err(MimicError::Flag {
            flag: "play",
            message: format!(
                "{} has no [backend] kind = \"audio\": nothing to play",
                path.display()
            ),
        });
    }
    let folder = crate::session::output_folder(&cfg, None);
    crate::session::run(&cfg, &folder)?;
    for name in ["teacher.wav", "learner.wav"] {
        let file = folder.join(name);
        if !file.exists() {
            continue;
        }
        let audio = motifs_audio::wav::read(&file).map_err(|e| MimicError::Flag {
            flag: "play",
            message: e.to_string(),
        })?;
        crate::console::outln!("playing {} ({:.1} s)", file.display(), audio.duration_s())?;
        crate::playback::play(&audio.to_mono(), audio.sample_rate)?;
    }
    Ok(())
}

/// Run the CLI with the default plug-ins; returns the process exit status.
pub fn main() -> std::process::ExitCode {
    main_with(crate::Registry::default())
}

/// Run the CLI with the plug-ins of `registry`: a binary of one's own that knows one's own
/// backend kinds (see `examples/custom_backend.rs`).
///
/// ```no_run
/// fn main() -> std::process::ExitCode {
///     mimic::cli::main_with(mimic::Registry::default())
/// }
/// ```
pub fn main_with(registry: crate::Registry) -> std::process::ExitCode {
    main_as(crate::program::Program::default(), registry)
}

/// [`main_with`] under a name, about text and version of one's own (`--help`, `--version`,
/// completions, the manual page), for a third-party binary.
///
/// ```no_run
/// fn main() -> std::process::ExitCode {
///     let me = mimic::program::Program { name: "ledmimic", about: "mimic with LEDs", version: "1.0.0" };
///     mimic::cli::main_as(me, mimic::Registry::default())
/// }
/// ```
pub fn main_as(
    program: crate::program::Program,
    registry: crate::Registry,
) -> std::process::ExitCode {
    let cli = match program
        .command()
        .try_get_matches()
        .and_then(|m| Cli::from_arg_matches(&m))
    {
        Ok(cli) => cli,
        // --help and --version end here too, with clap's own exit status.
        Err(e) => e.exit(),
    };
    crate::logging::init();
    // Ctrl-C and SIGTERM stop every command at its next step (planning included).
    crate::interrupt::install();
    let result = match cli.command {
        Command::Run { target, seed, json } => crate::command::run_command_with(
            &target.config,
            &target.flags(seed, json, false),
            &registry,
        ),
        Command::Render { target, json } => crate::command::run_command_with(
            &target.config,
            &target.flags(None, json, true),
            &registry,
        ),
        Command::Check {
            config,
            allow_large,
            json,
        } => check_command(&config, allow_large, json, &registry),
        Command::Completions { shell } => crate::console::out(&program.completions(shell)),
        Command::Manpage => crate::console::out(&program.manpage()),
        Command::Durations {
            order,
            alpha,
            epsilon,
            time_scale,
        } => durations_json(&order, &alpha, epsilon, time_scale).and_then(|v| {
            crate::console::outln!("{}", serde_json::to_string_pretty(&v).unwrap_or_default())
        }),
        Command::Calibrate {
            order,
            durations,
            epsilon,
            time_scale,
        } => calibrate_json(&order, &durations, epsilon, time_scale).and_then(|v| {
            crate::console::outln!("{}", serde_json::to_string_pretty(&v).unwrap_or_default())
        }),
        #[cfg(feature = "playback")]
        Command::Play { config } => play_command(&config),
        Command::Drive {
            config,
            learned,
            rate_hz,
            seconds,
            poses,
        } => crate::drive::drive_command(
            &crate::drive::DriveOptions {
                config,
                learned,
                rate_hz,
                seconds,
                poses,
            },
            &registry,
        ),
        Command::Live {
            config,
            clock,
            out,
            quiet,
            json,
            #[cfg(feature = "microphone")]
            microphone,
        } => match clock.as_str() {
            "wall" | "stream" => {
                let opts = crate::live::LiveOptions {
                    clock: if clock == "wall" {
                        engine::live::LiveClock::Wall
                    } else {
                        engine::live::LiveClock::Stream
                    },
                    out: out.as_deref(),
                    quiet,
                    json,
                };
                #[cfg(feature = "microphone")]
                let from_microphone = microphone;
                #[cfg(not(feature = "microphone"))]
                let from_microphone = false;
                crate::live::live_main(&config, &opts, &registry, from_microphone)
            }
            other => Err(crate::error::MimicError::Flag {
                flag: "--clock",
                message: format!("{other:?}: allowed \"wall\" or \"stream\""),
            }),
        },
        Command::Sweep(args) => sweep_command(args),
    };
    match result {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            crate::console::warn(&format!("error: {e}"));
            std::process::ExitCode::from(e.exit_code())
        }
    }
}
