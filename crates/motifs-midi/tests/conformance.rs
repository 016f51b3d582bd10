//! The MIDI backend passes the conformance suite at both levels.

const TABLE: &str = r#"[backend]
kind = "midi"
wav = false
[[backend.motifs]]
notes = [60]
[[backend.motifs]]
notes = [64, 67]
velocity = 80
[[backend.motifs]]
notes = [62, 65, 69]
program = 11
[[backend.motifs]]
notes = [72]
"#;

#[test]
fn the_performer_conforms() {
    engine::conformance::check(|_| motifs_midi::Performer::new(4, 100.0), 4).unwrap();
}

#[test]
fn the_plugin_conforms() {
    let scratch = std::env::temp_dir().join(format!("mimic-midi-suite-{}", std::process::id()));
    let report =
        engine::conformance::check_plugin(&motifs_midi::MidiPlugin, TABLE, 4, &scratch).unwrap();
    print!("{report}");
    assert!(
        report
            .passed
            .iter()
            .any(|l| l.starts_with("9 teacher.mid reads back")),
        "{report}"
    );
    let _ = std::fs::remove_dir_all(&scratch);
}
