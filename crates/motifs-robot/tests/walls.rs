//! The arena's walls: a robot stops at them as a bumper would, slides along them, and the
//! config places both robots inside.

use engine::config::{BackendTable, Source};
use motifs_robot::{MotifKind, Platform, Robot, RobotConfig, Selection, Walls, WheelCommand};
use wlc::Motifs;

const WALLS: Walls = Walls {
    width: 4.0,
    height: 3.0,
    body_radius: 0.25,
};

#[test]
fn a_robot_driving_at_a_wall_slides_along_it() {
    let p = Platform::default();
    let ahead = vec![WheelCommand::new(MotifKind::Straight, 0.2, None, &p).unwrap()];
    // Heading 45°: the wall at x = 3.75 stops the x motion, y goes on until the top wall.
    let mut robot = Robot::new(p, ahead, Selection::Argmax, 10.0)
        .with_start(motifs_robot::Pose {
            x: motifs_robot::units::Meters(3.0),
            y: motifs_robot::units::Meters(1.0),
            heading: motifs_robot::units::Radians(std::f64::consts::FRAC_PI_4),
        })
        .with_walls(WALLS);
    let mut xs = Vec::new();
    for _ in 0..200 {
        robot.advance(&[1.0], 0.1);
        let pose = robot.behaviour().last().unwrap().pose;
        xs.push((pose.x.value(), pose.y.value()));
    }
    assert!(
        xs.iter()
            .all(|&(x, y)| (0.25..=3.75).contains(&x) && (0.25..=2.75).contains(&y))
    );
    let (x, y) = *xs.last().unwrap();
    assert_eq!((x, y), (3.75, 2.75), "pushed into the corner");
    // Sliding: y still grew after x reached the wall.
    let at_wall = xs.iter().position(|p| p.0 == 3.75).unwrap();
    assert!(xs[at_wall + 3].1 > xs[at_wall].1);
    assert_eq!(robot.wall_contacts(), 1, "one contact, however long");
    robot.reset();
    assert_eq!(robot.wall_contacts(), 0);
}

#[test]
fn turning_away_from_a_wall_frees_the_robot() {
    let p = Platform::default();
    let table = vec![
        WheelCommand::new(MotifKind::Straight, 0.2, None, &p).unwrap(),
        WheelCommand::new(MotifKind::Spin, 1.0, None, &p).unwrap(),
    ];
    let mut robot = Robot::new(p, table, Selection::Argmax, 10.0)
        .with_start(motifs_robot::Pose {
            x: motifs_robot::units::Meters(2.0),
            y: motifs_robot::units::Meters(1.5),
            heading: motifs_robot::units::Radians(std::f64::consts::PI),
        })
        .with_walls(WALLS);
    let go = |r: &mut Robot, x: &[f64], n: usize| (0..n).for_each(|_| r.advance(x, 0.1));
    go(&mut robot, &[1.0, 0.0], 100); // 2 m towards the wall 1.75 m away
    assert_eq!(robot.behaviour().last().unwrap().pose.x.value(), 0.25);
    go(&mut robot, &[0.0, 1.0], 31); // about half a turn on the spot (3.1 rad at 1 rad/s)
    go(&mut robot, &[1.0, 0.0], 40); // and 0.8 m away from the wall
    let end = robot.behaviour().last().unwrap().pose;
    assert!((end.x.value() - 1.05).abs() < 1e-3, "{end:?}");
    assert_eq!(robot.wall_contacts(), 1);
}

fn parse(text: &str) -> Result<RobotConfig, String> {
    let t = BackendTable {
        source: Source::new("r.toml".as_ref(), text),
        motifs: Some(1),
    };
    RobotConfig::parse(&t).map_err(|e| e.to_string())
}

const MOTIF: &str = "[[backend.motifs]]\nkind = \"straight\"\nspeed_mps = 0.1\n";

#[test]
fn walls_default_on_with_an_arena_and_the_learner_starts_opposite() {
    let cfg = parse(&format!(
        "[backend]\nkind = \"robot\"\narena_m = [6.0, 4.0]\nstart = [1.0, 1.0, 0.5]\n{MOTIF}"
    ))
    .unwrap();
    assert_eq!(cfg.walls.unwrap().body_radius, 0.25);
    assert_eq!(cfg.learner_start[..2], [5.0, 3.0]);
    assert!((cfg.learner_start[2] - (0.5 + std::f64::consts::PI)).abs() < 1e-15);
    let free = parse(&format!("[backend]\nkind = \"robot\"\n{MOTIF}")).unwrap();
    assert!(free.walls.is_none(), "no arena given: no walls");
    assert!(
        parse(&format!(
            "[backend]\nkind = \"robot\"\narena_m = [6.0, 4.0]\nwalls = false\n{MOTIF}"
        ))
        .unwrap()
        .walls
        .is_none()
    );
}

#[test]
fn starts_outside_the_walls_or_not_finite_are_refused() {
    let e = parse(&format!(
        "[backend]\nkind = \"robot\"\narena_m = [6.0, 4.0]\nlearner_start = [5.9, 1.0, 0.0]\n{MOTIF}"
    ))
    .unwrap_err();
    assert!(
        e.starts_with("r.toml:4:17: backend.learner_start: (5.9, 1) is outside the walls"),
        "{e}"
    );
    let e = parse(&format!(
        "[backend]\nkind = \"robot\"\nstart = [nan, 1.0, 0.0]\n{MOTIF}"
    ))
    .unwrap_err();
    assert!(
        e.contains("backend.start: [NaN, 1.0, 0.0]: allowed finite numbers"),
        "{e}"
    );
}

#[test]
fn the_smoothing_half_window_follows_the_camera_unless_configured() {
    let derived = parse(&format!(
        "[backend]\nkind = \"robot\"\ncamera_noise_m = 0.01\ncamera_rate_hz = 10\n{MOTIF}"
    ))
    .unwrap();
    assert!((derived.smoothing_s - 2.0).abs() < 1e-12 && derived.smoothing_derived);
    let set = parse(&format!(
        "[backend]\nkind = \"robot\"\nsmoothing_s = 1.5\n{MOTIF}"
    ))
    .unwrap();
    assert_eq!((set.smoothing_s, set.smoothing_derived), (1.5, false));
}
