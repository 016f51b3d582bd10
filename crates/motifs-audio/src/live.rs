//! Listening live (`mimic live`, `teacher.live = "pcm"`): raw 16-bit audio as it arrives, each
//! hop of 10 ms the last 100 ms frame measured ([`FrameListener`]), the loudest motif above the
//! floor labelled, its runs tracked into the cycle heard ([`engine::live::CycleTracker`]).
//!
//! With `gating = "amplitude"` the sound's loudness follows x(t) and the learner watches the
//! estimate itself; with `"argmax"` the switches are abrupt and the learner watches the teacher
//! re-made from the cycle heard (as for a recording, [`crate::stage`]).

use crate::Gating;
use crate::config::AudioConfig;
use crate::listen::FrameListener;
use engine::live::{ClassRuns, CycleTracker, LiveSensor, SeenCycle};
use engine::plugin::Listening;
use std::collections::VecDeque;

/// A label needs the loudest motif this loud, relative to the loudest heard so far.
const FLOOR: f64 = 0.1;
/// A new note must hold this long to count (three hops).
const DWELL_S: f64 = 0.03;

/// The live listener of an audio backend.
///
/// ```
/// use engine::live::LiveSensor;
/// use motifs_audio::live::PcmSensor;
/// use motifs_audio::{Gating, Sound, Synth, Waveform};
/// use wlc::Motifs;
/// let sounds: Vec<Sound> = [330.0, 440.0, 550.0].iter().map(|&f| Sound::tone(f, Waveform::Sine, 8000.0)).collect();
/// let mut synth = Synth::new(sounds.clone(), Gating::Argmax { crossfade_s: 0.01 }, 16000.0);
/// for k in 0..4000 {
///     let on = [0, 2, 1][(k / 200) % 3]; // 0.2 s per note: 1 → 3 → 2
///     let mut x = [0.0; 3];
///     x[on] = 1.0;
///     synth.advance(&x, 1.0 / 1000.0);
/// }
/// let mut sensor = PcmSensor::new(&sounds, Gating::Argmax { crossfade_s: 0.01 }, 16000.0).unwrap();
/// for (k, block) in synth.behaviour().chunks(160).enumerate() {
///     sensor.pcm(k as f64 * 0.01, block);
/// }
/// let seen = sensor.cycle().unwrap();
/// assert_eq!(seen.order, vec![1, 3, 2]);
/// assert!(seen.durations_s.iter().all(|d| (d - 0.2).abs() < 0.015), "{:?}", seen.durations_s);
/// ```
pub struct PcmSensor {
    listener: FrameListener,
    ring: VecDeque<f32>,
    frame: Vec<f32>,
    since_hop: usize,
    x: Vec<f64>,
    loudest: f64,
    runs: ClassRuns,
    tracker: CycleTracker,
    listening: Listening,
    rate: f64,
}

impl PcmSensor {
    /// A listener for `sounds` played with `gating`, the stream at `rate` Hz.
    ///
    /// # Errors
    /// A motif without partials (noise, clip): not recognisable by pitch.
    pub fn new(
        sounds: &[crate::Sound],
        gating: Gating,
        rate: f64,
    ) -> Result<Self, crate::listen::ListenError> {
        let listener = FrameListener::new(sounds, rate)?;
        let n = sounds.len();
        Ok(Self {
            ring: VecDeque::with_capacity(listener.len()),
            frame: vec![0.0; listener.len()],
            since_hop: 0,
            x: vec![0.0; n],
            loudest: 0.0,
            runs: ClassRuns::new(DWELL_S),
            tracker: CycleTracker::new((0..n).map(|m| vec![m]).collect()),
            listening: match gating {
                Gating::Amplitude => Listening::Activity,
                Gating::Argmax { .. } => Listening::Segmentation,
            },
            listener,
            rate,
        })
    }

    /// The sensor of an audio backend's config.
    ///
    /// # Errors
    /// As [`PcmSensor::new`], in words.
    pub fn of_config(cfg: &AudioConfig, rate: f64) -> Result<Self, String> {
        Self::new(&cfg.sounds, cfg.gating, rate).map_err(|e| e.to_string())
    }
}

impl LiveSensor for PcmSensor {
    fn framing(&self) -> engine::live::Framing {
        engine::live::Framing::Pcm { rate_hz: self.rate }
    }

    fn pcm(&mut self, t_s: f64, samples: &[f32]) {
        let len = self.listener.len();
        for (k, &s) in samples.iter().enumerate() {
            if self.ring.len() == len {
                self.ring.pop_front();
            }
            self.ring.push_back(s);
            self.since_hop += 1;
            if self.ring.len() < len || self.since_hop < self.listener.hop() {
                continue;
            }
            self.since_hop = 0;
            for (o, &v) in self.frame.iter_mut().zip(&self.ring) {
                *o = v;
            }
            self.listener.estimate(&self.frame, &mut self.x);
            // The frame's centre.
            let t = t_s + (k + 1) as f64 / self.rate - 0.5 * len as f64 / self.rate;
            let (best, &top) = self
                .x
                .iter()
                .enumerate()
                .max_by(|a, b| a.1.total_cmp(b.1))
                .unwrap_or((0, &0.0));
            self.loudest = self.loudest.max(top);
            let label = (top > FLOOR * self.loudest && top > 1e-4).then_some(best);
            if let Some(run) = self.runs.push(t, label) {
                self.tracker.push(run);
            }
        }
    }

    fn frame(&self) -> Option<&[f64]> {
        (self.listening == Listening::Activity && self.loudest > 0.0).then_some(&self.x)
    }

    fn cycle(&self) -> Option<&SeenCycle> {
        self.tracker.seen()
    }

    fn listening(&self) -> Listening {
        self.listening
    }

    fn reads(&self) -> String {
        format!("raw 16-bit little-endian mono audio at {} Hz", self.rate)
    }
}
