//! # motifs-audio — the same learner copies sound patterns
//!
//! Each neuron of a WLC network plays one motif sound (a tone, a vowel-like formant sound, a
//! noise burst, a recorded clip); [`Synth`] renders the network's activity as audio, [`wav`]
//! writes and reads WAV files, and [`listen`] turns a recording back into an activity estimate
//! and a segmentation into motifs and durations.
//!
//! ```
//! use motifs_audio::{Gating, Sound, Synth, Waveform};
//! use wlc::{Couplings, Motifs, Network, Pathway, initial_state};
//! let sounds: Vec<Sound> = [262.0, 330.0, 392.0].iter().map(|&hz| Sound::tone(hz, Waveform::Sine, 22050.0)).collect();
//! let net = Network::new(Pathway::from_order(&[1, 3, 2]).unwrap(),
//!     Couplings::teacher(vec![0.2, 0.6, 0.8]).unwrap(), 1e-4).unwrap();
//! let mut synth = Synth::new(sounds, Gating::Argmax { crossfade_s: 0.01 }, 44100.0);
//! engine::perform(net, &initial_state(3, 0, 1e-4), &mut synth, 2.0, 0.05).unwrap();
//! assert_eq!(synth.behaviour().len(), 88200);
//! ```
#![warn(missing_docs)]
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod config;
#[cfg(feature = "decode")]
pub mod decode;
pub mod listen;
pub mod live;
pub mod stage;
pub mod synth;
pub mod templates;
pub mod wav;

pub use config::AudioConfig;
pub use stage::{AudioPlugin, AudioSummary, SynthStage};
pub use synth::{Gating, Sound, Synth, Waveform};

/// The README's example, compiled and run as a doctest so that it stays true.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeExample;
