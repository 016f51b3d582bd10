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
