//! The backend conformance suite: what every backend must do, checked in one call from the
//! backend's own tests, at two levels.
//!
//! **Devices** ([`check`], any [`wlc::Motifs`]):
//!
//! 1. `motif_count()` is the network's n and `sample_rate_hz()` is finite and positive.
//! 2. `advance` survives extreme activities — every neuron at ε, one at 1 + ε, exact ties,
//!    a zero time step — without panicking (a caught panic is reported, not printed).
//! 3. After `reset()`, the same inputs reproduce the behaviour bit for bit, over a long run
//!    and after the device was driven by *another* teacher first: state that `reset` keeps
//!    shows, even state `behaviour()` does not show at once.
//! 4. Two backends made with the same seed behave identically; the backend is driven by a
//!    WLC teacher through the [`Run`] engine, at its own rate, for several periods.
//!
//! **Plug-ins** ([`check_plugin`], a [`Plugin`] and a `[backend]` table of its kind):
//!
//! 5. The table configures; a key of no backend is refused and named (in `[backend]` and in
//!    the first `[[backend.motifs]]`).
//! 6. `Backend::motif_count()` is the table's n and so are the devices' ([`stage_checked`],
//!    with and without a learner); the devices survive rule 2's extremes.
//! 7. A stage's teacher device, driven by one teacher, reset and driven by another, writes
//!    in [`crate::plugin::Stage::finish`] the same files, byte for byte, as a fresh stage
//!    driven by the second alone.
//! 8. `finish` writes files only under names of its own (not the engine's), each picture
//!    captioned, and a `summary.json` section under a key of its own.
//! 9. With [`Plugin::reads_recordings`]: [`Backend::read_recording`] of the file a teacher-only
//!    run wrote ([`Backend::seen_behaviour`]) gives back the teacher's cycle and its durations
//!    within 5 %; without it, `read_recording` gives `None`.
//!
//! ```
//! use wlc::WinnerLog;
//! engine::conformance::check(|_seed| WinnerLog::new(4, 50.0), 4).unwrap();
//! ```

use crate::clock::Clock;
use crate::config::{BackendTable, Source};
use crate::output::OutputDir;
use crate::plugin::{Backend, Plugin, RunFacts, Stage, StageSetup, stage_checked};
use crate::run::{Role, Run};
use crate::teacher::TeacherSource;
use std::cell::Cell;
use std::fmt::Debug;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};
use wlc::{Couplings, DynMotifs, MeasureOptions, Motifs, Network, Pathway, initial_state};

/// A rule a backend broke.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("backend conformance: {rule}: {detail}")]
pub struct Failure {
    /// The rule, as numbered in the module docs.
    pub rule: &'static str,
    /// What happened.
    pub detail: String,
}

fn fail(rule: &'static str, detail: impl Into<String>) -> Failure {
    Failure {
        rule,
        detail: detail.into(),
    }
}

const EPSILON: f64 = 1e-4;

/// Check the backend made by `make(seed)` for a network of `n` ≥ 3 neurons.
///
/// # Errors
/// The first rule broken.
pub fn check<M, F>(make: F, n: usize) -> Result<(), Failure>
where
    M: Motifs + 'static,
    M::Behaviour: PartialEq + Clone + Debug,
    F: Fn(u64) -> M,
{
    let mut backend = make(7);
    if backend.motif_count() != n {
        return Err(fail(
            "1 motif count",
            format!(
                "motif_count() = {} for a network of {n}",
                backend.motif_count()
            ),
        ));
    }
    let rate = backend.sample_rate_hz();
    if !(rate > 0.0 && rate.is_finite()) {
        return Err(fail("1 rate", format!("sample_rate_hz() = {rate}")));
    }
    survives_extremes(&mut backend, n)?;
    let first = drive(&mut make(11), n)?;
    for k in 0..n {
        let mut again = make(11);
        prime(&mut again, n, k)?;
        again.reset();
        if drive(&mut again, n)? != first {
            return Err(fail(
                "3 reset",
                format!(
                    "after another teacher (ending with motif {} on) and reset(), the same activity gave another behaviour: reset() must restore every piece of state (phases, noise generators, clocks, the last motif)",
                    k + 1
                ),
            ));
        }
    }
    let twin = drive(&mut make(11), n)?;
    if twin != first {
        return Err(fail(
            "4 seed",
            "two backends made with the same seed behaved differently",
        ));
    }
    Ok(())
}

/// Rule 2: `device` advanced at its rate and by a zero step through [`extremes`].
fn survives_extremes(device: &mut dyn DynMotifs, n: usize) -> Result<(), Failure> {
    let dt = 1.0 / device.sample_rate_hz();
    for (name, x) in extremes(n) {
        let survived = quietly(|| {
            device.advance(&x, dt);
            device.advance(&x, 0.0);
        });
        if let Err(why) = survived {
            return Err(fail(
                "2 extreme activity",
                format!("advance panicked on {name}: {why}"),
            ));
        }
    }
    Ok(())
}

/// Activities at the edges of what a WLC network produces.
fn extremes(n: usize) -> Vec<(&'static str, Vec<f64>)> {
    let mut one = vec![EPSILON; n];
    one[n - 1] = 1.0 + EPSILON;
    let mut two = vec![EPSILON; n];
    two[0] = 0.5;
    two[1] = 0.5;
    vec![
        ("every neuron at ε", vec![EPSILON; n]),
        ("one neuron at 1 + ε", one),
        ("a tie between two neurons", two),
        ("all neurons equal", vec![1.0 / n as f64; n]),
    ]
}

/// The suite's order of `n` motifs: 1, then the odd motifs, then the even ones (1 3 2 for
/// three, 1 3 5 2 4 for five), so that a backend reading motifs in table order fails.
fn suite_order(n: usize) -> Vec<i64> {
    let n = n as i64;
    std::iter::once(1)
        .chain((3..=n).step_by(2))
        .chain((2..=n).step_by(2))
        .collect()
}

/// The suite's teacher of `n` motifs: [`suite_order`], couplings from 0.2 up.
fn suite_teacher(n: usize) -> Result<Network, Failure> {
    let alpha: Vec<f64> = (0..n).map(|j| 0.2 + 0.6 * j as f64 / n as f64).collect();
    teacher_of(&suite_order(n), alpha)
}

/// Another teacher, to drive a device before it is reset: the suite's cycle backwards, at
/// other durations.
fn other_teacher(n: usize) -> Result<Network, Failure> {
    let alpha: Vec<f64> = (0..n).map(|j| 0.7 - 0.4 * j as f64 / n as f64).collect();
    let mut order = suite_order(n);
    order[1..].reverse();
    teacher_of(&order, alpha)
}

fn teacher_of(order: &[i64], alpha: Vec<f64>) -> Result<Network, Failure> {
    Pathway::from_order(order)
        .and_then(|p| Network::new(p, Couplings::teacher(alpha)?, EPSILON))
        .map_err(|e| fail("setup", e.to_string()))
}

/// One model unit = 0.1 s: a period of a few seconds.
const SECONDS_PER_UNIT: f64 = 0.1;
/// The engine's samples per second in the suite's runs.
const RUN_RATE_HZ: f64 = 100.0;

/// Drive `device` by `teacher` for `samples` of the engine's clock, at the device's own rate.
fn drive_by(device: &mut dyn DynMotifs, teacher: &Network, samples: usize) -> Result<(), Failure> {
    drive_at(device, teacher, samples, SECONDS_PER_UNIT)
}

/// [`drive_by`] at `seconds_per_unit`.
fn drive_at(
    device: &mut dyn DynMotifs,
    teacher: &Network,
    samples: usize,
    seconds_per_unit: f64,
) -> Result<(), Failure> {
    let n = teacher.len();
    let source = TeacherSource::network(teacher.clone(), &initial_state(n, 0, EPSILON))
        .map_err(|e| fail("setup", e.to_string()))?;
    let run = quietly(|| {
        Run::new(source, Clock::rate(RUN_RATE_HZ, seconds_per_unit))
            .backend(Role::Teacher, device)
            .samples(samples)
            .run()
            .map(|_| ())
    });
    match run {
        Ok(r) => r.map_err(|e| fail("1 fits the run", e.to_string())),
        Err(why) => Err(fail(
            "2 extreme activity",
            format!("advance panicked: {why}"),
        )),
    }
}

/// Drive `device` by another teacher, then hold motif `k` on: the state a `reset` must undo,
/// whichever motif was last.
fn prime(device: &mut dyn DynMotifs, n: usize, k: usize) -> Result<(), Failure> {
    drive_by(device, &other_teacher(n)?, 1000)?;
    let mut x = vec![EPSILON; n];
    x[k] = 1.0;
    let dt = 1.0 / device.sample_rate_hz();
    quietly(|| (0..20).for_each(|_| device.advance(&x, dt)))
        .map_err(|why| fail("2 extreme activity", format!("advance panicked: {why}")))
}

/// Five periods of the suite's teacher through the engine, at the backend's own rate.
fn drive<M>(backend: &mut M, n: usize) -> Result<M::Behaviour, Failure>
where
    M: Motifs + 'static,
    M::Behaviour: Clone,
{
    drive_by(backend, &suite_teacher(n)?, 3000)?;
    Ok(backend.behaviour().clone())
}

thread_local! {
    /// Panics on this thread are expected (caught and reported): print nothing.
    static QUIET: Cell<bool> = const { Cell::new(false) };
}

/// Run `f`, catching a panic quietly: its message comes back, no backtrace is printed. The
/// panic hook is wrapped once (other threads' panics print as before).
fn quietly<R>(f: impl FnOnce() -> R) -> Result<R, String> {
    static HOOK: std::sync::Once = std::sync::Once::new();
    HOOK.call_once(|| {
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if !QUIET.with(Cell::get) {
                previous(info);
            }
        }));
    });
    let was = QUIET.with(|q| q.replace(true));
    let result = catch_unwind(AssertUnwindSafe(f));
    QUIET.with(|q| q.set(was));
    result.map_err(|payload| {
        payload
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| payload.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "a panic".into())
    })
}

/// What [`check_plugin`] checked, one line per rule passed (for a test's output).
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct PluginReport {
    /// The rules passed, in words.
    pub passed: Vec<String>,
}

impl std::fmt::Display for PluginReport {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        for line in &self.passed {
            writeln!(f, "ok  {line}")?;
        }
        Ok(())
    }
}

/// Files the engine writes into a run's folder: a backend's must be named otherwise.
const ENGINE_FILES: &[&str] = &[
    "summary.json",
    "report.html",
    "activity.csv",
    "activity.svg",
    "gamma.csv",
    "learner_activity.csv",
    "learning.svg",
    "graph.svg",
    "network.svg",
    "durations.svg",
    "durations.csv",
    "seen.svg",
    "learned.toml",
];

/// Keys of `summary.json` the engine fills.
const ENGINE_KEYS: &[&str] = &[
    "config",
    "network",
    "teacher",
    "learner",
    "rewiring",
    "timing",
    "recording",
    "files",
    "stopped",
];

/// Check `plugin` on `table`, the text of a config with a `[backend]` table of its kind for
/// `n` motifs (the rules 5–9 of the module docs; then rules 1–4 hold for its devices through
/// the same runs). `scratch` is a folder the suite may write into (it is emptied first).
///
/// ```no_run
/// # fn plugin() -> Box<dyn engine::plugin::Plugin> { unimplemented!() }
/// let table = "[backend]\nkind = \"led\"\n";
/// let report = engine::conformance::check_plugin(plugin().as_ref(), table, 4, "target/led-suite".as_ref()).unwrap();
/// print!("{report}");
/// ```
///
/// Its teacher's on-times are 1 to 2 s (0.1 s a model unit); [`check_plugin_at`] takes
/// another time scale, for motifs that need longer to be told apart (a robot's turns).
///
/// # Errors
/// The first rule broken.
pub fn check_plugin(
    plugin: &dyn Plugin,
    table: &str,
    n: usize,
    scratch: &Path,
) -> Result<PluginReport, Failure> {
    check_plugin_at(plugin, table, n, scratch, SECONDS_PER_UNIT)
}

/// [`check_plugin`] with the suite's teacher at `seconds_per_unit` (its on-times are about
/// 11 to 21 model units: 1.0 gives motifs of 11 to 21 s).
///
/// # Errors
/// The first rule broken.
pub fn check_plugin_at(
    plugin: &dyn Plugin,
    table: &str,
    n: usize,
    scratch: &Path,
    seconds_per_unit: f64,
) -> Result<PluginReport, Failure> {
    let mut report = PluginReport::default();
    let path = Path::new("conformance.toml");
    let configure = |text: &str| {
        let source = Source::new(path, text);
        quietly(|| {
            plugin.configure(&BackendTable {
                source,
                motifs: Some(n),
            })
        })
        .map_err(|why| fail("5 configures", format!("Plugin::configure panicked: {why}")))
    };
    let backend = configure(table)?
        .map_err(|e| fail("5 configures", format!("the table given is refused: {e}")))?;
    report.passed.push(format!(
        "5 the [backend] table of kind {:?} configures",
        plugin.kind()
    ));
    for (header, key) in [
        ("[backend]", "backend.no_such_key"),
        ("[[backend.motifs]]", "backend.motifs[0].no_such_key"),
    ] {
        let Some(text) = with_foreign_key(table, header) else {
            continue;
        };
        match configure(&text)? {
            Ok(_) => {
                return Err(fail(
                    "5 foreign keys",
                    format!(
                        "{key} = 1 was accepted: refuse keys not of the kind (BackendTable::allow_keys)"
                    ),
                ));
            }
            Err(e) if !e.to_string().contains(key) => {
                return Err(fail(
                    "5 foreign keys",
                    format!("{key} = 1 was refused without naming it: {e}"),
                ));
            }
            Err(_) => report
                .passed
                .push(format!("5 a foreign key is refused and named: {key}")),
        }
    }
    for learner in [false, true] {
        let mut stage = stage_checked(backend.as_ref(), &StageSetup { learner, seed: 7 }, n)
            .map_err(|why| fail("6 motif count", why))?;
        let (teacher, learner) = stage.devices();
        survives_extremes(teacher, n)?;
        if let Some(l) = learner {
            survives_extremes(l, n)?;
        }
    }
    report.passed.push(format!(
        "6 Backend::motif_count() and every device have the table's {n} motifs"
    ));
    let at = |root: &str, primed| {
        finished(
            backend.as_ref(),
            n,
            &scratch.join(root),
            primed,
            seconds_per_unit,
        )
    };
    let fresh = at("fresh", None)?;
    for k in 0..n {
        let reset = at("reset", Some(k))?;
        if let Some(file) = fresh
            .files
            .iter()
            .find(|f| fresh.bytes(f) != reset.bytes(f))
        {
            return Err(fail(
                "7 reset",
                format!(
                    "{file} differs between a fresh device and one driven by another teacher (ending with motif {} on), then reset(): reset() must restore every piece of state, also what behaviour() does not show",
                    k + 1
                ),
            ));
        }
    }
    report.passed.push(format!(
        "7 reset(): a reset device writes the same {} file(s) as a fresh one",
        fresh.files.len()
    ));
    check_outputs(&fresh)?;
    report.passed.push(format!(
        "8 finish writes {} under names of its own, pictures captioned, section {:?}",
        fresh.files.join(", "),
        fresh.section_key
    ));
    report
        .passed
        .push(recording_round_trip(plugin, backend.as_ref(), n, &fresh)?);
    Ok(report)
}

/// `table` with `no_such_key = 1` under the first `header`; `None` without that header.
fn with_foreign_key(table: &str, header: &str) -> Option<String> {
    let at = table.lines().position(|l| l.trim() == header)?;
    let mut lines: Vec<&str> = table.lines().collect();
    lines.insert(at + 1, "no_such_key = 1");
    Some(lines.join("\n") + "\n")
}

/// What a stage's `finish` wrote.
struct Finished {
    root: PathBuf,
    files: Vec<String>,
    section_key: Option<&'static str>,
    captions: Vec<(String, String)>,
    facts: RunFacts,
    teacher: Network,
}

impl Finished {
    fn bytes(&self, file: &str) -> Vec<u8> {
        std::fs::read(self.root.join(file)).unwrap_or_default()
    }
}

/// A teacher-only stage driven by the suite's teacher for eight periods (after another
/// teacher ending with motif `k` on and a reset, with `primed = Some(k)`), finished into
/// `root`.
fn finished(
    backend: &dyn Backend,
    n: usize,
    root: &Path,
    primed: Option<usize>,
    seconds_per_unit: f64,
) -> Result<Finished, Failure> {
    let _ = std::fs::remove_dir_all(root);
    let mut out = OutputDir::create(root).map_err(|e| fail("setup", e.to_string()))?;
    let teacher = suite_teacher(n)?;
    let measured = wlc::measure_durations(&teacher, &MeasureOptions::default())
        .map_err(|e| fail("setup", e.to_string()))?;
    let period_s = measured.period * seconds_per_unit;
    let periods = 8;
    let mut stage: Box<dyn Stage> = stage_checked(
        backend,
        &StageSetup {
            learner: false,
            seed: 7,
        },
        n,
    )
    .map_err(|why| fail("6 motif count", why))?;
    {
        let (device, _) = stage.devices();
        if let Some(k) = primed {
            prime(device, n, k)?;
            device.reset();
        }
        let samples = (periods as f64 * period_s * RUN_RATE_HZ).round() as usize;
        drive_at(device, &teacher, samples, seconds_per_unit)?;
    }
    let facts = RunFacts {
        period_s,
        periods,
        seed: 7,
        teacher_durations_s: measured
            .on_time
            .iter()
            .map(|t| t * seconds_per_unit)
            .collect(),
        first_motif: 0,
        learner_converged_at_s: None,
        remade_from: None,
    };
    let section = quietly(|| stage.finish(&facts, &mut out))
        .map_err(|why| fail("8 finish", format!("Stage::finish panicked: {why}")))?
        .map_err(|e| fail("8 finish", e.to_string()))?;
    Ok(Finished {
        root: root.to_path_buf(),
        files: out.written().to_vec(),
        section_key: section.as_ref().map(|s| s.key),
        captions: section.map(|s| s.captions).unwrap_or_default(),
        facts,
        teacher,
    })
}

/// Rule 8: the files and the section of `finish`.
fn check_outputs(f: &Finished) -> Result<(), Failure> {
    if let Some(file) = f.files.iter().find(|x| ENGINE_FILES.contains(&x.as_str())) {
        return Err(fail(
            "8 finish",
            format!("writes {file}, a file the engine writes: name it otherwise"),
        ));
    }
    if let Some(file) = f.files.iter().find(|x| f.bytes(x).is_empty()) {
        return Err(fail("8 finish", format!("writes {file} empty")));
    }
    if let Some(file) = f
        .files
        .iter()
        .find(|x| x.ends_with(".svg") && !f.captions.iter().any(|(c, _)| c == *x))
    {
        return Err(fail(
            "8 finish",
            format!("{file} has no caption for the report: give one with Section::caption"),
        ));
    }
    match f.section_key {
        Some(key) if ENGINE_KEYS.contains(&key) || key.is_empty() => Err(fail(
            "8 finish",
            format!(
                "its summary.json section is {key:?}, a key the engine fills: name it otherwise"
            ),
        )),
        _ => Ok(()),
    }
}

/// Rule 9: what render wrote, read back.
fn recording_round_trip(
    plugin: &dyn Plugin,
    backend: &dyn Backend,
    n: usize,
    f: &Finished,
) -> Result<String, Failure> {
    let Some(file) = backend.seen_behaviour() else {
        if plugin.reads_recordings() {
            return Err(fail(
                "9 recordings",
                "Plugin::reads_recordings() is true but Backend::seen_behaviour() names no file that a teacher-only run writes to read back",
            ));
        }
        return Ok("9 reads no recordings (Plugin::reads_recordings() is false)".into());
    };
    if !f.files.iter().any(|x| x == file) {
        return Err(fail(
            "9 recordings",
            format!("Backend::seen_behaviour() is {file}, which finish did not write"),
        ));
    }
    let path = f.root.join(file);
    let heard = quietly(|| backend.read_recording(&path))
        .map_err(|why| fail("9 recordings", format!("read_recording panicked: {why}")))?;
    let heard = match (heard, plugin.reads_recordings()) {
        (None, false) => {
            return Ok("9 reads no recordings (Plugin::reads_recordings() is false)".into());
        }
        (None, true) => {
            return Err(fail(
                "9 recordings",
                "Plugin::reads_recordings() is true but Backend::read_recording gives None",
            ));
        }
        (Some(_), false) => {
            return Err(fail(
                "9 recordings",
                "Backend::read_recording reads recordings but Plugin::reads_recordings() is false: configs cannot name a recording of this kind",
            ));
        }
        (Some(Err(why)), true) => {
            return Err(fail("9 recordings", format!("reading back {file}: {why}")));
        }
        (Some(Ok(h)), true) => h,
    };
    let want = f.teacher.pathway().order();
    if !same_cycle(&heard.order, &want) {
        return Err(fail(
            "9 recordings",
            format!(
                "{file} read back as the cycle {:?}; the teacher's is {want:?}",
                heard.order
            ),
        ));
    }
    let worst = heard
        .durations_s
        .iter()
        .zip(&f.facts.teacher_durations_s)
        .map(|(a, b)| ((a - b) / b).abs())
        .fold(0.0, f64::max);
    if heard.durations_s.len() != n || !(worst <= 0.05) {
        return Err(fail(
            "9 recordings",
            format!(
                "{file} read back with durations {:?} s; the teacher's are {:?} s (allowed 5 %)",
                heard.durations_s, f.facts.teacher_durations_s
            ),
        ));
    }
    Ok(format!(
        "9 {file} reads back as the teacher's cycle {want:?}, durations within {:.2} %",
        100.0 * worst
    ))
}

/// Whether two orders are one cycle, from any start.
fn same_cycle(a: &[usize], b: &[usize]) -> bool {
    a.len() == b.len() && (0..a.len()).any(|k| a.iter().cycle().skip(k).take(a.len()).eq(b.iter()))
}
