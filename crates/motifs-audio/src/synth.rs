//! Motif sounds and the synthesiser that plays them as the network's activity dictates.
//!
//! Every pitched sound is additive: a bank of partials, each a phase rotator (a complex number
//! multiplied by `e^{iω/fs}` per sample, renormalised every block), so a sample costs a few
//! multiplications per partial instead of a `sin` call, and only audible motifs are computed.

/// Relative amplitude below which a partial is left out (−50 dB).
pub const PARTIAL_FLOOR: f64 = 3.16e-3;

/// Waveform of a tone, as band-limited partials (no aliasing up to the Nyquist frequency).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Waveform {
    /// One partial.
    Sine,
    /// Odd partials at 1/k.
    Square,
    /// All partials at 1/k.
    Saw,
    /// Odd partials at 1/k², alternating sign.
    Triangle,
}

/// What one motif sounds like.
#[derive(Debug, Clone, PartialEq)]
pub enum Sound {
    /// A pitched tone: fundamental `hz`, partial amplitudes (fundamental first).
    Tone {
        /// Fundamental frequency, Hz.
        hz: f64,
        /// Amplitudes of partials 1, 2, 3, …
        partials: Vec<f64>,
    },
    /// A vowel-like sound: harmonics of `f0_hz` shaped by formant resonances (centre Hz,
    /// bandwidth Hz), as a voice's spectrum is.
    Vowel {
        /// Pitch, Hz.
        f0_hz: f64,
        /// Formants (centre, bandwidth), Hz.
        formants: Vec<(f64, f64)>,
    },
    /// A noise burst or percussive hit: white noise with an exponential decay of time constant
    /// `decay_s` from each onset (0: steady noise).
    Noise {
        /// Decay time constant, s (0 for steady).
        decay_s: f64,
    },
    /// A recorded clip (mono samples at `sample_rate`), looped or stretched over the motif.
    Clip {
        /// The samples.
        samples: Vec<f32>,
        /// Their sample rate, Hz.
        sample_rate: f64,
        /// Loop it (true) or play it once, stretched in time to `stretch_s` seconds.
        looped: bool,
        /// Duration to stretch to when not looped, s.
        stretch_s: f64,
    },
}

impl Sound {
    /// A tone of a given waveform, band-limited to partials below `nyquist_hz`.
    ///
    /// ```
    /// use motifs_audio::{Sound, Waveform};
    /// let Sound::Tone { partials, .. } = Sound::tone(440.0, Waveform::Square, 22050.0) else { unreachable!() };
    /// assert_eq!(partials[1], 0.0); // no even partials
    /// assert!((partials[2] - 1.0 / 3.0).abs() < 1e-12);
    /// ```
    pub fn tone(hz: f64, waveform: Waveform, nyquist_hz: f64) -> Sound {
        let count = ((nyquist_hz / hz).floor() as usize).clamp(1, 32);
        let partials = (1..=count)
            .map(|k| {
                let k_f = k as f64;
                match waveform {
                    Waveform::Sine => f64::from(k == 1),
                    Waveform::Square => {
                        if k % 2 == 1 {
                            1.0 / k_f
                        } else {
                            0.0
                        }
                    }
                    Waveform::Saw => 1.0 / k_f,
                    Waveform::Triangle => {
                        if k % 2 == 1 {
                            let sign = if (k / 2) % 2 == 0 { 1.0 } else { -1.0 };
                            sign / (k_f * k_f)
                        } else {
                            0.0
                        }
                    }
                }
            })
            .collect();
        Sound::Tone { hz, partials }
    }

    /// The partials (frequency Hz, amplitude) as the synthesiser plays them: recognition in
    /// [`crate::listen`] looks for exactly these.
    pub fn partials_for_listening(&self, nyquist_hz: f64) -> Vec<(f64, f64)> {
        self.partials(nyquist_hz)
    }

    /// The partials (frequency Hz, amplitude) of a pitched sound, amplitudes summing to 1.
    fn partials(&self, nyquist_hz: f64) -> Vec<(f64, f64)> {
        let raw: Vec<(f64, f64)> = match self {
            Sound::Tone { hz, partials } => partials
                .iter()
                .enumerate()
                .map(|(k, &a)| (hz * (k + 1) as f64, a))
                .filter(|&(f, a)| f < nyquist_hz && a != 0.0)
                .collect(),
            Sound::Vowel { f0_hz, formants } => (1..=64)
                .map(|k| f0_hz * k as f64)
                .take_while(|&f| f < nyquist_hz.min(5000.0))
                .map(|f| {
                    let env: f64 = formants
                        .iter()
                        .map(|&(c, b)| 1.0 / (1.0 + ((f - c) / (0.5 * b)).powi(2)))
                        .sum();
                    (f, env)
                })
                .collect(),
            _ => Vec::new(),
        };
        let total: f64 = raw.iter().map(|p| p.1.abs()).sum::<f64>().max(1e-12);
        // Partials 50 dB below the whole are inaudible beside it and cost as much as the loudest.
        raw.into_iter()
            .map(|(f, a)| (f, a / total))
            .filter(|&(_, a)| a.abs() >= PARTIAL_FLOOR)
            .collect()
    }
}

/// How activity becomes loudness.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Gating {
    /// Only the most active motif sounds (paper eq. 24), switching with a smoothstep crossfade
    /// of this many seconds, so switches do not click.
    Argmax {
        /// Crossfade length, s.
        crossfade_s: f64,
    },
    /// Every motif sounds with amplitude x_j(t) (interpolated per sample): the recording then
    /// carries the activity itself.
    Amplitude,
}

/// A partial as a rotating phasor.
#[derive(Debug, Clone)]
struct Rotor {
    re: f64,
    im: f64,
    step_re: f64,
    step_im: f64,
    amp: f64,
}

#[derive(Debug, Clone)]
struct Voice {
    rotors: Vec<Rotor>,
    gain: f64,
    ramp: f64,
    since_onset: f64,
    clip_pos: f64,
}

/// The noise generator's state at the start (and after `reset`).
const NOISE_SEED: u64 = 0x853C_49E6_748F_EA9B;

/// Uniform noise in [-1, 1) (xorshift64): reproducible, no dependency.
fn white(state: &mut u64) -> f64 {
    *state ^= *state << 13;
    *state ^= *state >> 7;
    *state ^= *state << 17;
    (*state >> 11) as f64 / (1u64 << 52) as f64 - 1.0
}

/// The synthesiser: renders the motifs' sounds under the activity, at `sample_rate` Hz.
#[derive(Debug, Clone)]
pub struct Synth {
    sounds: Vec<Sound>,
    voices: Vec<Voice>,
    fresh_voices: Vec<Voice>,
    gating: Gating,
    sample_rate: f64,
    last_x: Option<Vec<f64>>,
    winner: Option<usize>,
    noise: u64,
    samples: Vec<f32>,
    since_norm: usize,
    clock: f64,
    control_rate_hz: f64,
}

/// How often a [`Synth`] reads the activity unless told otherwise, Hz.
pub const DEFAULT_CONTROL_RATE_HZ: f64 = 1000.0;

impl Synth {
    /// One sound per motif, rendered at `sample_rate` Hz.
    pub fn new(sounds: Vec<Sound>, gating: Gating, sample_rate: f64) -> Self {
        let nyquist = 0.5 * sample_rate;
        let voices: Vec<Voice> = sounds
            .iter()
            .map(|s| Voice {
                rotors: s
                    .partials(nyquist)
                    .into_iter()
                    .map(|(f, amp)| {
                        let w = std::f64::consts::TAU * f / sample_rate;
                        Rotor {
                            re: 1.0,
                            im: 0.0,
                            step_re: w.cos(),
                            step_im: w.sin(),
                            amp,
                        }
                    })
                    .collect(),
                gain: 0.0,
                ramp: 0.0,
                since_onset: 0.0,
                clip_pos: 0.0,
            })
            .collect();
        Self {
            sounds,
            fresh_voices: voices.clone(),
            voices,
            gating,
            sample_rate,
            last_x: None,
            winner: None,
            noise: NOISE_SEED,
            samples: Vec::new(),
            since_norm: 0,
            clock: 0.0,
            control_rate_hz: DEFAULT_CONTROL_RATE_HZ,
        }
    }

    /// Read the activity `hz` times a second instead of [`DEFAULT_CONTROL_RATE_HZ`]: switches
    /// land on this grid (before the crossfade).
    pub fn with_control_rate(mut self, hz: f64) -> Self {
        self.control_rate_hz = hz;
        self
    }

    /// The sample rate, Hz.
    pub fn sample_rate(&self) -> f64 {
        self.sample_rate
    }

    /// Render `count` samples with per-motif target gains moving from `from` to `to`.
    fn render(&mut self, count: usize, from: &[f64], to: &[f64]) {
        let dt = 1.0 / self.sample_rate;
        let fade = match self.gating {
            Gating::Argmax { crossfade_s } => (dt / crossfade_s.max(dt)).min(1.0),
            Gating::Amplitude => 1.0,
        };
        let out_rate = self.sample_rate;
        // Only voices that sound (or fade) in this block are computed sample by sample.
        let active: Vec<usize> = (0..self.voices.len())
            .filter(|&j| match self.gating {
                Gating::Amplitude => from[j] != 0.0 || to[j] != 0.0,
                Gating::Argmax { .. } => to[j] > 0.0 || self.voices[j].ramp > 0.0,
            })
            .collect();
        for v in &mut self.voices {
            v.since_onset += dt * count as f64;
        }
        for s in 0..count {
            let frac = (s + 1) as f64 / count as f64;
            let mut out = 0.0;
            for &j in &active {
                let (sound, v) = (&self.sounds[j], &mut self.voices[j]);
                let target = from[j] + (to[j] - from[j]) * frac;
                v.gain = match self.gating {
                    Gating::Amplitude => target,
                    Gating::Argmax { .. } => {
                        // A smoothstep crossfade: the gain's slope vanishes at both ends, so a
                        // fading tone never adds a step on top of its own steepest one.
                        v.ramp += (target - v.ramp).clamp(-fade, fade);
                        v.ramp * v.ramp * (3.0 - 2.0 * v.ramp)
                    }
                };
                if v.gain.abs() < 1e-9 {
                    continue;
                }
                let value = match sound {
                    Sound::Tone { .. } | Sound::Vowel { .. } => {
                        let mut acc = 0.0;
                        for r in v.rotors.iter_mut() {
                            let re = r.re * r.step_re - r.im * r.step_im;
                            r.im = r.re * r.step_im + r.im * r.step_re;
                            r.re = re;
                            acc += r.amp * r.im;
                        }
                        acc
                    }
                    Sound::Noise { decay_s } => {
                        let env = if *decay_s > 0.0 {
                            (-(v.since_onset - dt * (count - 1 - s) as f64) / decay_s).exp()
                        } else {
                            1.0
                        };
                        0.5 * env * white(&mut self.noise)
                    }
                    Sound::Clip {
                        samples,
                        sample_rate,
                        looped,
                        stretch_s,
                    } => {
                        let len = samples.len().max(1) as f64;
                        let speed = if *looped {
                            sample_rate / out_rate
                        } else {
                            len / (stretch_s * out_rate).max(1.0)
                        };
                        let pos = if *looped {
                            v.clip_pos % len
                        } else {
                            v.clip_pos.min(len - 1.0)
                        };
                        v.clip_pos += speed;
                        let i = pos.floor() as usize;
                        let f = pos - i as f64;
                        let a = samples.get(i).copied().unwrap_or(0.0) as f64;
                        let b = samples
                            .get((i + 1) % samples.len().max(1))
                            .copied()
                            .unwrap_or(0.0) as f64;
                        a + (b - a) * f
                    }
                };
                out += v.gain * value;
            }
            self.samples.push((0.8 * out).clamp(-1.0, 1.0) as f32);
        }
        self.since_norm += count;
        if self.since_norm > 4096 {
            // Keep every rotor on the unit circle despite rounding.
            for v in &mut self.voices {
                for r in &mut v.rotors {
                    let norm = (r.re * r.re + r.im * r.im).sqrt();
                    r.re /= norm;
                    r.im /= norm;
                }
            }
            self.since_norm = 0;
        }
    }
}

impl wlc::Motifs for Synth {
    type Behaviour = Vec<f32>;

    fn motif_count(&self) -> usize {
        self.sounds.len()
    }

    fn advance(&mut self, x: &[f64], dt: f64) {
        let n = self.sounds.len();
        let target: Vec<f64> = match self.gating {
            Gating::Amplitude => x.iter().map(|v| v.clamp(0.0, 1.0)).collect(),
            Gating::Argmax { .. } => {
                let w = wlc::argmax(x);
                if self.winner != Some(w) {
                    self.winner = Some(w);
                    self.voices[w].since_onset = 0.0;
                    self.voices[w].clip_pos = 0.0;
                }
                (0..n).map(|j| f64::from(j == w)).collect()
            }
        };
        let from = self.last_x.clone().unwrap_or_else(|| target.clone());
        let from = match self.gating {
            Gating::Amplitude => from,
            Gating::Argmax { .. } => target.clone(),
        };
        // A running clock, so that 1 ms steps at 44.1 kHz give 44 or 45 samples, never drift.
        self.clock += dt;
        let due = (self.clock * self.sample_rate).round() as usize;
        let count = due.saturating_sub(self.samples.len());
        self.render(count, &from, &target);
        self.last_x = Some(target);
    }

    fn behaviour(&self) -> &Vec<f32> {
        &self.samples
    }

    /// The control rate (default 1000 Hz): the gains are interpolated (amplitude) or
    /// crossfaded (argmax) between reads.
    fn sample_rate_hz(&self) -> f64 {
        self.control_rate_hz
    }

    /// Silence, every oscillator back to phase 0, the noise generator to its first draw.
    fn reset(&mut self) {
        self.samples.clear();
        self.clock = 0.0;
        self.last_x = None;
        self.winner = None;
        self.voices.clone_from(&self.fresh_voices);
        self.noise = NOISE_SEED;
        self.since_norm = 0;
    }
}
