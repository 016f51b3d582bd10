//! Located errors and defaults of the generic sections.

use super::*;

fn err(text: &str) -> String {
    Config::parse(Path::new("c.toml"), text)
        .unwrap_err()
        .to_string()
}

#[test]
fn located_errors_name_key_value_and_range() {
    assert_eq!(
        err("[teacher]\norder = [1, 2, 2]\nalpha = [0.5, 0.5, 0.5]\n"),
        "c.toml:2:16: teacher.order: neuron 2 appears more than once (an order must be a permutation of 1..=3); the order lists every motif 1..=n exactly once"
    );
    assert!(
        err("[teacher]\norder = [1, 2, 3]\nalpha = [0.5, 0.5]\n")
            .starts_with("c.toml:3:9: teacher.alpha: has 2 entries")
    );
    assert!(
        err("[network]\nepsilon = -1.0\n[teacher]\norder = [1, 2, 3]\nalpha = [0.5, 0.5, 0.5]\n")
            .starts_with("c.toml:2:11: network.epsilon: -1 is out of range")
    );
    assert!(
        err("[teacher]\norder = [1, 2, 3]\nalpah = [0.5, 0.5, 0.5]\n")
            .contains("teacher.alpah: not a key of [teacher]")
    );
    assert!(err("[teacher]\norder = [1, 2, 3]\n").contains("give exactly one of alpha"));
    assert!(
        err("[teacher]\norder = [1, 2, 3]\nalpha = [0.5, 0.5, 0.5]\n[run]\nperiods = 0\n")
            .starts_with("c.toml:5:11: run.periods: 0 is out of range")
    );
    assert!(
        err("[teacher]\norder = [1, 2, 3]\nalpha = [0.5, 0.5, 0.5]\n[run]\nperiods = 2.5\n")
            .starts_with("c.toml:5:11:")
    );
}

#[test]
fn defaults_apply() {
    // Integers are accepted where seconds are expected.
    let cfg = Config::parse(
        Path::new("dir/pair.toml"),
        "[teacher]\norder = [1, 2, 3]\ndurations_s = [1, 2, 3]\n",
    )
    .unwrap();
    let TeacherInput::Given(teacher) = &cfg.teacher else {
        panic!("a given teacher")
    };
    assert_eq!(
        teacher.rhythm,
        TeacherRhythm::Durations(vec![1.0, 2.0, 3.0])
    );
    assert_eq!(cfg.name, "pair");
    assert_eq!(cfg.epsilon, DEFAULT_EPSILON);
    assert_eq!(cfg.run.periods, DEFAULT_PERIODS);
}

#[test]
fn the_integration_is_chosen_by_name() {
    let text = |v: &str| {
        format!(
            "[network]\nintegration = {v}\n[teacher]\norder = [1, 2, 3]\nalpha = [0.5, 0.5, 0.5]\n"
        )
    };
    let parse = |v: &str| {
        Config::parse(Path::new("c.toml"), &text(v))
            .unwrap()
            .integration
    };
    assert_eq!(parse("\"active-set\""), wlc::Integration::ActiveSet);
    assert_eq!(parse("\"auto\""), wlc::Integration::Auto);
    assert_eq!(parse("\"full\""), wlc::Integration::Full);
    assert_eq!(
        err(&text("\"fast\"")),
        "c.toml:2:15: network.integration: \"fast\" is not a way to integrate the teacher network: allowed \"auto\", \"full\", \"active-set\""
    );
    assert!(err(&text("3")).contains("network.integration"));
    // Not given: auto (the active set at n ≥ 16 and ε ≤ 1e-4, in full below).
    let none = "[teacher]\norder = [1, 2, 3]\nalpha = [0.5, 0.5, 0.5]\n";
    let plain = Config::parse(Path::new("c.toml"), none).unwrap();
    assert_eq!(plain.integration, wlc::Integration::Auto);
    let given = Config::parse(
        Path::new("c.toml"),
        &format!("[network]\nepsilon = 1e-4\n{none}"),
    );
    assert_eq!(given.unwrap().integration, wlc::Integration::Auto);
}
