//! `learned.toml`: what a learner learned, as a config whose teacher it is — the learned order,
//! α = the learned γ, the run's ε and time scale, the original `[backend]` table — so that
//! `mimic render learned.toml` plays the learned pattern, and a user can swap the motifs (other
//! sounds, other manoeuvres) and render it again.

use crate::config::Config;
use crate::summary::LearnerSummary;
use std::path::Path;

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
) -> Result<String, String> {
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
) -> Result<String, String> {
    learned_toml(cfg, &learner.order, &learner.alpha, time_scale_s)
}
