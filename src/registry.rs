//! The plug-ins a `mimic` binary knows: `[backend] kind = …` looked up here.

use engine::plugin::Plugin;
use std::sync::Arc;

/// The backend kinds a binary can run. [`Registry::default`] has the robot and the sound
/// backends (and `kind = "none"`, always there); a third party adds its own in its own binary:
///
/// ```
/// use mimic::Registry;
/// # use engine::plugin::{Backend, Plugin};
/// # struct Led;
/// # impl Plugin for Led {
/// #     fn kind(&self) -> &'static str { "led" }
/// #     fn configure(&self, _: &engine::config::BackendTable<'_>) -> Result<Box<dyn Backend>, engine::config::ConfigError> { unimplemented!() }
/// # }
/// let registry = Registry::default().with(Led);
/// assert_eq!(registry.kinds(), ["robot", "audio", "midi", "led"]);
/// // fn main() -> std::process::ExitCode { mimic::cli::main_with(registry) }
/// ```
#[derive(Clone)]
pub struct Registry {
    plugins: Vec<Arc<dyn Plugin>>,
}

impl std::fmt::Debug for Registry {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_list().entries(self.kinds()).finish()
    }
}

impl Default for Registry {
    /// The backends this binary was built with (features `robot`, `audio`, `midi`, all on
    /// by default).
    fn default() -> Self {
        let registry = Self::empty();
        #[cfg(feature = "robot")]
        let registry = registry.with(motifs_robot::RobotPlugin);
        #[cfg(feature = "audio")]
        let registry = registry.with(motifs_audio::AudioPlugin);
        #[cfg(feature = "midi")]
        let registry = registry.with(motifs_midi::MidiPlugin);
        registry
    }
}

impl Registry {
    /// No plug-ins: only `kind = "none"`.
    pub fn empty() -> Self {
        Self {
            plugins: Vec::new(),
        }
    }

    /// Add `plugin`; it replaces one of the same kind.
    pub fn with(mut self, plugin: impl Plugin + 'static) -> Self {
        self.plugins.retain(|p| p.kind() != plugin.kind());
        self.plugins.push(Arc::new(plugin));
        self
    }

    /// The plug-in of `kind`.
    pub fn get(&self, kind: &str) -> Option<&dyn Plugin> {
        self.plugins
            .iter()
            .find(|p| p.kind() == kind)
            .map(|p| p.as_ref())
    }

    /// The kinds, in the order added.
    pub fn kinds(&self) -> Vec<&'static str> {
        self.plugins.iter().map(|p| p.kind()).collect()
    }

    /// Whether `kind`'s backends can read a recording back (see [`Plugin::reads_recordings`]).
    pub fn reads_recordings(&self, kind: &str) -> bool {
        self.get(kind).is_some_and(|p| p.reads_recordings())
    }

    /// The kinds whose backends read recordings.
    pub fn recording_readers(&self) -> Vec<&'static str> {
        self.plugins
            .iter()
            .filter(|p| p.reads_recordings())
            .map(|p| p.kind())
            .collect()
    }
}
