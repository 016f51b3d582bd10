//! D(t) (paper eq. 26) on the paper's flower: invariances, what it separates, and noise.
//! `cargo test -p mimic-motifs-robot --test distance -- --nocapture` prints the figures.

use motifs_robot::curvature::{Smoother, distance_of_paths};
use motifs_robot::{MotifKind, PathSample, Platform, Robot, Selection, WheelCommand};
use nalgebra::{Isometry2, Point2, Vector2};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use wlc::{CalibrateOptions, Couplings, Motifs, Network, Pathway, calibrate, initial_state};

const FLOWER: [f64; 6] = [7.0, 7.1, 4.1, 4.1, 9.4, 11.0]; // paper sec. V
const PERIOD: f64 = 42.7;
const RATE: f64 = 10.0; // the camera

fn table() -> Vec<WheelCommand> {
    let p = Platform::default();
    let c = |k, r| WheelCommand::new(k, 0.1, r, &p).unwrap();
    vec![
        c(MotifKind::Straight, None),
        c(MotifKind::Straight, None),
        c(MotifKind::Left, Some(0.17)),
        c(MotifKind::Left, Some(0.17)),
        c(MotifKind::Right, Some(0.17)),
        c(MotifKind::Right, Some(0.17)),
    ]
}

/// The path of a network with this order and these durations, sampled at the camera rate.
fn path(order: &[i64], durations: &[f64], seconds: f64) -> Vec<PathSample> {
    let pathway = Pathway::from_order(order).unwrap();
    let c = calibrate(
        &pathway,
        durations,
        1e-4,
        None,
        &CalibrateOptions::default(),
    )
    .unwrap();
    let net = Network::new(pathway, Couplings::teacher(c.alpha).unwrap(), 1e-4).unwrap();
    let mut robot = Robot::new(Platform::default(), table(), Selection::Argmax, RATE);
    engine::perform(
        net,
        &initial_state(6, 0, 1e-4),
        &mut robot,
        seconds,
        c.time_scale_s,
    )
    .unwrap();
    robot.behaviour().clone()
}

fn points(p: &[PathSample]) -> Vec<(f64, f64)> {
    p.iter()
        .map(|s| (s.pose.x.value(), s.pose.y.value()))
        .collect()
}

fn final_d(a: &[(f64, f64)], b: &[(f64, f64)], half_window_s: f64) -> f64 {
    let sm = Smoother::cubic((half_window_s * RATE).round() as usize);
    distance_of_paths(a, b, 1.0 / RATE, PERIOD, &sm)
        .last()
        .unwrap()
        .1
}

fn noisy(p: &[(f64, f64)], sd: f64, seed: u64) -> Vec<(f64, f64)> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut n = || {
        let (u1, u2): (f64, f64) = (
            rng.random_range(f64::MIN_POSITIVE..1.0),
            rng.random_range(0.0..1.0),
        );
        sd * (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    };
    p.iter().map(|&(x, y)| (x + n(), y + n())).collect()
}

#[test]
fn distance_is_invariant_and_separates_orders_and_durations() {
    let order = [1, 3, 6, 4, 2, 5];
    let teacher = points(&path(&order, &FLOWER, 5.0 * PERIOD));
    // A rotated, translated copy that started 13.3 s earlier (a phase lag).
    let shift = (13.3 * RATE) as usize;
    let long = points(&path(&order, &FLOWER, 5.0 * PERIOD + 13.3));
    let iso = Isometry2::new(Vector2::new(2.0, -1.0), 1.0);
    let copy: Vec<(f64, f64)> = long[shift..shift + teacher.len()]
        .iter()
        .map(|&(x, y)| {
            let q = iso * Point2::new(x, y);
            (q.x, q.y)
        })
        .collect();
    let d_copy = final_d(&teacher, &copy, 0.3);
    let wrong = points(&path(&[1, 2, 3, 4, 5, 6], &FLOWER, 5.0 * PERIOD));
    let d_wrong = final_d(&teacher, &wrong, 0.3);
    let off: Vec<f64> = FLOWER
        .iter()
        .enumerate()
        .map(|(j, d)| d * if j % 2 == 0 { 1.1 } else { 0.9 })
        .collect();
    let d_off = final_d(&teacher, &points(&path(&order, &off, 5.0 * PERIOD)), 0.3);
    println!("D(rotated, translated, time-shifted copy) = {d_copy:.2e} 1/m");
    println!("D(wrong order 1→2→…→6) = {d_wrong:.3} 1/m");
    println!("D(right order, durations ±10 %) = {d_off:.3} 1/m");
    assert!(d_copy < 1e-9, "{d_copy}");
    assert!(d_wrong > 1.0 && d_off > 0.5 && d_off < d_wrong);
}

#[test]
fn camera_noise_needs_the_smoother() {
    let order = [1, 3, 6, 4, 2, 5];
    let teacher = points(&path(&order, &FLOWER, 5.0 * PERIOD));
    let wrong = points(&path(&[1, 2, 3, 4, 5, 6], &FLOWER, 5.0 * PERIOD));
    println!(
        "| half-window (s) | D(teacher, itself) 1 cm noise | D(teacher, wrong order) 1 cm noise | D clean, wrong order |"
    );
    let mut rows = Vec::new();
    for w in [0.2, 0.5, 1.0, 1.5, 2.0, 3.0] {
        let floor = final_d(&noisy(&teacher, 0.01, 1), &noisy(&teacher, 0.01, 2), w);
        let sep = final_d(&noisy(&teacher, 0.01, 1), &noisy(&wrong, 0.01, 3), w);
        let clean = final_d(&teacher, &wrong, w);
        println!("| {w} | {floor:.3} | {sep:.3} | {clean:.3} |");
        rows.push((w, floor, sep));
    }
    // Without smoothing (±2 samples) the noise floor swamps the difference between orders;
    // with a 1.5 s half-window the floor is well below it.
    let raw = rows[0];
    let smooth = rows[3];
    assert!(
        raw.1 > 0.5 * raw.2,
        "raw: floor {} vs separation {}",
        raw.1,
        raw.2
    );
    assert!(
        smooth.1 < 0.5 * smooth.2,
        "smoothed: floor {} vs separation {}",
        smooth.1,
        smooth.2
    );
}
