//! # motifs-midi — the same learner copies a MIDI performance
//!
//! Each neuron of a WLC network plays one motif: a note or a chord (MIDI note numbers) at its
//! velocity on its instrument. [`Performer`] turns the activity into what is played, switching
//! where the winning neuron changes (paper eq. 24); [`smf`] writes it as a Standard MIDI File
//! and reads any type 0 or 1 file back; [`recognise`] turns a file into the motifs' segments,
//! from which the engine reads the cycle and the durations; [`roll`] draws piano rolls and
//! [`sound`] renders WAV through the sound backend's synthesiser.
//!
//! A config names it `[backend] kind = "midi"` (keys: [`config`]); a binary gets it with
//! `mimic::Registry::default().with(motifs_midi::MidiPlugin)` (the `mimic` binary has it with
//! its `midi` feature, on by default).
//!
//! ```
//! use engine::wlc::{Couplings, Motifs, Network, Pathway, initial_state};
//! let cfg = motifs_midi::MidiConfig::example(&[&[60], &[64, 67], &[72]]);
//! let net = Network::new(Pathway::from_order(&[1, 3, 2])?, Couplings::teacher(vec![0.2, 0.6, 0.8])?, 1e-4)?;
//! let mut performer = motifs_midi::Performer::new(3, 100.0);
//! engine::perform(net, &initial_state(3, 0, 1e-4), &mut performer, 30.0, 0.1)?;
//! let order: Vec<usize> = performer.behaviour().iter().take(4).map(|p| p.motif + 1).collect();
//! assert_eq!(order, [1, 3, 2, 1]);
//! let file = motifs_midi::smf::write(performer.behaviour(), &cfg)?;
//! assert_eq!(&file[..4], b"MThd");
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![warn(missing_docs)]

pub mod config;
pub mod device;
pub mod recognise;
pub mod roll;
pub mod smf;
pub mod sound;
pub mod stage;

pub use config::{MidiConfig, MidiMotif};
pub use device::{Performer, Played};
pub use stage::{MidiPlugin, MidiStage};

impl MidiConfig {
    /// The defaults of every key with one motif per note list (for examples and tests).
    ///
    /// ```
    /// let cfg = motifs_midi::MidiConfig::example(&[&[60], &[64, 67]]);
    /// assert_eq!(cfg.motifs[1].name, "E4+G4");
    /// ```
    pub fn example(notes: &[&[u8]]) -> Self {
        let mut text = String::from("[backend]\nkind = \"midi\"\n");
        for n in notes {
            let list: Vec<String> = n.iter().map(u8::to_string).collect();
            text.push_str(&format!(
                "[[backend.motifs]]\nnotes = [{}]\n",
                list.join(", ")
            ));
        }
        let table = engine::config::BackendTable {
            source: engine::config::Source::new("example.toml".as_ref(), &text),
            motifs: Some(notes.len()),
        };
        Self::parse(&table).expect("note lists of an example are valid")
    }
}
