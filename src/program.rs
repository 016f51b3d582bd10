//! Who the command line says it is — its name, about text and version in `--help`,
//! `--version`, completions and the manual page — so that a third-party binary built with
//! [`crate::cli::main_as`] speaks as itself, not as mimic.

use clap::CommandFactory;

/// The program's name, one-line description and version.
///
/// ```
/// let led = mimic::program::Program { name: "ledmimic", about: "mimic with an LED strip", version: "2.0.0" };
/// let help = led.command().render_help().to_string();
/// assert!(help.contains("mimic with an LED strip") && help.contains("ledmimic"));
/// assert_eq!(led.command().get_version(), Some("2.0.0"));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Program {
    /// The command's name (`mimic`).
    pub name: &'static str,
    /// What it does, in one line.
    pub about: &'static str,
    /// Its version.
    pub version: &'static str,
}

impl Default for Program {
    fn default() -> Self {
        Self {
            name: "mimic",
            about: "Learn a sequence of behaviours by watching another machine.",
            version: env!("CARGO_PKG_VERSION"),
        }
    }
}

impl Program {
    /// The clap command of [`crate::cli::Cli`] under this name, about text and version.
    pub fn command(&self) -> clap::Command {
        crate::cli::Cli::command()
            .name(self.name)
            .bin_name(self.name)
            .display_name(self.name)
            .about(self.about)
            .version(self.version)
    }

    /// Completions of the command line for `shell`.
    ///
    /// ```
    /// let bash = mimic::program::Program::default().completions(clap_complete::Shell::Bash);
    /// assert!(bash.contains("_mimic()") && bash.contains("sweep"));
    /// ```
    pub fn completions(&self, shell: clap_complete::Shell) -> String {
        let mut out = Vec::new();
        clap_complete::generate(shell, &mut self.command(), self.name, &mut out);
        String::from_utf8_lossy(&out).into_owned()
    }

    /// The manual page (section 1, roff).
    ///
    /// ```
    /// let page = mimic::program::Program::default().manpage();
    /// assert!(page.starts_with(".ie") || page.contains(".TH mimic 1"), "{page}");
    /// ```
    pub fn manpage(&self) -> String {
        let mut out = Vec::new();
        // Writing into a Vec cannot fail.
        let _ = clap_mangen::Man::new(self.command()).render(&mut out);
        String::from_utf8_lossy(&out).into_owned()
    }
}
