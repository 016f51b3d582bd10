//! Fuzzing that runs on a fresh machine (stable Rust, no cargo-fuzz): the shipped configs and a
//! WAV file, mutated by a seeded generator, fed to the config parser and the WAV reader.
//! Every case must end in Ok or in a rejection that names its place — never a panic. Cases and
//! time budget: `MIMIC_FUZZ_CASES` (default 100 000) and `MIMIC_FUZZ_SECONDS` (default 240).

use mimic::config::Config;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::Path;
use std::time::{Duration, Instant};

const WEIRD: &[&str] = &[
    "nan",
    "inf",
    "-inf",
    "-1",
    "0",
    "1e308",
    "-1e308",
    "5e-324",
    "1e-300",
    "18446744073709551615",
    "-9223372036854775808",
    "2.5",
    "\"x\"",
    "\"\"",
    "[]",
    "[[]]",
    "{}",
    "true",
    "[1, 1, 1]",
    "[nan, 1, 0]",
    "\"/dev/zero\"",
    "\"..\"",
    "[1e9, 1e9, 1e9]",
    "\"\\u0000\"",
    "[0.5]",
];
const KEYS: &[&str] = &[
    "epsilon",
    "time_scale_s",
    "order",
    "alpha",
    "durations_s",
    "recording",
    "seed",
    "gamma0",
    "initial_order",
    "observe",
    "sample_rate_hz",
    "noise",
    "periods",
    "out",
    "kind",
    "selection",
    "arena_m",
    "start",
    "learner_start",
    "walls",
    "control_rate_hz",
    "camera_noise_m",
    "hz",
    "waveform",
    "harmonics",
    "vowel",
    "formants",
    "decay_s",
    "path",
    "stretch_s",
    "speed_mps",
    "radius_m",
    "turn_rate_deg_s",
    "gating",
    "crossfade_s",
    "wav_format",
    "body_radius_m",
];

fn mutate(text: &str, rng: &mut ChaCha8Rng) -> String {
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    for _ in 0..rng.random_range(1..4) {
        if lines.is_empty() {
            lines.push(String::new());
        }
        let i = rng.random_range(0..lines.len());
        match rng.random_range(0..9) {
            0 => {
                // A value replaced by something odd.
                if let Some(eq) = lines[i].find('=') {
                    let w = WEIRD[rng.random_range(0..WEIRD.len())];
                    lines[i] = format!("{}= {w}", &lines[i][..eq]);
                }
            }
            1 => {
                lines.remove(i);
            }
            2 => {
                let l = lines[i].clone();
                lines.insert(i, l);
            }
            3 => {
                let j = rng.random_range(0..lines.len());
                lines.swap(i, j);
            }
            4 => {
                let k = KEYS[rng.random_range(0..KEYS.len())];
                let w = WEIRD[rng.random_range(0..WEIRD.len())];
                lines.insert(i, format!("{k} = {w}"));
            }
            5 => {
                let cut = rng.random_range(0..=lines[i].len());
                let mut c = cut;
                while !lines[i].is_char_boundary(c) {
                    c -= 1;
                }
                lines[i].truncate(c);
            }
            6 => {
                let header = [
                    "[network]",
                    "[teacher]",
                    "[learner]",
                    "[run]",
                    "[backend]",
                    "[[backend.motifs]]",
                    "[backend.platform]",
                    "[x]",
                ];
                lines.insert(i, header[rng.random_range(0..header.len())].to_string());
            }
            7 => {
                // A number nudged.
                lines[i] = lines[i]
                    .replace("0.", &format!("{}.", rng.random_range(0..20)))
                    .replace(", ", if rng.random_bool(0.5) { ",, " } else { ", -" });
            }
            _ => {
                let junk = ["é", "\u{0}", "\"", "'", "#", "=", "[", "]", "{", "\\"];
                lines[i].push_str(junk[rng.random_range(0..junk.len())]);
            }
        }
    }
    lines.join("\n") + "\n"
}

fn budget() -> (usize, Duration) {
    let var = |k: &str, d: u64| {
        std::env::var(k)
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(d)
    };
    (
        var("MIMIC_FUZZ_CASES", 100_000) as usize,
        Duration::from_secs(var("MIMIC_FUZZ_SECONDS", 240)),
    )
}

#[test]
fn mutated_configs_never_panic_and_every_rejection_names_its_place() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("configs");
    let mut seeds: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .flatten()
        .filter(|e| e.path().extension().is_some_and(|x| x == "toml"))
        .map(|e| std::fs::read_to_string(e.path()).unwrap())
        .collect();
    seeds.sort();
    let (cases, time) = budget();
    let mut rng = ChaCha8Rng::seed_from_u64(20261215);
    let start = Instant::now();
    let (mut ok, mut rejected, mut done, mut planned) = (0usize, 0usize, 0usize, 0usize);
    // Relative clip paths resolve against the shipped configs' folder.
    let path = dir.join("fuzz.toml");
    let shown = path.display().to_string();
    while done < cases && start.elapsed() < time {
        let text = mutate(&seeds[done % seeds.len()], &mut rng);
        let result = catch_unwind(AssertUnwindSafe(|| Config::parse(&path, &text)));
        let Ok(result) = result else {
            panic!("case {done} panicked on:\n{text}");
        };
        match result {
            Ok(cfg) => {
                ok += 1;
                // Every 20th accepted config also goes through check's plan (heard, built,
                // calibrated, sized): what run would reject, check must reject as bad input.
                if ok % 20 == 0 {
                    planned += 1;
                    let r = catch_unwind(AssertUnwindSafe(|| mimic::plan::plan(&cfg, false)));
                    match r {
                        Err(_) => panic!("case {done}: plan panicked on:\n{text}"),
                        Ok(Err(e)) => assert_eq!(e.exit_code(), 2, "case {done}: {e}\n{text}"),
                        Ok(Ok(_)) => {}
                    }
                }
            }
            Err(e) => {
                rejected += 1;
                let msg = e.to_string();
                assert_eq!(e.exit_code(), 2, "case {done}: {msg}\n{text}");
                assert!(
                    msg.starts_with(&shown) || msg.contains("cannot read"),
                    "case {done}: {msg}\n{text}"
                );
                assert!(!msg.contains("Raw"), "an internal type name: {msg}");
                if std::env::var("MIMIC_FUZZ_SHOW").is_ok() && done % 5000 == 0 {
                    eprintln!("{msg}");
                }
            }
        }
        done += 1;
    }
    eprintln!(
        "fuzz configs: {done} cases in {:.1} s: {ok} accepted ({planned} of them planned), {rejected} rejected, 0 panics",
        start.elapsed().as_secs_f64()
    );
    assert!(
        done >= cases.min(1000),
        "only {done} cases in the time budget"
    );
}

#[test]
fn mutated_wav_files_never_panic() {
    use motifs_audio::wav::{Audio, SampleFormat, decode, encode};
    let tone: Vec<f32> = (0..800).map(|i| (i as f32 * 0.07).sin() * 0.5).collect();
    let mut seeds = Vec::new();
    for (rate, format) in [(8000, SampleFormat::Pcm16), (22050, SampleFormat::Float32)] {
        seeds.push(encode(&Audio::mono(rate, tone.clone()), format).unwrap());
    }
    let (cases, time) = budget();
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let start = Instant::now();
    let mut done = 0;
    while done < cases / 4 && start.elapsed() < time / 4 {
        let mut bytes = seeds[done % 2].clone();
        for _ in 0..rng.random_range(1..6) {
            if bytes.is_empty() {
                break;
            }
            match rng.random_range(0..3) {
                0 => {
                    let i = rng.random_range(0..bytes.len());
                    bytes[i] = rng.random();
                }
                1 => bytes.truncate(rng.random_range(0..bytes.len())),
                _ => {
                    // Header fields (sizes, rates, channels) are the interesting bytes.
                    let i = rng.random_range(0..44.min(bytes.len()));
                    bytes[i] = [0u8, 1, 2, 255, 0x7f][rng.random_range(0..5)];
                }
            }
        }
        let r = catch_unwind(|| decode(&bytes, "fuzz.wav").map(|a| a.to_mono().len()));
        assert!(r.is_ok(), "case {done} panicked");
        done += 1;
    }
    eprintln!(
        "fuzz wav: {done} cases in {:.1} s, 0 panics",
        start.elapsed().as_secs_f64()
    );
}

#[test]
fn mutated_command_lines_never_panic_and_name_the_flag() {
    use clap::Parser;
    let seeds: [&[&str]; 3] = [
        &[
            "mimic",
            "durations",
            "--order",
            "1,3,2",
            "--alpha",
            "0.2,0.6,0.8",
        ],
        &[
            "mimic",
            "calibrate",
            "--order",
            "1,3,2",
            "--durations",
            "1.0,2.0,3.0",
        ],
        &[
            "mimic",
            "durations",
            "--order",
            "1,2,3,4",
            "--alpha",
            "0.3,0.5,0.7,0.4",
            "--epsilon",
            "1e-4",
            "--time-scale",
            "2",
        ],
    ];
    let odd = [
        "0",
        "-1",
        "nan",
        "inf",
        "1e308",
        "1e-320",
        "",
        ",",
        "1,,2",
        "0.5",
        "1,1,2",
        "99",
        "x",
        "1,2",
        "0.999999,0.5,0.5",
    ];
    let (cases, _) = budget();
    let mut rng = ChaCha8Rng::seed_from_u64(99);
    let mut done = 0;
    let start = Instant::now();
    while done < (cases / 50).max(200) && start.elapsed() < Duration::from_secs(60) {
        let mut args: Vec<String> = seeds[done % 3].iter().map(|s| s.to_string()).collect();
        let i = rng.random_range(2..args.len());
        if !args[i].starts_with("--") {
            args[i] = odd[rng.random_range(0..odd.len())].to_string();
        }
        let Ok(cli) = mimic::cli::Cli::try_parse_from(&args) else {
            done += 1;
            continue; // clap's own message, exit 2
        };
        let result = catch_unwind(AssertUnwindSafe(|| match cli.command {
            mimic::cli::Command::Durations {
                order,
                alpha,
                epsilon,
                time_scale,
            } => mimic::cli::durations_json(&order, &alpha, epsilon, time_scale).map(|_| ()),
            mimic::cli::Command::Calibrate {
                order,
                durations,
                epsilon,
                time_scale,
            } => mimic::cli::calibrate_json(&order, &durations, epsilon, time_scale).map(|_| ()),
            _ => Ok(()),
        }));
        let Ok(result) = result else {
            panic!("{args:?} panicked");
        };
        if let Err(e) = result {
            assert_eq!(e.exit_code(), 2, "{args:?}: {e}");
            assert!(
                e.to_string().starts_with("--"),
                "{args:?}: names no flag: {e}"
            );
        }
        done += 1;
    }
    eprintln!("fuzz command lines: {done} cases, 0 panics");
}

/// A CSV or JSON text mutated line by line: cells replaced by odd values, lines dropped,
/// repeated, cut short or swapped.
fn mutate_table(text: &str, rng: &mut ChaCha8Rng) -> String {
    const CELLS: &[&str] = &[
        "nan",
        "inf",
        "-inf",
        "-1",
        "0",
        "1e308",
        "5e-324",
        "1e20",
        "",
        "x",
        "\"1\"",
        "1.9",
        "18446744073709551616",
        "-0",
        "1e-20",
        "3,3",
    ];
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    for _ in 0..rng.random_range(1..5) {
        if lines.is_empty() {
            break;
        }
        let i = rng.random_range(0..lines.len());
        match rng.random_range(0..6) {
            0 => {
                let mut cells: Vec<String> = lines[i].split(',').map(str::to_string).collect();
                let k = rng.random_range(0..cells.len());
                cells[k] = CELLS[rng.random_range(0..CELLS.len())].to_string();
                lines[i] = cells.join(",");
            }
            1 => {
                lines.remove(i);
            }
            2 => {
                let l = lines[i].clone();
                lines.insert(i, l);
            }
            3 => {
                let cut = rng.random_range(0..=lines[i].len());
                lines[i] = lines[i].chars().take(cut).collect();
            }
            4 => {
                let j = rng.random_range(0..lines.len());
                lines.swap(i, j);
            }
            _ => lines[i].push_str(",0"),
        }
    }
    let mut out = lines.join("\n");
    if rng.random_range(0..4) > 0 {
        out.push('\n');
    }
    out
}

/// Activity and path CSVs, sweep parts and `--learned` summaries — made by mimic itself, then
/// mutated — read by the code that reads them: Ok or an error naming the file, never a panic.
#[test]
fn mutated_tables_never_panic_and_name_their_file() {
    let dir = std::env::temp_dir().join(format!("mimic-fuzz-tables-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    // A run with a learner: its activity.csv and summary.json are the seeds.
    let cfg = Config::load(&root.join("configs/paper-3-neurons.toml")).unwrap();
    let run = dir.join("run");
    mimic::session::run(&cfg, &run).unwrap();
    let activity = std::fs::read_to_string(run.join("activity.csv")).unwrap();
    let activity: String = activity
        .lines()
        .take(4000)
        .map(|l| format!("{l}\n"))
        .collect();
    let summary = std::fs::read_to_string(run.join("summary.json")).unwrap();
    // A path: the flower teacher's, sampled by its camera.
    let robot = Config::load(&root.join("configs/robot-flower.toml")).unwrap();
    let robot_run = dir.join("robot");
    let mut short = robot.clone();
    short.run.periods = 2;
    mimic::session::run(&short, &robot_run).unwrap();
    let path_csv = std::fs::read_to_string(robot_run.join("teacher_path.csv")).unwrap();
    let path_csv: String = path_csv
        .lines()
        .map(|l| l.split(',').take(3).collect::<Vec<_>>().join(",") + "\n")
        .collect();
    let robot_table = &robot.backend.as_ref().expect("a robot backend").backend;
    let opts = mimic::sweep::SweepOptions {
        sizes: vec![3, 4],
        count: 2,
        seed: 1,
        alpha_range: (0.1, 0.9),
        epsilon: 1e-4,
        dt: 0.1,
        progress: false,
        integration: wlc::Integration::Auto,
    };
    let rows = mimic::sweep::sweep(&opts).unwrap();
    let sweep_csv = mimic::sweep::rows_csv(&opts, &rows);

    let (cases, time) = budget();
    let cases = (cases / 50).max(200);
    let mut rng = ChaCha8Rng::seed_from_u64(20261218);
    let start = Instant::now();
    let (mut done, mut accepted) = (0usize, 0usize);
    let registry = mimic::Registry::default();
    while done < cases && start.elapsed() < time / 4 {
        let kind = done % 4;
        let (seed, name) = match kind {
            0 => (&activity, "activity.csv"),
            1 => (&path_csv, "path.csv"),
            2 => (&sweep_csv, "part.csv"),
            _ => (&summary, "summary.json"),
        };
        let text = mutate_table(seed, &mut rng);
        let case_dir = dir.join(format!("case-{kind}"));
        std::fs::create_dir_all(&case_dir).unwrap();
        let file = case_dir.join(name);
        std::fs::write(&file, &text).unwrap();
        let shown = file.display().to_string();
        let outcome = catch_unwind(AssertUnwindSafe(|| -> Result<(), String> {
            match kind {
                0 => mimic::activity::read(&file, 3).map(|_| ()),
                1 => robot_table
                    .read_recording(&file)
                    .unwrap_or_else(|| Err("the robot reads paths".into()))
                    .map(|_| ()),
                2 => mimic::sweep::read_rows(&file, "PART")
                    .map(|_| ())
                    .map_err(|e| e.to_string()),
                _ => mimic::learned::learned_config(&case_dir, &registry)
                    .map(|_| ())
                    .map_err(|e| e.to_string()),
            }
        }));
        let Ok(outcome) = outcome else {
            panic!("case {done} ({name}) panicked on:\n{text}");
        };
        match outcome {
            Ok(()) => accepted += 1,
            Err(msg) => assert!(
                msg.contains(&shown) || kind == 3,
                "case {done} ({name}): the message does not name the file: {msg}"
            ),
        }
        done += 1;
    }
    eprintln!(
        "fuzz tables: {done} cases in {:.1} s: {accepted} accepted, {} rejected, 0 panics",
        start.elapsed().as_secs_f64(),
        done - accepted
    );
    assert!(done >= 200, "only {done} cases in the time budget");
    let _ = std::fs::remove_dir_all(&dir);
}
