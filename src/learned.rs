//! `learned.toml`: what a learner learned, as a config whose teacher it is — the learned order,
//! α = the learned γ, the run's ε and time scale, the original `[backend]` table — so that
//! `mimic render learned.toml` plays the learned pattern, and a user can swap the motifs (other
//! sounds, other manoeuvres) and render it again.

use crate::config::{Config, TeacherConfig, TeacherInput, TeacherRhythm};
use crate::error::{MimicError, Result};
use crate::registry::Registry;
use crate::summary::LearnerSummary;
use std::path::{Path, PathBuf};

/// Why a run's learner has no `learned.toml`, or its text.
///
/// ```
/// let cfg = mimic::config::Config::parse("p.toml".as_ref(),
///     "[teacher]\norder = [1, 3, 2]\nalpha = [0.2, 0.6, 0.8]\n").unwrap();
/// let text = mimic::learned::learned_toml(&cfg, &[1, 3, 2], &[0.2, 0.6, 0.8], 1.0).unwrap();
/// let again = mimic::config::Config::parse("learned.toml".as_ref(), &text).unwrap();
/// assert_eq!(again.epsilon, cfg.epsilon);
/// ```
///
/// # Errors
/// A wiring that is not one cycle (the learner had not finished rewiring) or a γ outside
/// (0, 1) (no WLC teacher has it): then there is no pattern to render, and the words say why.
pub fn learned_toml(
    cfg: &Config,
    order: &[usize],
    gamma: &[f64],
    time_scale_s: f64,
) -> std::result::Result<String, String> {
    let n = gamma.len();
    let mut seen = vec![false; n];
    let one_cycle = order.len() == n
        && order
            .iter()
            .all(|&m| m >= 1 && m <= n && !std::mem::replace(&mut seen[m - 1], true));
    if !one_cycle {
        return Err(format!(
            "the learner's wiring {} is not one cycle through all {n} motifs yet",
            crate::summary::order_text(order)
        ));
    }
    if let Some((j, g)) = gamma
        .iter()
        .enumerate()
        .find(|(_, g)| !(**g > 0.0 && **g < 1.0))
    {
        return Err(format!(
            "the learned γ{} = {g} is outside (0, 1), where no WLC teacher cycles",
            j + 1
        ));
    }
    let number = |v: f64| format!("{v:?}");
    let list = |v: &[String]| v.join(", ");
    let mut text = format!(
        "# What the learner of {} learned (mimic {}). Render it with\n#   mimic render learned.toml\n# The teacher is the learned wiring, α = the learned couplings (summary: learner.alpha); [backend] is the original's (edit its\n# motifs to render the same pattern with other sounds or manoeuvres).\n\n[network]\nepsilon = {}\ntime_scale_s = {}\n\n[teacher]\norder = [{}]\nalpha = [{}]\n\n[run]\nperiods = {}\n",
        cfg.path.display(),
        env!("CARGO_PKG_VERSION"),
        number(cfg.epsilon),
        number(time_scale_s),
        list(&order.iter().map(|m| m.to_string()).collect::<Vec<_>>()),
        list(&gamma.iter().map(|&g| number(g)).collect::<Vec<_>>()),
        cfg.run.periods
    );
    if let Some(backend) = backend_table(cfg) {
        text.push('\n');
        text.push_str(&backend);
    }
    Ok(text)
}

/// The config's `[backend]` table as TOML, with each relative path that names a file beside the
/// config made absolute (`learned.toml` lives in the output folder, not beside the config).
fn backend_table(cfg: &Config) -> Option<String> {
    let mut doc: toml::Table = toml::from_str(&cfg.source).ok()?;
    let mut backend = doc.remove("backend")?;
    let base = cfg.path.parent().unwrap_or(Path::new("."));
    absolute_paths(&mut backend, base);
    let mut out = toml::Table::new();
    out.insert("backend".into(), backend);
    toml::to_string(&out).ok()
}

fn absolute_paths(value: &mut toml::Value, base: &Path) {
    match value {
        toml::Value::String(s) => {
            let p = Path::new(s.as_str());
            if p.is_relative()
                && base.join(p).is_file()
                && let Ok(abs) = std::fs::canonicalize(base.join(p))
            {
                *s = abs.display().to_string();
            }
        }
        toml::Value::Array(items) => items.iter_mut().for_each(|v| absolute_paths(v, base)),
        toml::Value::Table(t) => t.iter_mut().for_each(|(_, v)| absolute_paths(v, base)),
        _ => {}
    }
}

/// The learner summary's order and γ, as [`learned_toml`] wants them.
pub fn of_summary(
    cfg: &Config,
    learner: &LearnerSummary,
    time_scale_s: f64,
) -> std::result::Result<String, String> {
    learned_toml(cfg, &learner.order, &learner.alpha, time_scale_s)
}

/// The config a run's learner learned: the run's own config (echoed in its `summary.json`)
/// with the learned order, the learned γ as α and the run's time scale.
///
/// ```
/// let dir = std::env::temp_dir().join("mimic-doc-learned");
/// std::fs::create_dir_all(&dir).unwrap();
/// std::fs::write(dir.join("summary.json"), "{}").unwrap();
/// let err = mimic::learned::learned_config(&dir, &mimic::Registry::default()).unwrap_err();
/// assert!(err.to_string().contains("no config.text"), "{err}");
/// ```
///
/// # Errors
/// A `summary.json` that cannot be read or is not a learner's run.
pub fn learned_config(dir: &Path, registry: &Registry) -> Result<Config> {
    let file = dir.join("summary.json");
    let bad = |message: String| MimicError::Flag {
        flag: "--learned",
        message: format!("{}: {message}", file.display()),
    };
    let text = engine::input::read_text(&file, engine::input::TABLE_BYTES).map_err(bad)?;
    let s: serde_json::Value = serde_json::from_str(&text).map_err(|e| bad(e.to_string()))?;
    let field = |v: &serde_json::Value, what: &str| -> Result<Vec<f64>> {
        v.as_array()
            .and_then(|a| a.iter().map(serde_json::Value::as_f64).collect())
            .ok_or_else(|| bad(format!("no {what} (a run with a learner writes it)")))
    };
    let source = s["config"]["text"]
        .as_str()
        .ok_or_else(|| bad("no config.text".into()))?;
    let path = PathBuf::from(s["config"]["path"].as_str().unwrap_or("learned.toml"));
    let mut cfg = Config::parse_with(&path, source, registry)?;
    let numbers = field(&s["learner"]["order"], "learner.order")?;
    if let Some(bad_number) = numbers
        .iter()
        .find(|v| !(v.fract() == 0.0 && **v >= 1.0 && **v <= 1e9))
    {
        return Err(bad(format!(
            "learner.order holds {bad_number}: not a motif number (a whole number 1..=n)"
        )));
    }
    let order: Vec<i64> = numbers.iter().map(|&v| v as i64).collect();
    let gamma = field(&s["learner"]["gamma"], "learner.gamma")?;
    let pathway = wlc::Pathway::from_order(&order)
        .and_then(wlc::Pathway::require_hamiltonian)
        .map_err(|e| bad(format!("the learned order {order:?}: {e}")))?;
    let alpha = wlc::Couplings::teacher(gamma.clone()).map_err(|e| {
        bad(format!(
            "the learned γ {gamma:?} is no runnable network ({e}): the learner had not converged"
        ))
    })?;
    cfg.teacher = TeacherInput::Given(TeacherConfig {
        order: order.iter().map(|&j| j as usize).collect(),
        pathway,
        rhythm: TeacherRhythm::Alpha(alpha),
    });
    cfg.time_scale_s = s["network"]["time_scale_s"].as_f64().or(cfg.time_scale_s);
    Ok(cfg)
}
