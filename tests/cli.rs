//! End-to-end tests of the `mimic` binary: shipped configs, JSON verbs, bad input, exit codes.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn mimic(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_mimic"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("the mimic binary runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("mimic-test-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// `mimic check` on each config text: exit status 2 and the expected message.
fn assert_rejected(dir: &Path, cases: &[(String, &str)]) {
    for (text, want) in cases {
        std::fs::write(dir.join("bad.toml"), text).unwrap();
        let o = Command::new(env!("CARGO_BIN_EXE_mimic"))
            .args(["check", "bad.toml"])
            .current_dir(dir)
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(2), "{text}: {}", stderr(&o));
        assert!(
            stderr(&o).contains(want),
            "{text}\nwant {want}\ngot {}",
            stderr(&o)
        );
    }
}

/// `mimic run CONFIG --out <temp> EXTRA…`, asserting success; returns the output folder.
fn run_ok(config: &str, name: &str, extra: &[&str]) -> PathBuf {
    let out = temp_dir(name);
    let mut args = vec!["run", config, "--out", out.to_str().unwrap()];
    args.extend_from_slice(extra);
    let o = mimic(&args);
    assert!(o.status.success(), "{config}: {}", stderr(&o));
    assert_pictures_read_well(&out);
    out
}

/// Every picture of a run laid out cleanly (`engine::layout::check`), and a report without
/// Rust debug text that cites the paper and captions each picture.
fn assert_pictures_read_well(out: &Path) {
    let report = std::fs::read_to_string(out.join("report.html")).unwrap();
    for (path, problems) in engine::layout::check_folder(out).unwrap() {
        assert!(
            problems.is_empty(),
            "{}:\n{}",
            path.display(),
            problems.join("\n")
        );
        let name = path.file_name().unwrap().to_str().unwrap();
        assert!(
            report.contains(&format!("<b><code>{name}</code></b>")),
            "{name} not in the report"
        );
    }
    for debug in ["Some(", "None", "Ok(", "Err(", "[1.0,"] {
        assert!(!report.contains(debug), "report.html shows {debug:?}");
    }
    assert!(report.contains("doi:10.1103/PhysRevE.97.052308"));
}

fn summary(dir: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap()
}

#[test]
fn fig2_run_writes_summary_csv_and_svg() {
    let out = run_ok("configs/fig2-six-neurons.toml", "fig2", &["--quiet"]);
    let s = summary(&out);
    assert_eq!(s["teacher"]["order"], serde_json::json!([1, 2, 3, 4, 5, 6]));
    let d: Vec<f64> = serde_json::from_value(s["teacher"]["durations_s"].clone()).unwrap();
    let period = s["teacher"]["period_s"].as_f64().unwrap();
    assert!((d.iter().sum::<f64>() - period).abs() < 1e-9 * period);
    // Durations grow with α: α = (0.6, 0.5, 0.7, 0.1, 0.8, 0.3) ranks T4 < T6 < T2 < T1 < T3 < T5.
    assert!(d[3] < d[5] && d[5] < d[1] && d[1] < d[0] && d[0] < d[2] && d[2] < d[4]);
    let x = s["network"]["x_range"].as_array().unwrap();
    assert!(x[0].as_f64().unwrap() > 0.0 && x[1].as_f64().unwrap() <= 1.0 + 1e-4);
    let csv = std::fs::read_to_string(out.join("activity.csv")).unwrap();
    assert!(csv.starts_with("t,x1,x2,x3,x4,x5,x6\n"));
    let svg = std::fs::read_to_string(out.join("activity.svg")).unwrap();
    // Two panels (the run, its last period), one curve per neuron in each.
    assert!(svg.starts_with("<svg") && svg.matches("<path").count() == 12);
}

#[test]
fn paper_three_neuron_pair_learns_and_reports_timing() {
    let out = run_ok("configs/paper-3-neurons.toml", "p3", &["--quiet"]);
    let s = summary(&out);
    assert_eq!(s["learner"]["order"], serde_json::json!([1, 3, 2]));
    assert_eq!(s["rewiring"]["converged"], true);
    let t = &s["timing"];
    // Paper sec. IV.A: κ = 0.0134, all γ_j in (0, 1) at ≈ 1.5 T.
    assert!((t["kappa"].as_f64().unwrap() - 0.0134).abs() < 5e-4);
    let unit = t["periods_to_gamma_in_unit_interval"].as_f64().unwrap();
    assert!((1.3..1.8).contains(&unit), "{unit}");
    assert!(t["max_gamma_error"].as_f64().unwrap() < 1e-3);
    assert!(t["periods_to_1e-3"].as_f64().is_some());
    for f in [
        "gamma.csv",
        "learner_activity.csv",
        "learning.svg",
        "graph.svg",
    ] {
        assert!(out.join(f).exists(), "{f}");
    }
}

#[test]
fn paper_thirteen_neuron_pair_takes_five_iterations() {
    let out = run_ok(
        "configs/paper-13-neurons.toml",
        "p13",
        &["--quiet", "--periods", "7"],
    );
    let s = summary(&out);
    assert_eq!(s["rewiring"]["iterations"], 5);
    assert_eq!(s["rewiring"]["edges_found"][0], serde_json::json!([[7, 8]]));
    assert_eq!(
        s["rewiring"]["edges_found"][1],
        serde_json::json!([[3, 5], [10, 12]])
    );
}

/// `[network] integration = "active-set"` on the paper's 13-neuron pair: the same edges found
/// in every iteration as the full integrator, and the summary says which integration ran.
#[test]
fn the_active_set_teacher_teaches_the_same_edges() {
    let dir = temp_dir("p13-active");
    let text = std::fs::read_to_string("configs/paper-13-neurons.toml")
        .unwrap()
        .replace(
            "epsilon = 1e-4",
            "epsilon = 1e-4\nintegration = \"active-set\"",
        );
    let config = dir.join("p13-active.toml");
    std::fs::write(&config, text).unwrap();
    let runs: Vec<serde_json::Value> = [config.to_str().unwrap(), "configs/paper-13-neurons.toml"]
        .iter()
        .enumerate()
        .map(|(k, c)| {
            summary(&run_ok(
                c,
                &format!("p13-both-{k}"),
                &["--quiet", "--periods", "7"],
            ))
        })
        .collect();
    assert_eq!(runs[0]["network"]["integration"], "active-set");
    assert_eq!(runs[1]["network"]["integration"], "full");
    assert_eq!(runs[0]["rewiring"]["iterations"], 5);
    assert_eq!(
        runs[0]["rewiring"]["edges_found"],
        runs[1]["rewiring"]["edges_found"]
    );
    assert_eq!(runs[0]["learner"]["order"], runs[1]["learner"]["order"]);
}

#[test]
fn same_config_gives_byte_identical_outputs() {
    let (a, b) = (temp_dir("same-a"), temp_dir("same-b"));
    for d in [&a, &b] {
        let o = mimic(&[
            "run",
            "configs/paper-3-neurons.toml",
            "--out",
            d.to_str().unwrap(),
            "--quiet",
            "--periods",
            "3",
        ]);
        assert!(
            o.status.code() == Some(0) || o.status.code() == Some(1),
            "{}",
            stderr(&o)
        );
    }
    for f in ["summary.json", "activity.csv", "gamma.csv", "learning.svg"] {
        assert_eq!(
            std::fs::read(a.join(f)).unwrap(),
            std::fs::read(b.join(f)).unwrap(),
            "{f} differs"
        );
    }
}

#[test]
fn durations_and_calibrate_round_trip_the_paper_robot_durations() {
    let o = mimic(&[
        "calibrate",
        "--order",
        "1,3,6,4,2,5",
        "--durations",
        "7.0,7.1,4.1,4.1,9.4,11.0",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let c: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let alpha: Vec<String> = c["alpha"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.to_string())
        .collect();
    let scale = c["time_scale_s"].to_string();
    let o = mimic(&[
        "durations",
        "--order",
        "1,3,6,4,2,5",
        "--alpha",
        &alpha.join(","),
        "--time-scale",
        &scale,
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let d: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let got: Vec<f64> = serde_json::from_value(d["durations"].clone()).unwrap();
    for (g, want) in got.iter().zip([7.0, 7.1, 4.1, 4.1, 9.4, 11.0]) {
        assert!(((g - want) / want).abs() < 1e-3, "{g} vs {want}");
    }
    assert!((d["period"].as_f64().unwrap() - 42.7).abs() < 0.0427);
}

#[test]
fn bad_flags_exit_2_and_name_the_flag() {
    let cases: &[(&[&str], &str)] = &[
        (
            &["durations", "--order", "1,2,3", "--alpha", "0.2,1.5,0.3"],
            "--alpha: alpha[1] = 1.5 is out of range",
        ),
        (
            &["durations", "--order", "1,2,2", "--alpha", "0.2,0.5,0.3"],
            "--order: neuron 2 appears more than once",
        ),
        (
            &["durations", "--order", "1,2,3", "--alpha", "0.2,0.5"],
            "--alpha: has 2 entries",
        ),
        (
            &["durations", "--order", "1,2,3", "--alpha", "0.2,x,0.3"],
            "--alpha: entry 2 (\"x\") is not a number",
        ),
        (
            &[
                "durations",
                "--order",
                "1,2,3",
                "--alpha",
                "0.2,0.5,0.3",
                "--epsilon",
                "-1",
            ],
            "--epsilon: -1 is out of range",
        ),
        (
            &["calibrate", "--order", "1,2,3", "--durations", "1,-2,3"],
            "--durations: entry 2 = -2 is out of range",
        ),
        (
            &[
                "calibrate",
                "--order",
                "1,2,3",
                "--durations",
                "1,2,3",
                "--time-scale",
                "0",
            ],
            "--time-scale: 0 is out of range",
        ),
        (
            &[
                "calibrate",
                "--order",
                "1,2,3",
                "--durations",
                "1,2,3",
                "--time-scale",
                "100",
            ],
            "--durations: duration",
        ),
        (
            &["run", "configs/does-not-exist.toml"],
            "cannot read config configs/does-not-exist.toml",
        ),
    ];
    for (args, want) in cases {
        let o = mimic(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(want), "{args:?}: {}", stderr(&o));
        assert!(!stderr(&o).contains("panicked"));
    }
}

#[test]
fn bad_configs_exit_2_with_file_line_and_key() {
    let dir = temp_dir("bad");
    let cases = [
        (
            "[teacher]\norder = [1, 2, 3]\nalpha = [0.2, 0.5, 1.3]\n",
            "bad.toml:3:20: teacher.alpha[2]: 1.3 is out of range",
        ),
        (
            "[teacher]\norder = [1, 2, 3]\nalpha = [0.2, 0.5, 0.3]\n[learner]\ngamma0 = [1.0, 0.0, 1.0]\n",
            "bad.toml:5:16: learner.gamma0[1]: 0 is out of range",
        ),
        (
            "[teacher]\norder = [1, 2, 3]\nalpha = [0.2, 0.5, 0.3]\n[learner]\ngamma0 = [1.0, nan, 1.0]\n",
            "learner.gamma0[1]: NaN is out of range",
        ),
        (
            "[teacher]\norder = [1, 2, 3]\nalpha = [0.2, 0.5, 0.3]\n[learner]\ngamma0 = [1.0, 1.0]\n",
            "learner.gamma0: has 2 entries but the order has 3 motifs",
        ),
        (
            "[teacher]\norder = [1, 2, 3]\nalpha = [0.2, 0.5, 0.3]\n[learner]\ninitial_order = [1, 2, 3, 4]\n",
            "learner.initial_order: has 4 motifs but teacher.order has 3",
        ),
        (
            "[teacher]\norder = [1, 2, 3]\nalpha = [0.2, 0.5, 0.3]\n[learner]\nsed = 3\n",
            "bad.toml:5:1: learner.sed: not a key of [learner]: allowed seed, gamma0,",
        ),
        (
            "[teacher]\norder = [1, 2, 3]\nalpha = \"fast\"\n",
            "bad.toml:3:9: teacher.alpha: expected a list (one number in (0, 1) per motif), got the string \"fast\"",
        ),
        (
            "[network]\nepsilon = \"small\"\n[teacher]\norder = [1, 2, 3]\nalpha = [0.2, 0.5, 0.3]\n",
            "bad.toml:2:11: network.epsilon: expected a number (1e-12 ≤ ε < 0.5), got the string \"small\"",
        ),
        (
            "[teacher]\norder = [1, 2, 3]\nalpha = [0.2, 0.5, 0.3]\nalpha = [0.2, 0.5, 0.3]\n",
            "bad.toml:4:1: teacher.alpha: given twice: each key once",
        ),
        (
            "network = 5\n[teacher]\norder = [1, 2, 3]\nalpha = [0.2, 0.5, 0.3]\n",
            "bad.toml:1:11: network: expected a table",
        ),
        (
            "[teacher]\norder = [1, 2, 3]\nalpha = [0.2, 0.5, 0.3]\n[run]\nperiods = 2.5\n",
            "bad.toml:5:11: run.periods: expected an integer (1..=100000), got the number 2.5",
        ),
        (
            "[teacher]\norder = [1, 5, 3]\nalpha = [0.2, 0.5, 0.3]\n",
            "teacher.order: neuron 5 is out of range",
        ),
        (
            "[teacher]\norder = [1, 2]\nalpha = [0.2, 0.5]\n",
            "teacher.order: a network needs at least 3 neurons",
        ),
        (
            "[network]\nepsilon = 0.7\n[teacher]\norder = [1, 2, 3]\nalpha = [0.2, 0.5, 0.3]\n",
            "bad.toml:2:11: network.epsilon: 0.7 is out of range",
        ),
    ];
    for (text, want) in cases {
        let path = dir.join("bad.toml");
        std::fs::write(&path, text).unwrap();
        for verb in ["check", "run"] {
            let o = Command::new(env!("CARGO_BIN_EXE_mimic"))
                .args([verb, "bad.toml"])
                .current_dir(&dir)
                .output()
                .unwrap();
            assert_eq!(o.status.code(), Some(2), "{text}: {}", stderr(&o));
            assert!(
                stderr(&o).contains(want),
                "{text}\nwant {want}\ngot {}",
                stderr(&o)
            );
        }
    }
}

#[test]
fn help_texts_show_examples() {
    for verb in ["run", "check", "render", "durations", "calibrate", "sweep"] {
        let o = mimic(&[verb, "--help"]);
        assert!(o.status.success());
        assert!(
            String::from_utf8_lossy(&o.stdout).contains("Example: mimic"),
            "{verb}"
        );
    }
}

#[test]
fn sweep_small_meets_theorem_three() {
    let dir = temp_dir("sweep");
    let csv = dir.join("s.csv");
    let o = mimic(&[
        "sweep",
        "--n",
        "3,5",
        "--count",
        "12",
        "--quiet",
        "--out",
        csv.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&csv).unwrap();
    assert_eq!(text.lines().count(), 25);
    let table = String::from_utf8_lossy(&o.stdout);
    // Columns "> n−1 iterations" and "W_y ≠ W_x" are zero for both sizes.
    for line in table
        .lines()
        .filter(|l| l.starts_with("| 3 ") || l.starts_with("| 5 "))
    {
        let cells: Vec<&str> = line.split('|').map(str::trim).collect();
        assert_eq!((cells[4], cells[5]), ("0", "0"), "{line}");
    }
}

#[test]
fn robot_flower_learns_the_order_and_writes_paths_and_distance() {
    let out = run_ok(
        "configs/robot-flower.toml",
        "flower",
        &["--quiet", "--periods", "8"],
    );
    let s = summary(&out);
    assert_eq!(s["learner"]["order"], serde_json::json!([1, 3, 6, 4, 2, 5]));
    assert!(s["rewiring"]["iterations"].as_u64().unwrap() <= 5);
    let m = &s["metric"];
    let d: Vec<f64> = m["distance_at_period"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|v| v.as_f64())
        .collect();
    let floor = m["noise_floor"].as_f64().unwrap();
    assert!(
        d[0] > 4.0 * floor && *d.last().unwrap() < 2.0 * floor,
        "{d:?} floor {floor}"
    );
    for f in [
        "teacher_path.csv",
        "learner_path.csv",
        "distance.csv",
        "paths.svg",
        "robot.mcap",
        "metadata.yaml",
    ] {
        assert!(out.join(f).exists(), "{f}");
    }
    // One arena with walls: both robots stay inside it.
    assert_eq!(m["walls"], true);
    assert_eq!(m["learner_fits_arena"], true);
    assert_eq!(m["teacher_fits_arena"], true);
    assert!(m["wall_contacts"]["learner"].as_u64().is_some());
    assert!(m["smoothing_rule"].as_str().unwrap().starts_with("derived"));
    let mcap = std::fs::read(out.join("robot.mcap")).unwrap();
    assert_eq!(&mcap[..8], b"\x89MCAP0\r\n", "MCAP magic");
    let csv = std::fs::read_to_string(out.join("teacher_path.csv")).unwrap();
    assert!(csv.starts_with("t,x,y,heading,motif\n"));
    let learner = std::fs::read_to_string(out.join("learner_path.csv")).unwrap();
    assert_eq!(
        csv.lines().count(),
        learner.lines().count(),
        "same time grid"
    );
    // `render` drives the teacher's robot exactly as `run` does.
    let alone = temp_dir("flower-render");
    let o = mimic(&[
        "render",
        "configs/robot-flower.toml",
        "--periods",
        "8",
        "--quiet",
        "--out",
        alone.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(
        std::fs::read(alone.join("teacher_path.csv")).unwrap(),
        csv.as_bytes(),
        "render and run give the same teacher path"
    );
    assert!(!alone.join("learner_path.csv").exists());
}

#[test]
fn robot_zigzag_fits_the_arena_and_turns_both_ways_equally() {
    let out = run_ok("configs/robot-zigzag.toml", "zigzag", &["--quiet"]);
    let s = summary(&out);
    assert_eq!(s["metric"]["teacher_fits_arena"], true);
    let d: Vec<f64> = serde_json::from_value(s["teacher"]["durations_s"].clone()).unwrap();
    assert!(((d[2] + d[3]) - (d[4] + d[5])).abs() < 1e-3);
    // The learner starts from another wiring: it rewires before it zigzags.
    let found = s["rewiring"]["edges_found"].as_array().unwrap();
    assert!(found.iter().any(|e| !e.as_array().unwrap().is_empty()));
    assert_eq!(s["rewiring"]["converged"], true);
    assert_eq!(s["metric"]["learner_fits_arena"], true);
}

/// Paper Fig. 3D: the learner keeps neuron 3 (turn right) on at first and circles, then zigzags
/// like the teacher.
#[test]
fn paper_3_robots_learner_circles_first_then_follows() {
    let out = run_ok("configs/paper-3-robots.toml", "p3robots", &["--quiet"]);
    let s = summary(&out);
    let path = std::fs::read_to_string(out.join("learner_path.csv")).unwrap();
    let rows: Vec<Vec<f64>> = path
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    let period = s["teacher"]["period_s"].as_f64().unwrap();
    // Columns t, x, y, heading, motif: over the learner's first 1.5 periods, mostly M3.
    let early: Vec<&Vec<f64>> = rows.iter().filter(|r| r[0] < 1.5 * period).collect();
    let m3 = early.iter().filter(|r| r[4] == 3.0).count() as f64 / early.len() as f64;
    assert!(m3 > 0.6, "M3 share early: {m3}");
    let d: Vec<f64> = serde_json::from_value(s["metric"]["distance_at_period"].clone()).unwrap();
    assert!(
        d[0] > 1.0 && *d.last().unwrap() < 0.2,
        "D per period: {d:?}"
    );
    assert_eq!(s["metric"]["wall_contacts"]["learner"], 0);
}

#[test]
fn bad_robot_configs_exit_2() {
    let dir = temp_dir("badrobot");
    let base =
        "[teacher]\norder = [1, 2, 3]\nalpha = [0.2, 0.5, 0.3]\n[backend]\nkind = \"robot\"\n";
    let m = |k: &str| {
        let radius = if k == "straight" {
            ""
        } else {
            "radius_m = 0.17\n"
        };
        format!("[[backend.motifs]]\nkind = \"{k}\"\nspeed_mps = 0.1\n{radius}")
    };
    let cases = [
        (
            format!("{base}{}{}", m("straight"), m("left")),
            "backend.motifs: has 2 entries but the order has 3 motifs",
        ),
        (
            format!("{base}{}{}{}", m("straight"), m("left"), m("loop")),
            "backend.motifs[2].kind: \"loop\" is not a motif",
        ),
        (
            format!(
                "{base}{}{}[[backend.motifs]]\nkind = \"left\"\nspeed_mps = 1.0\nradius_m = 0.05\n",
                m("straight"),
                m("left")
            ),
            "backend.motifs[2]: turn rate (rad/s) 20.0000 exceeds the platform limit 5.2360",
        ),
        (
            "[teacher]\norder = [1, 2, 3]\nalpha = [0.2, 0.5, 0.3]\n[backend]\nkind = \"laser\"\n"
                .to_string(),
            "backend.kind: \"laser\" is not a backend",
        ),
        (
            format!(
                "{base}{}{}[[backend.motifs]]\nkind = \"straight\"\nspeed_mps = 0.1\nradius_m = 0.2\n",
                m("left"),
                m("right")
            ),
            "backend.motifs[2].radius_m: means nothing for a \"straight\" motif: it takes speed_mps",
        ),
        (
            format!(
                "{base}gating = \"argmax\"\n{}{}{}",
                m("left"),
                m("right"),
                m("left")
            ),
            "backend.gating: not a robot key: allowed kind, selection,",
        ),
        (
            format!(
                "{base}start = [nan, 1.0, 0.0]\n{}{}{}",
                m("left"),
                m("right"),
                m("left")
            ),
            "backend.start: [NaN, 1.0, 0.0]: allowed finite numbers",
        ),
    ];
    assert_rejected(&dir, &cases);
}

#[test]
fn audio_melody_copies_order_and_rhythm_and_writes_wavs() {
    let out = run_ok("configs/audio-melody.toml", "melody", &["--quiet"]);
    let s = summary(&out);
    assert_eq!(s["learner"]["order"], serde_json::json!([1, 4, 2, 6, 3, 5]));
    let errs: Vec<f64> = serde_json::from_value(s["learner"]["duration_errors"].clone()).unwrap();
    assert!(errs.iter().all(|e| e.abs() < 0.01), "{errs:?}");
    // Heard back from learner_converged.wav itself, not from the network.
    let a = &s["audio"];
    assert_eq!(
        a["learner_converged_order"],
        serde_json::json!([1, 4, 2, 6, 3, 5])
    );
    let heard: Vec<f64> =
        serde_json::from_value(a["learner_converged_duration_errors"].clone()).unwrap();
    assert!(heard.iter().all(|e| e.abs() < 0.01), "{heard:?}");
    for f in [
        "teacher.wav",
        "learner.wav",
        "learner_converged.wav",
        "spectrogram.svg",
    ] {
        assert!(out.join(f).exists(), "{f}");
    }
    let wav = motifs_audio::wav::read(&out.join("teacher.wav")).unwrap();
    assert_eq!((wav.sample_rate, wav.channels), (44100, 1));
    // `render` plays the teacher's synthesiser exactly as `run` does: the same bytes.
    let alone = temp_dir("melody-render");
    let o = mimic(&[
        "render",
        "configs/audio-melody.toml",
        "--quiet",
        "--out",
        alone.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(
        std::fs::read(alone.join("teacher.wav")).unwrap(),
        std::fs::read(out.join("teacher.wav")).unwrap(),
        "render and run give the same teacher.wav"
    );
}

/// `learned.toml` renders what the learner learned: the melody played from it and heard back
/// has the teacher's order and durations within 1 %; with other sounds in its `[backend]` it
/// renders the same rhythm with them.
#[test]
fn learned_toml_renders_the_learned_melody() {
    let out = run_ok("configs/audio-melody.toml", "learned-melody", &["--quiet"]);
    let s = summary(&out);
    assert_eq!(s["learned_config"]["file"], "learned.toml");
    let learned = std::fs::read_to_string(out.join("learned.toml")).unwrap();
    let teacher: Vec<f64> = serde_json::from_value(s["teacher"]["durations_s"].clone()).unwrap();
    let table_at = learned.find("\n[backend]\n").unwrap() + 1;
    let backend = &learned[table_at..];
    let hear = |wav: &Path, backend: &str, name: &str| -> serde_json::Value {
        let dir = temp_dir(name);
        let cfg = dir.join("hear.toml");
        std::fs::write(
            &cfg,
            format!(
                "[teacher]\nrecording = {:?}\n\n{backend}",
                wav.display().to_string()
            ),
        )
        .unwrap();
        let o = mimic(&[
            "run",
            cfg.to_str().unwrap(),
            "--quiet",
            "--out",
            dir.join("o").to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        summary(&dir.join("o"))["recording"].clone()
    };
    for (name, backend) in [
        ("learned-tones", backend.to_string()),
        // The same pattern with other sounds: every tone an octave up.
        ("learned-octave", octave_up(backend)),
    ] {
        let rendered = temp_dir(&format!("{name}-render"));
        let cfg = rendered.join("learned.toml");
        let head = &learned[..table_at];
        std::fs::write(&cfg, format!("{head}{backend}")).unwrap();
        let o = mimic(&[
            "render",
            cfg.to_str().unwrap(),
            "--quiet",
            "--out",
            rendered.join("o").to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        let heard = hear(
            &rendered.join("o").join("teacher.wav"),
            &backend,
            &format!("{name}-hear"),
        );
        assert_eq!(
            heard["heard_order"],
            serde_json::json!([1, 4, 2, 6, 3, 5]),
            "{name}"
        );
        let d: Vec<f64> = serde_json::from_value(heard["heard_durations_s"].clone()).unwrap();
        for (got, want) in d.iter().zip(&teacher) {
            assert!(
                (got / want - 1.0).abs() < 0.01,
                "{name}: heard {d:?}, teacher {teacher:?}"
            );
        }
    }
}

/// A `[backend]` table with every `hz = F` doubled.
fn octave_up(backend: &str) -> String {
    backend
        .lines()
        .map(|l| match l.strip_prefix("hz = ") {
            Some(v) => format!("hz = {}", 2.0 * v.trim().parse::<f64>().unwrap()),
            None => l.to_string(),
        })
        .collect::<Vec<_>>()
        .join("\n")
        + "\n"
}

#[test]
fn audio_from_a_shipped_sox_recording_learns_order_and_durations() {
    let out = run_ok(
        "configs/audio-from-recording.toml",
        "fromrec",
        &["--quiet", "--periods", "12"],
    );
    let s = summary(&out);
    assert_eq!(s["recording"]["listening"], "segmentation");
    // The teacher is re-made starting where the take starts; its cycle, from motif 1, is the
    // melody's, and the learner's order is the teacher's.
    assert_eq!(s["learner"]["order"], s["teacher"]["order"]);
    let mut cycle: Vec<u64> = serde_json::from_value(s["learner"]["order"].clone()).unwrap();
    let one = cycle.iter().position(|&m| m == 1).unwrap();
    cycle.rotate_left(one);
    assert_eq!(cycle, [1, 4, 2, 6, 3, 5]);
    let first = s["recording"]["segments"][0]["motif"].as_u64().unwrap();
    assert_eq!(
        s["teacher"]["order"][0].as_u64().unwrap(),
        first,
        "the take's first motif"
    );
    let want = [0.40, 0.20, 0.30, 0.20, 0.60, 0.30];
    let got: Vec<f64> = serde_json::from_value(s["learner"]["durations_s"].clone()).unwrap();
    for (g, w) in got.iter().zip(want) {
        assert!(((g - w) / w).abs() < 0.05, "{got:?}");
    }
    assert!(s["recording"]["segments"].as_array().unwrap().len() >= 30);
}

#[test]
fn audio_syllables_run() {
    let out = run_ok("configs/audio-syllables.toml", "syll", &["--quiet"]);
    assert_eq!(
        summary(&out)["learner"]["order"],
        serde_json::json!([1, 4, 3, 2, 5])
    );
}

#[test]
fn bad_audio_configs_exit_2() {
    let dir = temp_dir("badaudio");
    let base =
        "[teacher]\norder = [1, 2, 3]\nalpha = [0.2, 0.5, 0.3]\n[backend]\nkind = \"audio\"\n";
    let tone = |hz: &str| format!("[[backend.motifs]]\nkind = \"tone\"\nhz = {hz}\n");
    let cases = [
        (
            format!(
                "{base}{}{}{}",
                tone("440.0"),
                tone("330.0"),
                tone("30000.0")
            ),
            "backend.motifs[2].hz: 30000 is out of range",
        ),
        (
            format!(
                "{base}{}{}[[backend.motifs]]\nkind = \"vowel\"\nf0_hz = 100.0\nvowel = \"y\"\n",
                tone("440.0"),
                tone("330.0")
            ),
            "\"y\" is not a vowel",
        ),
        (
            format!(
                "{base}{}{}[[backend.motifs]]\nkind = \"tone\"\nhz = 100.0\nspeed_mps = 0.1\n",
                tone("440.0"),
                tone("330.0")
            ),
            "backend.motifs[2].speed_mps: not an audio motif key: allowed kind, hz,",
        ),
        (
            format!(
                "{base}{}{}[[backend.motifs]]\nkind = \"tone\"\nhz = 100.0\nvowel = \"a\"\n",
                tone("440.0"),
                tone("330.0")
            ),
            "backend.motifs[2].vowel: means nothing for a \"tone\" motif: it takes hz, waveform, harmonics",
        ),
        (
            format!(
                "{base}{}{}[[backend.motifs]]\nkind = \"tone\"\nhz = 100.0\nwaveform = \"saw\"\nharmonics = [1.0]\n",
                tone("440.0"),
                tone("330.0")
            ),
            "backend.motifs[2].harmonics: give waveform or harmonics, not both",
        ),
        (
            format!(
                "{base}{}{}[[backend.motifs]]\nkind = \"tone\"\nhz = 100.0\nharmonics = []\n",
                tone("440.0"),
                tone("330.0")
            ),
            "backend.motifs[2].harmonics: [] cannot sound",
        ),
        (
            format!(
                "{base}{}{}[[backend.motifs]]\nkind = \"vowel\"\nf0_hz = 100.0\nformants = [[1e9, -5.0]]\n",
                tone("440.0"),
                tone("330.0")
            ),
            "backend.motifs[2].formants: [(1000000000.0, -5.0)] cannot sound",
        ),
        (
            format!(
                "{base}{}{}[[backend.motifs]]\nkind = \"clip\"\npath = \"/dev/zero\"\n",
                tone("440.0"),
                tone("330.0")
            ),
            "/dev/zero: is not a regular file (a device or a FIFO)",
        ),
        (
            format!(
                "{base}{}{}[[backend.motifs]]\nkind = \"clip\"\npath = \"missing.wav\"\n",
                tone("440.0"),
                tone("330.0")
            ),
            "backend.motifs[2].path: missing.wav: not a readable WAV file",
        ),
        (
            "[teacher]\nrecording = \"x.wav\"\norder = [1, 2, 3]\n".to_string(),
            "teacher.order: not allowed with teacher.recording",
        ),
        (
            format!(
                "{base}{}{}{}[learner]\nobserve = \"recording\"\n",
                tone("440.0"),
                tone("330.0"),
                tone("550.0")
            ),
            "learner.observe: \"recording\" needs a recorded teacher",
        ),
    ];
    assert_rejected(&dir, &cases);
}

#[test]
fn report_render_and_seed() {
    let out = temp_dir("report");
    let o = mimic(&[
        "run",
        "configs/paper-3-neurons.toml",
        "--out",
        out.to_str().unwrap(),
        "--quiet",
        "--periods",
        "3",
        "--seed",
        "9",
    ]);
    assert!(o.status.code().is_some_and(|c| c <= 1), "{}", stderr(&o));
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(
        html.starts_with("<!doctype html>")
            && html
                .matches("<img src=\"data:image/svg+xml;base64,")
                .count()
                >= 3
    );
    assert_eq!(summary(&out)["learner"]["seed"], 9);
    // render: the teacher alone, no learner outputs.
    let r = temp_dir("render");
    let o = mimic(&[
        "render",
        "configs/robot-flower.toml",
        "--out",
        r.to_str().unwrap(),
        "--quiet",
        "--periods",
        "2",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(r.join("teacher_path.csv").exists() && !r.join("learner_path.csv").exists());
    assert!(summary(&r).get("learner").is_none());
    // --seed needs a learner.
    let o = mimic(&[
        "run",
        "configs/fig2-six-neurons.toml",
        "--seed",
        "1",
        "--quiet",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--seed: the config has no [learner]"));
}

/// The binary of `examples/custom_backend.rs`: `cargo test` builds examples beside the test
/// binaries; a run of this test file alone builds it here.
fn custom_backend() -> Command {
    let exe = std::env::current_exe().unwrap();
    let profile_dir = exe.parent().unwrap().parent().unwrap();
    let bin = profile_dir
        .join("examples")
        .join(format!("custom_backend{}", std::env::consts::EXE_SUFFIX));
    if !bin.exists() {
        let mut build = Command::new(env!("CARGO"));
        build
            .args(["build", "--example", "custom_backend"])
            .current_dir(env!("CARGO_MANIFEST_DIR"));
        if profile_dir.ends_with("release") {
            build.arg("--release");
        }
        assert!(build.status().unwrap().success(), "building the example");
    }
    let mut cmd = Command::new(bin);
    cmd.current_dir(env!("CARGO_MANIFEST_DIR"));
    cmd
}

#[test]
fn a_third_party_backend_runs_from_toml_with_every_output() {
    let out = temp_dir("led");
    let o = custom_backend()
        .args(["run", "configs/custom-led.toml", "--quiet", "--out"])
        .arg(&out)
        .output()
        .expect("the custom_backend example is built by cargo test");
    assert!(o.status.success(), "{}", stderr(&o));
    let s = summary(&out);
    assert_eq!(s["learner"]["order"], serde_json::json!([1, 4, 2, 5, 3]));
    assert_eq!(s["rewiring"]["converged"], true);
    assert_eq!(s["led"]["agreement_last_period"], 1.0);
    for f in [
        "strip.txt",
        "summary.json",
        "report.html",
        "activity.svg",
        "learning.svg",
        "graph.svg",
    ] {
        assert!(out.join(f).exists(), "{f}");
    }
    let strip = std::fs::read_to_string(out.join("strip.txt")).unwrap();
    assert!(strip.starts_with("t_s\tteacher\tlearner\n0.00\t#....\t#....\n"));
    // Its own keys are checked by its own plug-in, with the same located messages.
    let dir = temp_dir("led-bad");
    let text = std::fs::read_to_string("configs/custom-led.toml")
        .unwrap()
        .replace("off = \".\"", "off = \".\"\nglow = 3");
    std::fs::write(dir.join("bad.toml"), text).unwrap();
    let o = custom_backend()
        .args(["check", "bad.toml"])
        .current_dir(&dir)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains(
            "bad.toml:24:1: backend.glow: not an LED key: allowed kind, on, off, rate_hz"
        ),
        "{}",
        stderr(&o)
    );
    // The stock binary does not know the kind, and says which it knows.
    let o = mimic(&["check", "configs/custom-led.toml"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o)
            .contains("\"led\" is not a backend: allowed \"robot\", \"audio\", \"midi\", \"none\"")
    );
}

/// `[teacher] activity`: an earlier run's `activity.csv` is learned like the simulated teacher
/// (paper Fig. 4's 13 neurons: the same 5 iterations), and every bad file is named with its line.
#[test]
fn a_recorded_activity_is_learned_and_bad_ones_are_refused() {
    let dir = temp_dir("activity");
    let first = run_ok(
        "configs/fig2-six-neurons.toml",
        "activity-src",
        &["--quiet", "--periods", "14"],
    );
    std::fs::copy(first.join("activity.csv"), dir.join("x.csv")).unwrap();
    let fig2 = summary(&first);
    std::fs::write(
        dir.join("learn.toml"),
        "[network]\nepsilon = 1e-4\n[teacher]\nactivity = \"x.csv\"\n[learner]\nseed = 3\n[run]\nperiods = 14\n",
    )
    .unwrap();
    let out = dir.join("out");
    let o = mimic(&[
        "run",
        dir.join("learn.toml").to_str().unwrap(),
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s = summary(&out);
    assert_eq!(s["recording"]["heard_order"], fig2["teacher"]["order"]);
    assert_eq!(s["learner"]["order"], fig2["teacher"]["order"]);
    assert_eq!(s["rewiring"]["converged"], true);
    let gamma: Vec<f64> = serde_json::from_value(s["learner"]["gamma"].clone()).unwrap();
    let alpha: Vec<f64> = serde_json::from_value(fig2["teacher"]["alpha"].clone()).unwrap();
    let err = gamma
        .iter()
        .zip(&alpha)
        .map(|(g, a)| (g - a).abs())
        .fold(0.0, f64::max);
    assert!(err < 1e-3, "γ {gamma:?} against α {alpha:?}");

    // Bad files: each refused by `mimic check` with the file, the line and what is wrong.
    let good = std::fs::read_to_string(dir.join("x.csv")).unwrap();
    let lines: Vec<&str> = good.lines().collect();
    let with_line = |k: usize, text: &str| {
        let mut l = lines.clone();
        l[k] = text;
        l.join("\n") + "\n"
    };
    let t_of = |k: usize| lines[k].split(',').next().unwrap().to_string();
    let rest_of = |k: usize| lines[k].split_once(',').unwrap().1.to_string();
    let cases: Vec<(String, String)> = vec![
        (
            with_line(
                5,
                &format!("{},NaN,{}", t_of(5), rest_of(5).split_once(',').unwrap().1),
            ),
            "bad.csv:6: x1 = \"NaN\" is not a finite number".into(),
        ),
        (
            with_line(5, &format!("{},{}", t_of(3), rest_of(5))),
            format!(
                "bad.csv:6: t = {} does not come after the previous t = {}",
                t_of(3),
                t_of(4)
            ),
        ),
        (
            with_line(5, &format!("{},{}", t_of(7), rest_of(5))),
            format!("bad.csv:6: t jumps from {} to {}", t_of(4), t_of(7)),
        ),
        (
            with_line(5, "0.25,0.5"),
            "bad.csv:6: has 2 columns, expected 7 (t and x1…x6)".into(),
        ),
        (
            lines[..lines.len() / 8].join("\n") + "\n",
            "fewer than two periods of its 6 motifs".into(),
        ),
        (
            "t,x1,x2,x3\n0,1,0,0\n0.1,1,0,0\n0.2,0,1,0\n0.3,0,1,0\n0.4,1,0,0\n".into(),
            "motif 3 is never on (x3 is never the largest)".into(),
        ),
        (
            "time,a,b\n0,1,0\n".into(),
            "bad.csv:1: the header is \"time,a,b\": expected t,x1,x2,…,xn with n ≥ 3".into(),
        ),
    ];
    for (csv, want) in &cases {
        std::fs::write(dir.join("bad.csv"), csv).unwrap();
        std::fs::write(
            dir.join("bad.toml"),
            "[teacher]\nactivity = \"bad.csv\"\n[learner]\nseed = 1\n",
        )
        .unwrap();
        let o = Command::new(env!("CARGO_BIN_EXE_mimic"))
            .args(["check", "bad.toml"])
            .current_dir(&dir)
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(2), "{want}: {}", stderr(&o));
        assert!(stderr(&o).contains("teacher.activity"), "{}", stderr(&o));
        assert!(
            stderr(&o).contains(want.as_str()),
            "want {want}\ngot {}",
            stderr(&o)
        );
    }
    // A backend with another number of motifs than the file's columns.
    std::fs::write(dir.join("bad.toml"), "[teacher]\nactivity = \"x.csv\"\n[backend]\nkind = \"audio\"\n[[backend.motifs]]\nkind = \"tone\"\nhz = 440\n").unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_mimic"))
        .args(["check", "bad.toml"])
        .current_dir(&dir)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("has 1 entries but the order has 6 motifs"),
        "{}",
        stderr(&o)
    );
}

/// `[teacher] path`: every bad path file refused by `mimic check` with the file, the line and
/// what is wrong; nothing is learned from it.
#[test]
fn bad_teacher_paths_are_refused_with_file_and_line() {
    let dir = temp_dir("badpath");
    let flower = std::fs::read_to_string("configs/robot-flower.toml").unwrap();
    let cfg: String = flower
        .lines()
        .map(|l| {
            if l.starts_with("order = ") {
                String::new()
            } else if l.starts_with("durations_s = ") {
                "path = \"p.csv\"".to_string()
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    std::fs::write(dir.join("p.toml"), cfg).unwrap();
    // Half a minute of driving straight at 10 Hz.
    let straight: Vec<String> = (0..300)
        .map(|k| format!("{:.1},{:.4},2.0", k as f64 * 0.1, 1.0 + 0.01 * k as f64))
        .collect();
    let body = |rows: &[String]| format!("t,x,y\n{}\n", rows.join("\n"));
    let mut nan = straight.clone();
    nan[4] = "0.4,NaN,2.0".into();
    let mut back = straight.clone();
    back[4] = "0.2,1.04,2.0".into();
    let mut gap = straight.clone();
    gap.remove(4);
    let mut cols = straight.clone();
    cols[4] = "0.4,1.04".into();
    let cases = [
        (body(&nan), "p.csv:6: x = \"NaN\" is not a finite number"),
        (
            body(&back),
            "p.csv:6: t = 0.2 does not come after the previous t = 0.3",
        ),
        (body(&gap), "p.csv:6: t jumps from 0.3 to 0.5"),
        (body(&cols), "p.csv:6: has 2 columns, expected 3 (t,x,y)"),
        (
            body(&straight[..5]),
            "p.csv: has 5 samples: a path needs at least two periods",
        ),
        (
            "time,x,y\n0,1,2\n".to_string(),
            "p.csv:1: the header is \"time,x,y\"",
        ),
        (body(&straight), "no switch between motifs is seen"),
    ];
    for (csv, want) in cases {
        std::fs::write(dir.join("p.csv"), &csv).unwrap();
        let o = Command::new(env!("CARGO_BIN_EXE_mimic"))
            .args(["check", "p.toml"])
            .current_dir(&dir)
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(2), "{want}: {}", stderr(&o));
        assert!(stderr(&o).contains("teacher.path"), "{}", stderr(&o));
        assert!(stderr(&o).contains(want), "want {want}\ngot {}", stderr(&o));
    }
}

/// `metric.learner_fits_arena` says what `learner_path.csv` shows: on the seen flower the
/// learner's rewiring run reaches the walls, its path then runs along the line the walls hold
/// its centre on (body radius off the edge), and the flag is false; `wall_contacts` counts it.
#[test]
fn the_arena_flags_agree_with_the_path_drawn() {
    let out = run_ok("configs/robot-flower-seen.toml", "seen-walls", &["--quiet"]);
    let m = &summary(&out)["metric"];
    let path = std::fs::read_to_string(out.join("learner_path.csv")).unwrap();
    let (w, h, r) = (8.0, 3.5, 0.1); // the config's arena and body radius
    let on_wall = path.lines().skip(1).any(|line| {
        let v: Vec<f64> = line.split(',').map(|c| c.parse().unwrap()).collect();
        let (x, y) = (v[1], v[2]);
        x <= r + 1e-9 || y <= r + 1e-9 || x >= w - r - 1e-9 || y >= h - r - 1e-9
    });
    let contacts = m["wall_contacts"]["learner"].as_u64().unwrap();
    assert_eq!(
        on_wall,
        contacts > 0,
        "path on a wall: {on_wall}, contacts {contacts}"
    );
    assert_eq!(m["learner_fits_arena"], !on_wall, "{m}");
    assert!(
        on_wall,
        "the seen run's learner reaches the walls while it rewires"
    );
}

/// `observe = "behaviour"`: the learner of the flower watches the camera's view of the teacher
/// (1 cm noise), not its x(t): it sees the cycle of straight / left / right segments, rewires in
/// the same 3 iterations and drives the teacher's path down to the camera's noise floor.
#[test]
fn the_flower_is_learned_from_the_cameras_view() {
    let dir = temp_dir("behaviour");
    let cfg = std::fs::read_to_string("configs/robot-flower.toml")
        .unwrap()
        .replace("seed = 3\n", "seed = 3\nobserve = \"behaviour\"\n");
    std::fs::write(dir.join("flower.toml"), cfg).unwrap();
    let out = dir.join("out");
    let o = mimic(&[
        "run",
        dir.join("flower.toml").to_str().unwrap(),
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s = summary(&out);
    let r = &s["recording"];
    assert!(
        r["file"]
            .as_str()
            .unwrap()
            .starts_with("teacher_camera.csv"),
        "{r}"
    );
    // The flower's cycle as segments, up to where it starts: S L R L S R.
    let kind = |m: u64| ["S", "S", "L", "L", "R", "R"][m as usize - 1];
    let seen: String = r["heard_order"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| kind(m.as_u64().unwrap()))
        .collect();
    assert!("SLRLSRSLRLSR".contains(&seen), "{seen}");
    let d: Vec<f64> = serde_json::from_value(r["heard_durations_s"].clone()).unwrap();
    let mut sorted = d.clone();
    sorted.sort_by(f64::total_cmp);
    for (got, want) in sorted.iter().zip([4.1, 4.1, 7.0, 7.1, 9.4, 11.0]) {
        assert!((got / want - 1.0).abs() < 0.05, "seen {d:?}");
    }
    assert_eq!(s["rewiring"]["iterations"], 3);
    let dist: Vec<f64> = serde_json::from_value(s["metric"]["distance_at_period"].clone()).unwrap();
    let floor = s["metric"]["noise_floor"].as_f64().unwrap();
    assert!(
        *dist.last().unwrap() < 1.5 * floor,
        "D {dist:?}, floor {floor}"
    );
    // Only a backend whose behaviour can be seen back allows it.
    std::fs::write(
        dir.join("none.toml"),
        "[teacher]\norder = [1, 3, 2]\nalpha = [0.2, 0.6, 0.8]\n[learner]\nobserve = \"behaviour\"\n",
    )
    .unwrap();
    let o = mimic(&["check", dir.join("none.toml").to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("learner.observe: \"behaviour\" needs a [backend]"),
        "{}",
        stderr(&o)
    );
}
