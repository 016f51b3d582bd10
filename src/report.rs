//! `report.html`: one self-contained page with a run's pictures, their captions and its
//! numbers. Pictures are embedded as `data:` images so that the page travels alone and a
//! picture that does not parse shows as broken rather than vanishing.

use crate::summary::{Summary, order_text};
use engine::plot::escape;
use std::fmt::Write;

/// The paper this workspace implements, as the report and the README cite it.
pub const PAPER: &str = "C. Calvo Tapia, I. Y. Tyukin and V. A. Makarov, \"Fast social-like learning of complex behaviors based on motor motifs\", Phys. Rev. E 97, 052308 (2018), doi:10.1103/PhysRevE.97.052308";

fn row(out: &mut String, key: &str, value: String) {
    let _ = write!(
        out,
        "<tr><th>{}</th><td>{}</td></tr>",
        escape(key),
        escape(&value)
    );
}

fn list(v: &[f64], digits: usize) -> String {
    v.iter()
        .map(|x| format!("{x:.digits$}"))
        .collect::<Vec<_>>()
        .join(", ")
}

fn or_dash<T>(v: Option<T>, show: impl Fn(T) -> String) -> String {
    v.map_or_else(|| "—".to_string(), show)
}

/// A number in plain text: 4 significant digits, scientific only when very large or small.
fn number(v: f64) -> String {
    // log10 of 0 is −∞, whose count of digits would overflow.
    if v == 0.0 {
        return "0".into();
    }
    if !v.is_finite() {
        return format!("{v}");
    }
    if v.abs() < 1e-3 || v.abs() >= 1e5 {
        format!("{v:.3e}")
    } else {
        let decimals = (3 - v.abs().log10().floor() as i32).max(0) as usize;
        let text = format!("{v:.decimals$}");
        if text.contains('.') {
            text.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            text
        }
    }
}

/// What a picture shows, in the words of the paper's captions (`None` for a backend's own).
/// Written with `code` in backticks and subscripts as `_j`, which the page renders.
pub fn caption(file: &str) -> Option<&'static str> {
    Some(match file {
        "activity.svg" => {
            "Teacher activity x(t), like the paper's Fig. 2B. A: the whole run; B: its last full period. Each neuron switches between on and off; the stripe under each panel shows which neuron is on, labelled T_j where the interval is wide enough."
        }
        "network.svg" => {
            "The teacher's network, like the paper's Fig. 2A: every pair of neurons inhibits each other with strength 2 (grey); the red arrows are the pathway j → σ(j), labelled with the coupling α_j that sets how long neuron j stays on."
        }
        "durations.svg" => {
            "On-time T against the coupling α for this run's ε (not a figure of the paper: the law behind its Fig. 2B, where α sets the intervals T_j). The curve is a network with every α_j = α, measured as `mimic durations` measures it (numbers: `durations.csv`) and joined smoothly; the dots are this teacher's neurons (α_j, T_j), each named by its neuron, which also depend a little on their neighbours."
        }
        "learning.svg" => {
            "Learning of the temporal pattern; A–C like the paper's Fig. 3A–C. A: the learner's couplings γ(t) (solid) converge to the teacher's α (dashed), over the whole range γ takes while rewiring. B: the errors ‖γ − α‖_2 (the paper's Definition 2) and max_j |γ_j − α_j| on a log scale, with a segment of slope −κ (Theorem 1) laid on the decay. C, D: teacher activity x(t) and learner activity y(t); y may leave [0, 1] while its couplings are far from α. Dotted lines mark multiples of the teacher's period T, in which the paper reads its Fig. 3."
        }
        "graph.svg" => {
            "Learning of the teacher's graph, like the paper's Fig. 4. First panel: every possible connection and the number of possible orders (n − 1)!. Then one panel per rewiring iteration: red arrows newly found connections, light red ones found before, grey dashed wrong ones; under each, the learner's wiring as its cycles."
        }
        "seen.svg" => {
            "What was recognised in the recorded or watched teacher: the segmentation into motifs (the stripe, coloured as the legend's motifs) over what it was read from — the recording's spectrogram, or the path's turn rate with the motif table's turn rates dashed. Where the take was read as a rhythm, two panels under it: each cycle's period (red: cycles set aside, listed in `summary.json`'s `recording.rhythm.set_aside`; dashed: the tempo's trend) and each motif's on-times over the cycles kept with its median (dashed) and spread."
        }
        _ => return None,
    })
}

/// The page: the key numbers of `summary`, every picture with its caption, the paper cited.
///
/// `sounds` are the run's WAV files by name, given players that play them from beside the page.
///
/// `captions` are (file, caption) pairs a backend gave ([`engine::plugin::Section::caption`],
/// a recognition's picture): they come before the report's own words.
pub fn report_html(
    summary: &Summary,
    pictures: &[(String, String)],
    sounds: &[String],
    captions: &[(String, String)],
) -> String {
    let mut t = String::new();
    let s = summary;
    row(&mut t, "config", s.config.path.clone());
    // Times are in seconds, or in model units on a run that fixes no time in seconds: the
    // summary's `_s` keys then hold model units too (`network.time_unit`).
    let model = s.network.time_unit == "model units";
    let unit = if model { "model units" } else { "s" };
    row(
        &mut t,
        "motifs, ε, time unit",
        if model {
            format!(
                "{}, {}, model units (the config sets no time in seconds)",
                s.network.n,
                number(s.network.epsilon)
            )
        } else {
            format!(
                "{}, {}, {} s per model unit",
                s.network.n,
                number(s.network.epsilon),
                number(s.network.time_scale_s)
            )
        },
    );
    match &s.recording {
        // The run's teacher is the network heard in the recording, started where the take
        // starts; the recording's own reading is in its rows below.
        Some(r) => row(
            &mut t,
            "teacher order (re-made from the recording)",
            format!(
                "{} (heard as {})",
                order_text(&s.teacher.order),
                order_text(&r.heard_order)
            ),
        ),
        None => row(&mut t, "teacher order", order_text(&s.teacher.order)),
    }
    row(
        &mut t,
        &format!("teacher durations ({unit})"),
        list(&s.teacher.durations_s, 4),
    );
    row(
        &mut t,
        &format!("teacher period ({unit})"),
        number(s.teacher.period_s),
    );
    if let (Some(l), Some(r), Some(tm)) = (&s.learner, &s.rewiring, &s.timing) {
        row(
            &mut t,
            "learner order",
            format!(
                "{} ({})",
                order_text(&l.order),
                if r.converged {
                    "the teacher's"
                } else {
                    "not the teacher's"
                }
            ),
        );
        row(
            &mut t,
            "rewiring iterations (bound n − 1)",
            format!(
                "{} (bound {})",
                or_dash(r.iterations, |k| k.to_string()),
                r.bound
            ),
        );
        let found: Vec<String> = r.edges_found.iter().map(|e| e.len().to_string()).collect();
        row(
            &mut t,
            "edges found per iteration",
            if found.is_empty() {
                "none needed".into()
            } else {
                found.join(", ")
            },
        );
        row(
            &mut t,
            &format!("learner durations ({unit})"),
            format!(
                "{} (α from the {})",
                or_dash(l.durations_s.as_ref(), |d| list(d, 4)),
                l.alpha_from
            ),
        );
        let noise = &l.noise;
        if noise.additive > 0.0 || noise.proportional > 0.0 {
            row(
                &mut t,
                "sensor noise estimated",
                format!(
                    "σ(x) = √({}² + ({}·x)²){}{}",
                    number(noise.additive),
                    number(noise.proportional),
                    if noise.clipped_at_zero {
                        ", clipped at zero"
                    } else {
                        ""
                    },
                    noise.quantum.map_or(String::new(), |q| format!(
                        ", quantised in steps of {}",
                        number(q)
                    ))
                ),
            );
        }
        row(
            &mut t,
            "duration errors (relative)",
            or_dash(l.duration_errors.as_ref(), |d| {
                d.iter().map(|&e| number(e)).collect::<Vec<_>>().join(", ")
            }),
        );
        row(
            &mut t,
            "κ and measured decay rate (per model unit)",
            format!(
                "{}, {}",
                or_dash(tm.kappa, number),
                or_dash(tm.measured_decay_rate, number)
            ),
        );
        row(
            &mut t,
            "max |γ − α| at the end; periods until < 1e-3",
            format!(
                "{}; {}",
                number(tm.max_gamma_error),
                or_dash(tm.periods_to_1e_3, number)
            ),
        );
    }
    for (label, value) in &s.backend_report {
        row(&mut t, label, value.clone());
    }
    if let Some(r) = &s.recording {
        row(&mut t, "recording", format!("{} — {}", r.file, r.why));
    }
    let mut html = format!(
        "<!doctype html><html><head><meta charset=\"utf-8\"><meta name=\"viewport\" content=\"width=device-width\"><title>mimic: {}</title><style>body{{font-family:sans-serif;max-width:1150px;margin:2em auto;padding:0 1em;color:#222}}table{{border-collapse:collapse;width:100%;table-layout:fixed}}th,td{{text-align:left;padding:4px 10px;border-bottom:1px solid #ddd;vertical-align:top;overflow-wrap:anywhere}}th{{width:18em}}figure{{margin:2em 0}}figure img{{max-width:100%;height:auto;display:block}}figcaption{{margin-top:.5em;color:#444}}</style></head><body><h1>mimic run: {}</h1><table>{t}</table>",
        escape(&s.config.path),
        escape(&s.config.path)
    );
    for (name, svg) in pictures {
        let given = captions
            .iter()
            .find(|(f, _)| f == name)
            .map(|(_, c)| c.as_str());
        let text = given.or_else(|| caption(name)).unwrap_or("");
        let _ = write!(
            html,
            "<figure><img src=\"data:image/svg+xml;base64,{}\" alt=\"{}\"><figcaption><b><code>{}</code></b>{}{}</figcaption></figure>",
            base64(svg.as_bytes()),
            escape(name),
            escape(name),
            if text.is_empty() { "" } else { ". " },
            caption_html(text)
        );
    }
    // Sounds by reference, not inline: seconds of audio would make the page megabytes; the
    // page plays them where it lies, beside them in the run's folder.
    for name in sounds {
        let _ = write!(
            html,
            "<figure class=\"sound\"><audio controls preload=\"none\" src=\"{}\"></audio><figcaption><b><code>{}</code></b>. {}</figcaption></figure>",
            escape(name),
            escape(name),
            caption_html(sound_caption(name))
        );
    }
    let _ = writeln!(
        html,
        "<p>Numbers in full: summary.json; data: {} beside this page.</p><p>The method: {}.</p></body></html>",
        escape(&data_files(&s.files)),
        escape(PAPER)
    );
    html
}

/// The data files a run wrote, as the page names them: "the CSV files", "the CSV and WAV
/// files", "the CSV, MID and WAV files" — only the kinds that are there.
fn data_files(files: &[String]) -> String {
    let mut kinds: Vec<String> = files
        .iter()
        .filter_map(|f| f.rsplit_once('.').map(|(_, ext)| ext.to_ascii_uppercase()))
        .filter(|ext| !matches!(ext.as_str(), "SVG" | "HTML" | "JSON" | "TOML" | "TXT"))
        .collect();
    kinds.sort();
    kinds.dedup();
    match kinds.as_slice() {
        [] => "no data files".into(),
        [one] => format!("the {one} files"),
        [rest @ .., last] => format!("the {} and {last} files", rest.join(", ")),
    }
}

/// What a sound on the page is: the run's own files by name, anything else (a link out of
/// the run's folder) the recording the teacher was heard in.
fn sound_caption(name: &str) -> &'static str {
    match name {
        "teacher.wav" => {
            "The teacher's sound as the run made it (for a recording: the teacher re-made from the cycle heard in it, at the durations heard — not the recording itself, which follows)."
        }
        "learner.wav" => {
            "The learner's sound: what it plays with its own network y(t) over the run."
        }
        "learner_converged.wav" => {
            "The learner's sound once it converged: its learned pattern alone."
        }
        _ if name.contains('/') => {
            "The recording the teacher was heard in, as it was given (played from where it lies, relative to this page)."
        }
        _ => "",
    }
}

/// A caption as HTML: escaped, `code` in backticks set as code, and a subscript written `_j`
/// after a letter, digit, `‖`, `)` or `]` (one letter or digit, or a run in braces: `α_j`,
/// `T_{12}`, `‖x‖_2`) set as a subscript.
fn caption_html(text: &str) -> String {
    let mut out = String::with_capacity(text.len() + 16);
    let mut code = false;
    let mut chars = text.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '`' => {
                out.push_str(if code { "</code>" } else { "<code>" });
                code = !code;
            }
            '_' if !code
                && out
                    .chars()
                    .last()
                    .is_some_and(|p| p.is_alphanumeric() || "‖)]".contains(p)) =>
            {
                let sub: String = if chars.peek() == Some(&'{') {
                    chars.next();
                    chars.by_ref().take_while(|&c| c != '}').collect()
                } else {
                    chars.next_if(|c| c.is_alphanumeric()).into_iter().collect()
                };
                if sub.is_empty() {
                    out.push('_');
                } else {
                    let _ = write!(out, "<sub>{}</sub>", escape(&sub));
                }
            }
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            other => out.push(other),
        }
    }
    if code {
        out.push_str("</code>");
    }
    out
}

/// Standard base64 with padding (RFC 4648).
fn base64(bytes: &[u8]) -> String {
    const TABLE: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let b = [
            chunk[0],
            chunk.get(1).copied().unwrap_or(0),
            chunk.get(2).copied().unwrap_or(0),
        ];
        let v = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        for k in 0..4 {
            if k <= chunk.len() {
                out.push(TABLE[((v >> (18 - 6 * k)) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    #[test]
    fn captions_render_code_and_subscripts_and_leave_no_markup() {
        assert_eq!(
            super::caption_html("`mimic durations`: α_j, T_{12} < 1"),
            "<code>mimic durations</code>: α<sub>j</sub>, T<sub>12</sub> &lt; 1"
        );
        for file in [
            "activity.svg",
            "network.svg",
            "durations.svg",
            "learning.svg",
            "graph.svg",
            "seen.svg",
        ] {
            let html = super::caption_html(super::caption(file).unwrap());
            let outside_code: String = html
                .split("<code>")
                .map(|part| part.split_once("</code>").map_or(part, |(_, rest)| rest))
                .collect();
            assert!(!outside_code.contains('`'), "{file}: {html}");
            let raw_sub = outside_code
                .as_bytes()
                .windows(2)
                .any(|w| w[0] == b'_' && w[1].is_ascii_alphanumeric());
            assert!(!raw_sub, "{file}: a raw subscript in {html}");
        }
    }

    use super::*;

    #[test]
    fn base64_matches_the_rfc_vectors() {
        for (plain, coded) in [
            ("", ""),
            ("f", "Zg=="),
            ("fo", "Zm8="),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg=="),
            ("fooba", "Zm9vYmE="),
            ("foobar", "Zm9vYmFy"),
        ] {
            assert_eq!(base64(plain.as_bytes()), coded);
        }
    }

    #[test]
    fn numbers_read_as_numbers() {
        assert_eq!(number(0.004971234), "0.004971");
        assert_eq!(number(0.0004971234), "4.971e-4");
        assert_eq!(number(5.0), "5");
        assert_eq!(number(12.25), "12.25");
        assert_eq!(number(0.0), "0");
        assert_eq!(number(-0.0), "0");
        assert_eq!(number(f64::NAN), "NaN");
        assert_eq!(or_dash(None::<f64>, number), "—");
    }
}

/// The examples of this module's items, run as tests (the module is private, so
/// rustdoc cannot run them).
#[cfg(test)]
mod examples {
    #[test]
    fn example_caption() {
        assert!(
            crate::report::caption("graph.svg")
                .unwrap()
                .contains("Fig. 4")
        );
        assert_eq!(crate::report::caption("led.svg"), None);
    }
}
