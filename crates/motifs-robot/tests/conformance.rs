//! The robot passes the backend conformance suite, with wheel noise on (its generator must be
//! restored by `reset`) and with both selections.

use motifs_robot::{MotifKind, Platform, Robot, Selection, WheelCommand};

fn table(p: &Platform) -> Vec<WheelCommand> {
    vec![
        WheelCommand::new(MotifKind::Straight, 0.1, None, p).unwrap(),
        WheelCommand::new(MotifKind::Left, 0.1, Some(0.17), p).unwrap(),
        WheelCommand::new(MotifKind::Right, -0.1, Some(0.3), p).unwrap(),
        WheelCommand::new(MotifKind::Spin, 1.0, None, p).unwrap(),
    ]
}

#[test]
fn robot_conforms_with_argmax_and_wheel_noise() {
    let p = Platform::default();
    engine::conformance::check(
        |seed| Robot::new(p, table(&p), Selection::Argmax, 50.0).with_wheel_noise(0.01, seed),
        4,
    )
    .unwrap();
}

#[test]
fn robot_conforms_with_blend() {
    let p = Platform::default();
    engine::conformance::check(
        |seed| Robot::new(p, table(&p), Selection::Blend, 20.0).with_wheel_noise(0.02, seed),
        4,
    )
    .unwrap();
}

/// The plug-in itself: its table, motif counts, reset through its files, its outputs, and
/// its path read back as the teacher's cycle (motifs of 11 to 21 s, as the paper's robots'
/// take seconds: a turn must turn enough to be seen).
#[test]
fn robot_plugin_conforms() {
    let table = r#"[backend]
kind = "robot"
arena_m = [12.0, 10.0]
start = [6.0, 5.0, 0.0]
control_rate_hz = 50
camera_rate_hz = 10
wheel_noise_mps = 0.002
[[backend.motifs]]
kind = "straight"
speed_mps = 0.1
[[backend.motifs]]
kind = "left"
speed_mps = 0.1
radius_m = 0.17
[[backend.motifs]]
kind = "right"
speed_mps = 0.1
radius_m = 0.3
[[backend.motifs]]
kind = "left"
speed_mps = 0.1
radius_m = 0.6
"#;
    let scratch = std::env::temp_dir().join(format!("mimic-robot-suite-{}", std::process::id()));
    let report =
        engine::conformance::check_plugin_at(&motifs_robot::RobotPlugin, table, 4, &scratch, 1.0)
            .unwrap();
    print!("{report}");
    let _ = std::fs::remove_dir_all(&scratch);
}
