//! The plug-in level of the conformance suite catches plug-ins that break its rules: each
//! break below is one a plug-in author could make, and the same plug-in without it passes.

use engine::config::{BackendTable, ConfigError};
use engine::conformance::check_plugin;
use engine::plugin::{Backend, Plugin, Recognised, RunFacts, Section, Segment, Stage, StageSetup};
use engine::wlc::{DynMotifs, Motifs, argmax};
use engine::{OutputDir, WriteError};
use std::path::Path;

/// What to break.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct Breaks {
    /// `reset` keeps the last winner (state behaviour() does not show).
    hidden_state: bool,
    /// `Backend::motif_count` one too many.
    count_off_by_one: bool,
    /// Foreign keys accepted.
    any_key: bool,
    /// `read_recording` implemented, `Plugin::reads_recordings` left false.
    silent_reader: bool,
    /// The picture written without a caption.
    uncaptioned: bool,
    /// `advance` panics on a tie.
    panics_on_ties: bool,
    /// The recording read back in table order instead of the order played.
    table_order: bool,
}

/// A switch log: the winner at each change, written as `switches.csv`.
#[derive(Debug, Clone)]
struct Switches {
    n: usize,
    breaks: Breaks,
    t: f64,
    last: Option<usize>,
    log: Vec<(f64, usize)>,
}

impl Motifs for Switches {
    type Behaviour = Vec<(f64, usize)>;
    fn motif_count(&self) -> usize {
        self.n
    }
    fn advance(&mut self, x: &[f64], dt: f64) {
        let w = argmax(x);
        if self.breaks.panics_on_ties && x.iter().filter(|&&v| v == x[w]).count() > 1 {
            panic!("a tie");
        }
        if self.last != Some(w) {
            self.log.push((self.t, w));
        }
        self.last = Some(w);
        self.t += dt;
    }
    fn behaviour(&self) -> &Self::Behaviour {
        &self.log
    }
    fn reset(&mut self) {
        self.log.clear();
        self.t = 0.0;
        if !self.breaks.hidden_state {
            self.last = None;
        }
    }
}

#[derive(Debug, Clone)]
struct Cfg {
    n: usize,
    breaks: Breaks,
}

struct SwitchPlugin(Breaks);

impl Plugin for SwitchPlugin {
    fn kind(&self) -> &'static str {
        "switches"
    }
    fn configure(&self, t: &BackendTable<'_>) -> Result<Box<dyn Backend>, ConfigError> {
        if !self.0.any_key {
            t.allow_keys("backend", &["kind"], "a switches key")?;
        }
        Ok(Box::new(Cfg {
            n: t.motifs.unwrap_or(0),
            breaks: self.0,
        }))
    }
    fn reads_recordings(&self) -> bool {
        !self.0.silent_reader
    }
}

impl Backend for Cfg {
    fn motif_count(&self) -> usize {
        self.n + usize::from(self.breaks.count_off_by_one)
    }
    fn stage(&self, setup: &StageSetup) -> Box<dyn Stage> {
        let make = || Switches {
            n: self.n,
            breaks: self.breaks,
            t: 0.0,
            last: None,
            log: Vec::new(),
        };
        Box::new(SwitchStage(make(), setup.learner.then(make)))
    }
    fn read_recording(&self, file: &Path) -> Option<Result<Recognised, String>> {
        let text = std::fs::read_to_string(file).ok()?;
        let rows: Vec<(f64, usize)> = text
            .lines()
            .filter_map(|l| l.split_once(','))
            .filter_map(|(t, m)| Some((t.parse().ok()?, m.parse().ok()?)))
            .collect();
        let mut segments: Vec<Segment> = rows
            .windows(2)
            .map(|w| Segment {
                motif: w[0].1,
                start_s: w[0].0,
                end_s: w[1].0,
            })
            .collect();
        if self.breaks.table_order {
            for (k, s) in segments.iter_mut().enumerate() {
                s.motif = k % self.n;
            }
        }
        Some(Recognised::of_segments(file, segments, self.n))
    }
    fn seen_behaviour(&self) -> Option<&'static str> {
        Some("switches.csv")
    }
}

struct SwitchStage(Switches, Option<Switches>);

impl Stage for SwitchStage {
    fn devices(&mut self) -> (&mut dyn DynMotifs, Option<&mut dyn DynMotifs>) {
        (
            &mut self.0,
            self.1.as_mut().map(|l| l as &mut dyn DynMotifs),
        )
    }
    fn finish(
        self: Box<Self>,
        _facts: &RunFacts,
        out: &mut OutputDir,
    ) -> Result<Option<Section>, WriteError> {
        let csv: String = self
            .0
            .log
            .iter()
            .map(|(t, m)| format!("{t},{m}\n"))
            .collect();
        out.write("switches.csv", csv.as_bytes())?;
        out.write(
            "switches.svg",
            b"<svg xmlns=\"http://www.w3.org/2000/svg\"/>",
        )?;
        let section = Section::new("switches", serde_json::json!({"count": self.0.log.len()}));
        Ok(Some(if self.0.breaks.uncaptioned {
            section
        } else {
            section.caption("switches.svg", "Each switch.")
        }))
    }
}

const TABLE: &str = "[backend]\nkind = \"switches\"\n";

fn broken_rule(breaks: Breaks) -> String {
    let dir = std::env::temp_dir()
        .join(format!("engine-suite-{}-{breaks:?}", std::process::id()).replace(' ', ""));
    let result = check_plugin(&SwitchPlugin(breaks), TABLE, 4, &dir);
    let _ = std::fs::remove_dir_all(&dir);
    match result {
        Ok(report) => format!("passed\n{report}"),
        Err(e) => format!("{}: {}", e.rule, e.detail),
    }
}

#[test]
fn an_unbroken_plugin_passes_every_rule() {
    let report = broken_rule(Breaks::default());
    assert!(report.starts_with("passed"), "{report}");
    assert!(
        report.contains("9 switches.csv reads back as the teacher's cycle [1, 3, 2, 4]"),
        "{report}"
    );
}

#[test]
fn each_break_is_caught_by_its_rule() {
    let cases = [
        (
            Breaks {
                hidden_state: true,
                ..Breaks::default()
            },
            "7 reset",
        ),
        (
            Breaks {
                count_off_by_one: true,
                ..Breaks::default()
            },
            "6 motif count",
        ),
        (
            Breaks {
                any_key: true,
                ..Breaks::default()
            },
            "5 foreign keys",
        ),
        (
            Breaks {
                silent_reader: true,
                ..Breaks::default()
            },
            "9 recordings",
        ),
        (
            Breaks {
                uncaptioned: true,
                ..Breaks::default()
            },
            "8 finish",
        ),
        (
            Breaks {
                panics_on_ties: true,
                ..Breaks::default()
            },
            "2 extreme activity",
        ),
        (
            Breaks {
                table_order: true,
                ..Breaks::default()
            },
            "9 recordings",
        ),
    ];
    for (breaks, rule) in cases {
        let got = broken_rule(breaks);
        assert!(
            got.starts_with(rule),
            "{breaks:?}: expected rule {rule}, got {got}"
        );
    }
}
