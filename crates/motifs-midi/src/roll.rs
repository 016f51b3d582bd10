//! Piano rolls (SVG): notes as bars of pitch against time, coloured by motif, over a stripe
//! of the motifs in time and a legend naming each motif's notes.

use crate::config::{MidiConfig, note_name};
use crate::device::Played;
use crate::smf::Note;
use engine::plot::{color, escape, tick_label, ticks};
use engine::plugin::Segment;
use std::fmt::Write;

const WIDTH: f64 = 1100.0;
const PANEL: f64 = 230.0;
const LEFT: f64 = 70.0;
const RIGHT: f64 = 20.0;

/// A bar of the roll: (start s, end s, key, motif or `None`).
type Bar = (f64, f64, u8, Option<usize>);

/// `roll.svg`: the teacher's performance (A) and the learner's (B), with the instant the
/// learner converged marked; `remade_from` names the recording a re-made teacher plays.
pub fn roll_svg(
    teacher: &[Played],
    learner: Option<&[Played]>,
    cfg: &MidiConfig,
    converged_at_s: Option<f64>,
    remade_from: Option<&str>,
) -> String {
    let bars = |played: &[Played]| -> Vec<Bar> {
        played
            .iter()
            .flat_map(|p| {
                cfg.motifs[p.motif]
                    .notes
                    .iter()
                    .map(move |&k| (p.start_s, p.end_s, k, Some(p.motif)))
            })
            .collect()
    };
    let stripe = |played: &[Played]| -> Vec<Segment> {
        played
            .iter()
            .map(|p| Segment {
                motif: p.motif,
                start_s: p.start_s,
                end_s: p.end_s,
            })
            .collect()
    };
    let title = match remade_from {
        Some(file) => format!("A  teacher's notes (re-made from {file})"),
        None => "A  teacher's notes".to_string(),
    };
    let mut panels = vec![(title, bars(teacher), stripe(teacher))];
    if let Some(l) = learner {
        panels.push(("B  learner's notes".to_string(), bars(l), stripe(l)));
    }
    figure(&panels, cfg, converged_at_s)
}

/// `seen.svg` of a MIDI file: its notes coloured by the motif each was matched to.
pub fn seen_svg(notes: &[Note], segments: &[Segment], cfg: &MidiConfig) -> String {
    let bars: Vec<Bar> = notes
        .iter()
        .map(|n| {
            // The stretch the note sounds in most: a chord's first note may be struck a
            // little before its stretch begins.
            let mid = 0.5 * (n.start_s + n.end_s);
            let motif = segments
                .get(segments.partition_point(|s| s.end_s <= mid))
                .filter(|s| s.start_s <= mid)
                .map(|s| s.motif)
                .filter(|&m| cfg.motifs[m].notes.contains(&n.key));
            (n.start_s, n.end_s, n.key, motif)
        })
        .collect();
    figure(
        &[(
            "The MIDI file's notes, with the motifs found in them".into(),
            bars,
            segments.to_vec(),
        )],
        cfg,
        None,
    )
}

fn figure(
    panels: &[(String, Vec<Bar>, Vec<Segment>)],
    cfg: &MidiConfig,
    mark: Option<f64>,
) -> String {
    let n = cfg.motifs.len();
    let legend_h = 22.0 * n.div_ceil(4) as f64;
    let height = 20.0 + panels.len() as f64 * (PANEL + 70.0) + legend_h;
    let mut svg = format!(
        r##"<svg xmlns="http://www.w3.org/2000/svg" width="{WIDTH}" height="{height:.0}" viewBox="0 0 {WIDTH} {height:.0}" font-family="sans-serif"><rect width="100%" height="100%" fill="white"/>"##
    );
    let end = panels
        .iter()
        .flat_map(|p| p.1.iter().map(|b| b.1))
        .fold(0.0f64, f64::max)
        .max(1e-3);
    let keys = panels.iter().flat_map(|p| p.1.iter().map(|b| b.2));
    let (lo, hi) = keys.fold((127u8, 0u8), |(a, b), k| (a.min(k), b.max(k)));
    let (lo, hi) = (f64::from(lo.min(hi)) - 1.5, f64::from(hi.max(lo)) + 1.5);
    for (k, (title, bars, stripe)) in panels.iter().enumerate() {
        let (x, y, w, h) = (
            LEFT,
            30.0 + k as f64 * (PANEL + 70.0),
            WIDTH - LEFT - RIGHT,
            PANEL,
        );
        let px = |t: f64| x + w * t / end;
        let py = |key: f64| y + h * (hi - key) / (hi - lo);
        let _ = write!(
            svg,
            r##"<text x="{x}" y="{:.1}" font-size="14" font-weight="bold">{}</text><rect x="{x}" y="{y}" width="{w}" height="{h}" fill="none" stroke="#888"/>"##,
            y - 8.0,
            escape(title)
        );
        // Pitch axis: every C, and the lowest and highest key.
        let (first, last) = ((lo + 1.5) as u8, (hi - 1.5) as u8);
        let step = if last - first > 24 { 12 } else { 1 };
        for key in (first..=last).filter(|k| step == 1 || k % 12 == 0 || *k == first || *k == last)
        {
            let yk = py(f64::from(key));
            let _ = write!(
                svg,
                r##"<line x1="{x}" y1="{yk:.1}" x2="{:.1}" y2="{yk:.1}" stroke="#eee"/><text x="{:.1}" y="{:.1}" font-size="10" text-anchor="end">{} ({key})</text>"##,
                x + w,
                x - 4.0,
                yk + 3.5,
                note_name(key)
            );
        }
        let bar_h = (0.8 * h / (hi - lo)).min(14.0);
        for &(s, e, key, motif) in bars {
            let fill = motif.map_or("#bbb".to_string(), |m| color(m, n));
            let _ = write!(
                svg,
                r##"<rect x="{:.2}" y="{:.2}" width="{:.2}" height="{bar_h:.2}" fill="{fill}" fill-opacity="0.85"/>"##,
                px(s),
                py(f64::from(key)) - bar_h / 2.0,
                (px(e) - px(s)).max(0.5)
            );
        }
        // The motifs in time, and the time axis under them.
        let sy = y + h + 6.0;
        for seg in stripe {
            let _ = write!(
                svg,
                r##"<rect x="{:.2}" y="{sy:.1}" width="{:.2}" height="12" fill="{}"/>"##,
                px(seg.start_s),
                (px(seg.end_s) - px(seg.start_s)).max(0.5),
                color(seg.motif, n)
            );
        }
        for t in ticks(0.0, end, 10) {
            let _ = write!(
                svg,
                r##"<line x1="{0:.1}" y1="{1:.1}" x2="{0:.1}" y2="{2:.1}" stroke="#444"/><text x="{0:.1}" y="{3:.1}" font-size="11" text-anchor="middle">{4}</text>"##,
                px(t),
                sy + 14.0,
                sy + 19.0,
                sy + 31.0,
                tick_label(t)
            );
        }
        let _ = write!(
            svg,
            r##"<text x="{:.1}" y="{:.1}" font-size="12" text-anchor="middle">time (s)</text><text x="14" y="{:.1}" font-size="12" text-anchor="middle" transform="rotate(-90 14 {:.1})">MIDI note</text>"##,
            x + w / 2.0,
            sy + 46.0,
            y + h / 2.0,
            y + h / 2.0
        );
        if let Some(t) = mark.filter(|&t| t < end) {
            let _ = write!(
                svg,
                r##"<line x1="{0:.1}" y1="{y}" x2="{0:.1}" y2="{1:.1}" stroke="#000" stroke-dasharray="5 4"/><text x="{2:.1}" y="{3:.1}" font-size="11">learner converged</text>"##,
                px(t),
                y + h,
                px(t) + 4.0,
                y + 12.0
            );
        }
    }
    // Legend: each motif's colour, number, name and notes.
    let ly = height - legend_h;
    for (j, m) in cfg.motifs.iter().enumerate() {
        let (lx, row) = (LEFT + 260.0 * (j % 4) as f64, ly + 22.0 * (j / 4) as f64);
        let notes: Vec<String> = m.notes.iter().map(u8::to_string).collect();
        let _ = write!(
            svg,
            r##"<rect x="{lx:.1}" y="{row:.1}" width="14" height="12" fill="{}"/><text x="{:.1}" y="{:.1}" font-size="12">motif {}: {} [{}]</text>"##,
            color(j, n),
            lx + 20.0,
            row + 11.0,
            j + 1,
            escape(&m.name),
            notes.join(", ")
        );
    }
    svg.push_str("</svg>");
    svg
}
