//! The plug-in: `[backend] kind = "midi"`, its stage and its files.

use crate::config::MidiConfig;
use crate::device::{Performer, Played};
use engine::plugin::{Backend, Plugin, Recognised, RunFacts, Section, Stage, StageSetup};
use engine::wlc::{DynMotifs, Motifs};
use engine::{OutputDir, WriteError};
use std::path::Path;

/// The MIDI backend kind.
///
/// ```
/// use engine::plugin::Plugin;
/// assert_eq!(motifs_midi::MidiPlugin.kind(), "midi");
/// assert!(motifs_midi::MidiPlugin.reads_recordings());
/// ```
#[derive(Debug, Clone, Copy, Default)]
pub struct MidiPlugin;

impl Plugin for MidiPlugin {
    fn kind(&self) -> &'static str {
        "midi"
    }

    fn configure(
        &self,
        table: &engine::config::BackendTable<'_>,
    ) -> engine::config::Result<Box<dyn Backend>> {
        Ok(Box::new(MidiConfig::parse(table)?))
    }

    fn reads_recordings(&self) -> bool {
        true
    }
}

impl Backend for MidiConfig {
    fn motif_count(&self) -> usize {
        self.motifs.len()
    }

    fn stage(&self, setup: &StageSetup) -> Box<dyn Stage> {
        let make = || Performer::new(self.motifs.len(), self.control_rate_hz);
        Box::new(MidiStage {
            cfg: self.clone(),
            teacher: make(),
            learner: setup.learner.then(make),
        })
    }

    fn read_recording(&self, file: &Path) -> Option<Result<Recognised, String>> {
        Some(crate::recognise::recognise(file, self))
    }

    fn seen_behaviour(&self) -> Option<&'static str> {
        Some("teacher.mid")
    }
}

/// The performers of a run.
#[derive(Debug, Clone)]
pub struct MidiStage {
    cfg: MidiConfig,
    /// The teacher's.
    pub teacher: Performer,
    /// The learner's.
    pub learner: Option<Performer>,
}

const ROLL_CAPTION: &str = "Teacher (A) and learner (B) as piano rolls: each motif's note or chord (pitch against time) in its colour, and the motifs in time as a stripe underneath; the dashed line is where the learner judged itself converged. The same notes are in `teacher.mid` and `learner.mid`.";

impl Stage for MidiStage {
    fn devices(&mut self) -> (&mut dyn DynMotifs, Option<&mut dyn DynMotifs>) {
        (
            &mut self.teacher,
            self.learner.as_mut().map(|l| l as &mut dyn DynMotifs),
        )
    }

    /// `teacher.mid`, `learner.mid`, `roll.svg`, and (with `wav`) `teacher.wav`,
    /// `learner.wav`; the section `midi`: notes played and how closely the learner's last
    /// period of motifs follows the teacher's.
    fn finish(
        self: Box<Self>,
        facts: &RunFacts,
        out: &mut OutputDir,
    ) -> Result<Option<Section>, WriteError> {
        let cfg = &self.cfg;
        let performers = std::iter::once(("teacher", &self.teacher))
            .chain(self.learner.iter().map(|l| ("learner", l)));
        for (who, p) in performers {
            let played = p.behaviour();
            let file = format!("{who}.mid");
            let bytes = crate::smf::write(played, cfg)
                .map_err(|e| WriteError::other(out.root().join(&file), e))?;
            out.write(&file, &bytes)?;
            if cfg.wav {
                let file = format!("{who}.wav");
                let bytes = crate::sound::wav(played, cfg)
                    .map_err(|e| WriteError::other(out.root().join(&file), e))?;
                out.write(&file, &bytes)?;
            }
        }
        let learner = self.learner.as_ref().map(|l| l.behaviour().as_slice());
        let roll = crate::roll::roll_svg(
            self.teacher.behaviour(),
            learner,
            cfg,
            facts.learner_converged_at_s,
            facts.remade_from.as_deref(),
        );
        out.write("roll.svg", roll.as_bytes())?;
        let agreement = learner.map(|l| agreement(self.teacher.behaviour(), l, facts.period_s));
        let value = engine::serde_json::json!({
            "teacher_motifs_played": self.teacher.behaviour().len(),
            "learner_motifs_played": learner.map(<[Played]>::len),
            "agreement_last_period": agreement,
            "tempo_bpm": cfg.tempo_bpm,
            "ticks_per_beat": cfg.ticks_per_beat,
        });
        let row = agreement.map_or("— (no learner)".into(), |a| format!("{a:.3}"));
        Ok(Some(
            Section::new("midi", value)
                .row("motifs agree over the last period", row)
                .caption("roll.svg", ROLL_CAPTION),
        ))
    }
}

/// The share of the last teacher period in which the learner plays the teacher's motif, at
/// the lag (within one period) where it agrees best: the learner may run at another phase.
pub fn agreement(teacher: &[Played], learner: &[Played], period_s: f64) -> f64 {
    let end = teacher
        .last()
        .map_or(0.0, |p| p.end_s)
        .min(learner.last().map_or(0.0, |p| p.end_s));
    let at = crate::device::motif_at;
    let step = period_s / 400.0;
    let (from, lags) = (end - period_s, (period_s / step) as usize);
    if from < period_s || step <= 0.0 {
        return 0.0;
    }
    (0..lags)
        .map(|l| {
            let lag = l as f64 * step;
            (0..400)
                .filter(|&k| {
                    let t = from + k as f64 * step;
                    at(learner, t).is_some() && at(learner, t) == at(teacher, t - lag)
                })
                .count() as f64
                / 400.0
        })
        .fold(0.0, f64::max)
}
