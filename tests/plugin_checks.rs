//! What the engine checks of a plug-in before a run: `check` builds its devices as `run` does,
//! so a backend whose motif count disagrees with its devices is refused by both, located, and
//! nothing is written; and a recording is checked (a regular file) before a backend opens it.

use engine::config::{BackendTable, ConfigError};
use engine::plugin::{Backend, Plugin, RunFacts, Section, Stage, StageSetup};
use engine::wlc::{DynMotifs, WinnerLog};
use engine::{OutputDir, WriteError};

/// Which count is wrong.
#[derive(Debug, Clone, Copy)]
enum Wrong {
    /// The devices have one motif too many.
    Devices,
    /// `Backend::motif_count` says one too many.
    Backend,
}

#[derive(Debug)]
struct Miscounted(Wrong, usize);

struct MiscountPlugin(Wrong);

impl Plugin for MiscountPlugin {
    fn kind(&self) -> &'static str {
        "miscount"
    }
    fn configure(&self, t: &BackendTable<'_>) -> Result<Box<dyn Backend>, ConfigError> {
        t.allow_keys("backend", &["kind"], "a miscount key")?;
        Ok(Box::new(Miscounted(self.0, t.motifs.unwrap_or(3))))
    }
    fn reads_recordings(&self) -> bool {
        true
    }
}

impl Backend for Miscounted {
    fn motif_count(&self) -> usize {
        self.1 + usize::from(matches!(self.0, Wrong::Backend))
    }
    fn stage(&self, setup: &StageSetup) -> Box<dyn Stage> {
        let n = self.1 + usize::from(matches!(self.0, Wrong::Devices));
        Box::new(Logs(
            WinnerLog::new(n, 50.0),
            setup.learner.then(|| WinnerLog::new(n, 50.0)),
        ))
    }
    fn read_recording(
        &self,
        file: &std::path::Path,
    ) -> Option<Result<engine::plugin::Recognised, String>> {
        Some(Err(format!("{} was opened", file.display())))
    }
}

struct Logs(WinnerLog, Option<WinnerLog>);

impl Stage for Logs {
    fn devices(&mut self) -> (&mut dyn DynMotifs, Option<&mut dyn DynMotifs>) {
        (
            &mut self.0,
            self.1.as_mut().map(|l| l as &mut dyn DynMotifs),
        )
    }
    fn finish(
        self: Box<Self>,
        _: &RunFacts,
        _: &mut OutputDir,
    ) -> Result<Option<Section>, WriteError> {
        Ok(None)
    }
}

const CONFIG: &str = "[teacher]\norder = [1, 3, 2]\nalpha = [0.2, 0.6, 0.8]\n[learner]\nseed = 1\n[backend]\nkind = \"miscount\"\n";

fn config(wrong: Wrong, text: &str) -> mimic::config::Config {
    let registry = mimic::Registry::empty().with(MiscountPlugin(wrong));
    mimic::config::Config::parse_with(std::path::Path::new("pair.toml"), text, &registry).unwrap()
}

#[test]
fn check_builds_the_devices_and_refuses_a_count_they_disagree_with() {
    for (wrong, says) in [
        (
            Wrong::Devices,
            "kind \"miscount\": the teacher's device has 4 motifs (its motif_count()) but the run has 3",
        ),
        (
            Wrong::Backend,
            "kind \"miscount\": Backend::motif_count() is 4 but the run has 3 motifs",
        ),
    ] {
        let cfg = config(wrong, CONFIG);
        let err = mimic::session::staged(&cfg, true, 3)
            .err()
            .expect("refused");
        assert_eq!(
            err.to_string(),
            format!("pair.toml:7:8: backend.kind: {says}")
        );
        // `run` refuses it the same way, before anything is written.
        let out =
            std::env::temp_dir().join(format!("mimic-miscount-{}-{wrong:?}", std::process::id()));
        let Err(err) = mimic::session::run(&cfg, &out) else {
            panic!("accepted")
        };
        assert!(err.to_string().ends_with(says), "{err}");
        assert!(!out.exists(), "{} was written", out.display());
    }
}

#[test]
fn a_recording_is_checked_before_the_backend_opens_it() {
    let dir = std::env::temp_dir().join(format!("mimic-fifo-check-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let text = "[teacher]\nrecording = \"take.bin\"\n[backend]\nkind = \"miscount\"\n";
    let path = dir.join("pair.toml");
    let registry = mimic::Registry::empty().with(MiscountPlugin(Wrong::Devices));
    let cfg = mimic::config::Config::parse_with(&path, text, &registry).unwrap();
    // A folder where the file should be: refused by the engine, not opened by the backend.
    std::fs::create_dir_all(dir.join("take.bin")).unwrap();
    let Err(err) = cfg.prepare() else {
        panic!("accepted")
    };
    let err = err.to_string();
    assert!(err.contains("is a folder, not a file"), "{err}");
    std::fs::remove_dir_all(dir.join("take.bin")).unwrap();
    std::fs::write(dir.join("take.bin"), b"x").unwrap();
    let Err(err) = cfg.prepare() else {
        panic!("accepted")
    };
    let err = err.to_string();
    assert!(err.contains("was opened"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// A kind that says it reads no recordings, named for its author when a config gives it one.
#[test]
fn a_kind_that_reads_no_recordings_says_which_method_answered() {
    struct Mute;
    impl Plugin for Mute {
        fn kind(&self) -> &'static str {
            "mute"
        }
        fn configure(&self, t: &BackendTable<'_>) -> Result<Box<dyn Backend>, ConfigError> {
            MiscountPlugin(Wrong::Devices).configure(t)
        }
    }
    let registry = mimic::Registry::empty()
        .with(Mute)
        .with(MiscountPlugin(Wrong::Devices));
    let text = "[teacher]\nrecording = \"take.bin\"\n[backend]\nkind = \"mute\"\n";
    let Err(err) =
        mimic::config::Config::parse_with(std::path::Path::new("pair.toml"), text, &registry)
    else {
        panic!("accepted")
    };
    assert_eq!(
        err.to_string(),
        "pair.toml:2:13: backend: teacher.recording needs a [backend] whose kind can read recordings (miscount), with the motifs to look or listen for; kind \"mute\" reads none (its Plugin::reads_recordings() is false)"
    );
}
