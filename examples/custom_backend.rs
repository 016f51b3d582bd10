//! A new motif backend in one file, plugged into the whole `mimic` command line: a strip of
//! LEDs printed as text, one LED per motif, lit while its neuron is the most active. Configs
//! name it `[backend] kind = "led"` with keys of its own; `mimic run` then writes the summary,
//! the report, the pictures and the strip's own `strip.txt`.
//!
//! `cargo run --release --example custom_backend -- run configs/custom-led.toml --out out/led`

use mimic::engine::config::{BackendTable, ConfigError};
use mimic::engine::plugin::{Backend, Plugin, RunFacts, Section, Stage, StageSetup};
use mimic::engine::{OutputDir, WriteError};
use mimic::wlc::{DynMotifs, Motifs, argmax};
use serde::Deserialize;
use toml::Spanned;

/// The device: which LED is lit at each tick.
#[derive(Debug, Clone, PartialEq)]
struct LedStrip {
    cfg: LedConfig,
    frames: Vec<String>,
}

impl Motifs for LedStrip {
    /// The behaviour is the list of frames, e.g. "..#..".
    type Behaviour = Vec<String>;

    fn motif_count(&self) -> usize {
        self.cfg.leds
    }

    /// One frame per tick: light the motif of the most active neuron (paper eq. 24).
    fn advance(&mut self, x: &[f64], _dt: f64) {
        let on = argmax(x);
        let (lit, dark) = (self.cfg.on, self.cfg.off);
        let frame = (0..self.cfg.leds)
            .map(|j| if j == on { lit } else { dark })
            .collect();
        self.frames.push(frame);
    }

    fn behaviour(&self) -> &Vec<String> {
        &self.frames
    }

    fn sample_rate_hz(&self) -> f64 {
        self.cfg.rate_hz
    }

    fn reset(&mut self) {
        self.frames.clear();
    }
}

/// The validated `[backend]` table: `on`, `off` (one character each), `rate_hz`.
#[derive(Debug, Clone, PartialEq)]
struct LedConfig {
    leds: usize,
    on: char,
    off: char,
    rate_hz: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(dead_code)]
struct RawLed {
    kind: String,
    on: Option<Spanned<String>>,
    off: Option<Spanned<String>>,
    rate_hz: Option<Spanned<f64>>,
}

/// The plug-in: `[backend] kind = "led"`.
struct LedPlugin;

impl Plugin for LedPlugin {
    fn kind(&self) -> &'static str {
        "led"
    }

    fn configure(&self, table: &BackendTable<'_>) -> Result<Box<dyn Backend>, ConfigError> {
        table.allow_keys("backend", &["kind", "on", "off", "rate_hz"], "an LED key")?;
        let raw = table.deserialize::<RawLed>()?;
        let src = table.source;
        let glyph = |key: &str, v: &Option<Spanned<String>>, default: char| match v {
            None => Ok(default),
            Some(s) => match s.get_ref().chars().collect::<Vec<_>>()[..] {
                [c] => Ok(c),
                _ => src.error(
                    s.span(),
                    key,
                    format!("{:?}: allowed one character", s.get_ref()),
                ),
            },
        };
        let b = raw.get_ref();
        Ok(Box::new(LedConfig {
            leds: table.motifs.unwrap_or(0),
            on: glyph("backend.on", &b.on, '#')?,
            off: glyph("backend.off", &b.off, '.')?,
            rate_hz: src.scalar(
                "backend.rate_hz",
                &b.rate_hz,
                10.0,
                |v| v > 0.0 && v <= 1000.0,
                "0 < rate ≤ 1000 Hz",
            )?,
        }))
    }
}

impl Backend for LedConfig {
    fn motif_count(&self) -> usize {
        self.leds
    }

    fn stage(&self, setup: &StageSetup) -> Box<dyn Stage> {
        let strip = || LedStrip {
            cfg: self.clone(),
            frames: Vec::new(),
        };
        Box::new(LedStage {
            teacher: strip(),
            learner: setup.learner.then(strip),
        })
    }
}

/// The teacher's strip and the learner's.
struct LedStage {
    teacher: LedStrip,
    learner: Option<LedStrip>,
}

impl Stage for LedStage {
    fn devices(&mut self) -> (&mut dyn DynMotifs, Option<&mut dyn DynMotifs>) {
        (
            &mut self.teacher,
            self.learner.as_mut().map(|l| l as &mut dyn DynMotifs),
        )
    }

    /// `strip.txt`: one line per tick, the teacher's strip beside the learner's; the summary
    /// says how often they agree over the last teacher period, at the learner's best lag.
    fn finish(
        self: Box<Self>,
        facts: &RunFacts,
        out: &mut OutputDir,
    ) -> Result<Option<Section>, WriteError> {
        let rate = self.teacher.cfg.rate_hz;
        let empty = Vec::new();
        let learner = self.learner.as_ref().map_or(&empty, |l| &l.frames);
        let mut text = String::from("t_s\tteacher\tlearner\n");
        for (k, frame) in self.teacher.frames.iter().enumerate() {
            let other = learner.get(k).map_or("", String::as_str);
            text.push_str(&format!("{:.2}\t{frame}\t{other}\n", k as f64 / rate));
        }
        out.write("strip.txt", text.as_bytes())?;
        // Over the last period, at the lag where the learner's strip best follows the teacher's.
        let (teacher, window) = (
            &self.teacher.frames,
            (facts.period_s * rate).round() as usize,
        );
        let m = teacher.len().min(learner.len());
        // Without a learner (or a run shorter than two periods) there is nothing to compare.
        let lags = if m >= 2 * window { window } else { 0 };
        let agree = (0..lags.min(m) + usize::from(lags > 0))
            .map(|lag| {
                (m - window..m)
                    .filter(|&k| teacher[k - lag] == learner[k])
                    .count() as f64
                    / window.max(1) as f64
            })
            .fold(0.0, f64::max);
        Ok(Some(
            Section::new(
                "led",
                serde_json::json!({
                    "frames": self.teacher.frames.len(),
                    "rate_hz": rate,
                    "agreement_last_period": agree,
                }),
            )
            .row("LED strips agree (last period)", format!("{agree:.3}")),
        ))
    }
}

fn main() -> std::process::ExitCode {
    mimic::cli::main_with(mimic::Registry::default().with(LedPlugin))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The LED strip passes the same conformance suite as the robot and the sound backends.
    #[test]
    fn led_strip_conforms() {
        let cfg = LedConfig {
            leds: 5,
            on: '#',
            off: '.',
            rate_hz: 10.0,
        };
        mimic::engine::conformance::check(
            |_| LedStrip {
                cfg: cfg.clone(),
                frames: Vec::new(),
            },
            5,
        )
        .unwrap();
    }

    /// And the plug-in passes it too: its keys, motif counts, reset, files and section.
    #[test]
    fn led_plugin_conforms() {
        let table = "[backend]\nkind = \"led\"\non = \"*\"\n";
        let scratch = std::env::temp_dir().join(format!("mimic-led-suite-{}", std::process::id()));
        let report =
            mimic::engine::conformance::check_plugin(&LedPlugin, table, 5, &scratch).unwrap();
        print!("{report}");
        let _ = std::fs::remove_dir_all(&scratch);
    }
}
