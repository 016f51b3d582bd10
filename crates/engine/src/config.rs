//! Reading config tables with located errors: every message names the file, line, column and
//! dotted key, the value and what is allowed. Shared by the generic config sections and by
//! each backend plug-in's `[backend]` table.

use serde::de::DeserializeOwned;
use std::ops::Range;
use std::path::{Path, PathBuf};
use toml::Spanned;
use toml::de::{DeTable, DeValue};

/// Where in a config file something is.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Location {
    /// The file.
    pub file: PathBuf,
    /// 1-based line.
    pub line: usize,
    /// 1-based column.
    pub column: usize,
}

impl std::fmt::Display for Location {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}:{}:{}", self.file.display(), self.line, self.column)
    }
}

/// A config that cannot be used, and where.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ConfigError {
    /// A value that is wrong.
    #[error("{location}: {key}: {message}")]
    Value {
        /// Where.
        location: Location,
        /// The dotted key, e.g. `backend.motifs[2].hz`.
        key: String,
        /// What is wrong and what is allowed.
        message: String,
    },
    /// Text that is not TOML of the expected shape (syntax, types).
    #[error("{location}: {message}")]
    Syntax {
        /// Where.
        location: Location,
        /// The parser's message.
        message: String,
    },
}

/// Result of reading a config.
pub type Result<T> = std::result::Result<T, ConfigError>;

/// A config file's text, to turn byte offsets into located errors.
///
/// ```
/// let src = engine::config::Source::new("c.toml".as_ref(), "[a]\nb = 1\n");
/// let e = src.error::<()>(8..9, "a.b", "1 is out of range").unwrap_err();
/// assert_eq!(e.to_string(), "c.toml:2:5: a.b: 1 is out of range");
/// ```
#[derive(Debug, Clone, Copy)]
pub struct Source<'a> {
    /// The file.
    pub path: &'a Path,
    /// Its text.
    pub text: &'a str,
}

impl<'a> Source<'a> {
    /// The text of `path`.
    pub fn new(path: &'a Path, text: &'a str) -> Self {
        Self { path, text }
    }

    /// Line and column of a byte offset.
    pub fn locate(&self, offset: usize) -> Location {
        let before = &self.text[..offset.min(self.text.len())];
        let line = before.matches('\n').count() + 1;
        let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
        Location {
            file: self.path.to_path_buf(),
            line,
            column,
        }
    }

    /// A located value error.
    ///
    /// # Errors
    /// Always: that is its job.
    pub fn error<T>(
        &self,
        span: Range<usize>,
        key: impl Into<String>,
        message: impl Into<String>,
    ) -> Result<T> {
        Err(ConfigError::Value {
            location: self.locate(span.start),
            key: key.into(),
            message: message.into(),
        })
    }

    /// A parser error, located and worded for a person: the dotted key it is at, what was
    /// expected and what was found (`network.epsilon: expected a number (1e-12 ≤ ε < 0.5), got the
    /// string "small"`), no internal type names. `hints` gives the allowed values of keys.
    pub fn syntax(&self, e: &toml::de::Error) -> ConfigError {
        self.syntax_with(e, &[])
    }

    /// [`Source::syntax`] with `(key, allowed)` hints for the message.
    pub fn syntax_with(&self, e: &toml::de::Error, hints: &[(&str, &str)]) -> ConfigError {
        let offset = e.span().map_or(0, |s| s.start);
        let location = self.locate(offset);
        let raw = e.message().trim();
        let duplicate = raw.starts_with("duplicate key");
        let found_key = if duplicate {
            key_by_text(self.text, offset)
        } else {
            key_at(self.text, offset)
        };
        let Some(mut key) = found_key else {
            return ConfigError::Syntax {
                location,
                message: raw.to_string(),
            };
        };
        if let Some(field) = raw
            .strip_prefix("missing field `")
            .and_then(|r| r.strip_suffix('`'))
        {
            return ConfigError::Value {
                location,
                key: format!("{key}.{field}"),
                message: "missing".into(),
            };
        }
        if duplicate && key.starts_with('[') {
            return ConfigError::Value {
                location,
                key: key.trim_matches(|c| c == '[' || c == ']').to_string(),
                message: "the table is given twice: each table once".into(),
            };
        }
        if duplicate {
            key = key.replace("..", ".");
        }
        // `teacher.alpha[2]` takes the hint of `teacher.alpha`.
        let base = key.split('[').next().unwrap_or(&key);
        let hint = hints
            .iter()
            .find(|(k, _)| *k == base)
            .map(|(_, h)| format!(" ({h})"))
            .unwrap_or_default();
        // What the value looks like in the text: a date-time and an array of tables reach
        // serde as tables.
        let written = e.span().and_then(|s| self.text.get(s)).unwrap_or("").trim();
        let datetime = written.len() >= 8
            && written.as_bytes()[0].is_ascii_digit()
            && written
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || "-:.+ ".contains(c))
            && (written.contains(':') || written.matches('-').count() >= 2);
        let line = self.text[offset.min(self.text.len())..]
            .lines()
            .next()
            .unwrap_or("")
            .trim_start();
        let message = if line.starts_with("[[") {
            let table = key.split('[').next().unwrap_or(&key).to_string();
            key.clone_from(&table);
            format!(
                "[[{table}]] is an array of tables; {table} is one table: write [{table}] (once){hint}"
            )
        } else if let Some(rest) = raw.strip_prefix("invalid type: ") {
            match rest.split_once(", expected ") {
                Some((got, want)) => {
                    let got = if datetime && found(got) == "a table" {
                        format!("the date-time {written}")
                    } else {
                        found(got)
                    };
                    format!("expected {}{hint}, got {got}", expected(want))
                }
                None => raw.to_string(),
            }
        } else if raw.starts_with("duplicate key") {
            "given twice: each key once".to_string()
        } else if let Some(rest) = raw.strip_prefix("unknown field ") {
            let allowed = rest
                .split_once("expected one of ")
                .or_else(|| rest.split_once("expected "))
                .map_or(String::new(), |(_, a)| {
                    format!(": allowed {}", a.replace('`', "").replace(" or ", ", "))
                });
            let table = key
                .rsplit_once('.')
                .map_or("the top level".into(), |(t, _)| format!("[{t}]"));
            format!("not a key of {table}{allowed}")
        } else if let Some(rest) = raw.strip_prefix("invalid value: ") {
            match rest.split_once(", expected ") {
                Some((got, want)) => {
                    format!("expected {}{hint}, got {}", expected(want), found(got))
                }
                None => raw.to_string(),
            }
        } else {
            raw.to_string()
        };
        ConfigError::Value {
            location,
            key,
            message,
        }
    }

    /// A path written in the config, relative to the config's folder.
    pub fn resolve(&self, written: &str) -> PathBuf {
        self.path.parent().unwrap_or(Path::new(".")).join(written)
    }

    /// An optional number that must satisfy `ok`, else `default`.
    ///
    /// # Errors
    /// A value outside `allowed`.
    pub fn scalar(
        &self,
        key: &str,
        v: &Option<Spanned<f64>>,
        default: f64,
        ok: impl Fn(f64) -> bool,
        allowed: &str,
    ) -> Result<f64> {
        match v {
            None => Ok(default),
            Some(s) => {
                let x = *s.get_ref();
                if ok(x) {
                    Ok(x)
                } else {
                    self.error(
                        s.span(),
                        key,
                        format!(
                            "{} is out of range: allowed {allowed}",
                            crate::output::number(x)
                        ),
                    )
                }
            }
        }
    }

    /// An optional whole number in `allowed`, else `default` (TOML integers: `velocity = 100`;
    /// `100.0` is refused as not an integer by the deserializer, located).
    ///
    /// ```
    /// use engine::config::Source;
    /// let text = "[backend]\nvelocity = 300\n";
    /// #[derive(serde::Deserialize)]
    /// struct B { velocity: Option<toml::Spanned<i64>> }
    /// #[derive(serde::Deserialize)]
    /// struct C { backend: B }
    /// let c: C = toml::from_str(text).unwrap();
    /// let src = Source::new("c.toml".as_ref(), text);
    /// let e = src.integer("backend.velocity", &c.backend.velocity, 100, 1..=127).unwrap_err();
    /// assert_eq!(e.to_string(), "c.toml:2:12: backend.velocity: 300 is out of range: allowed 1 to 127");
    /// assert_eq!(src.integer("backend.program", &None, 0, 0..=127).unwrap(), 0);
    /// ```
    ///
    /// # Errors
    /// A value outside `allowed`.
    pub fn integer(
        &self,
        key: &str,
        v: &Option<Spanned<i64>>,
        default: i64,
        allowed: std::ops::RangeInclusive<i64>,
    ) -> Result<i64> {
        match v {
            None => Ok(default),
            Some(s) => self.in_range(key, s, &allowed),
        }
    }

    /// A list of whole numbers, each in `allowed`, with between `min_len` and `max_len`
    /// entries (`notes = [60, 64, 67]`).
    ///
    /// # Errors
    /// A list too short or too long, or an entry outside `allowed` (named by its index).
    pub fn integers(
        &self,
        key: &str,
        list: &Spanned<Vec<Spanned<i64>>>,
        len: std::ops::RangeInclusive<usize>,
        allowed: std::ops::RangeInclusive<i64>,
    ) -> Result<Vec<i64>> {
        let values = list.get_ref();
        if !len.contains(&values.len()) {
            return self.error(
                list.span(),
                key,
                format!(
                    "has {} entries: allowed {} to {}",
                    values.len(),
                    len.start(),
                    len.end()
                ),
            );
        }
        values
            .iter()
            .enumerate()
            .map(|(j, v)| self.in_range(&format!("{key}[{j}]"), v, &allowed))
            .collect()
    }

    fn in_range(
        &self,
        key: &str,
        v: &Spanned<i64>,
        allowed: &std::ops::RangeInclusive<i64>,
    ) -> Result<i64> {
        let x = *v.get_ref();
        if allowed.contains(&x) {
            Ok(x)
        } else {
            self.error(
                v.span(),
                key,
                format!(
                    "{x} is out of range: allowed {} to {}",
                    allowed.start(),
                    allowed.end()
                ),
            )
        }
    }

    /// A per-motif list: exactly `n` entries, each satisfying `ok`.
    ///
    /// # Errors
    /// The wrong length, or an entry outside `allowed`.
    pub fn list(
        &self,
        key: &str,
        list: &Spanned<Vec<Spanned<f64>>>,
        n: usize,
        ok: impl Fn(f64) -> bool,
        allowed: &str,
    ) -> Result<Vec<f64>> {
        let values = list.get_ref();
        if values.len() != n {
            return self.error(
                list.span(),
                key,
                format!(
                    "has {} entries but the order has {n} motifs (one value per motif, motif 1 first)",
                    values.len()
                ),
            );
        }
        for (j, v) in values.iter().enumerate() {
            if !ok(*v.get_ref()) {
                return self.error(
                    v.span(),
                    format!("{key}[{j}]"),
                    format!(
                        "{} is out of range: allowed {allowed}",
                        crate::output::number(*v.get_ref())
                    ),
                );
            }
        }
        Ok(values.iter().map(|v| *v.get_ref()).collect())
    }

    /// One of a few words, else the first choice when absent.
    ///
    /// # Errors
    /// A word that is not among `choices`; `what` names the kind of word in the message.
    pub fn choice<'c>(
        &self,
        key: &str,
        v: &Option<Spanned<String>>,
        choices: &[&'c str],
        what: &str,
        fallback: Range<usize>,
    ) -> Result<&'c str> {
        match v {
            None => Ok(choices[0]),
            Some(s) => match choices.iter().find(|c| **c == s.get_ref().as_str()) {
                Some(c) => Ok(c),
                None => {
                    let allowed: Vec<String> = choices.iter().map(|c| format!("{c:?}")).collect();
                    let span = if s.span().is_empty() {
                        fallback
                    } else {
                        s.span()
                    };
                    self.error(
                        span,
                        key,
                        format!(
                            "{:?} is not a {what}: allowed {}",
                            s.get_ref(),
                            allowed.join(", ")
                        ),
                    )
                }
            },
        }
    }
}

/// The dotted key written at `offset` (for keys the parser drops, like a repeated one): the
/// key's name there and the last `[table]` header above it.
fn key_by_text(text: &str, offset: usize) -> Option<String> {
    let start = text[..offset.min(text.len())]
        .rfind('\n')
        .map_or(0, |i| i + 1);
    let line = text[start..].lines().next()?;
    if line.trim_start().starts_with('[') {
        // A table header given twice (its comment left out).
        return Some(line.split('#').next().unwrap_or("").trim().to_string());
    }
    let name = line.split('=').next()?.trim();
    if name.is_empty() {
        return None;
    }
    let header = text[..start]
        .lines()
        .rev()
        .map(str::trim)
        .find(|l| l.starts_with('['))
        .map(|l| l.trim_matches(|c| c == '[' || c == ']').trim().to_string());
    Some(match header {
        Some(h) if !h.is_empty() => format!("{h}.{name}"),
        _ => name.to_string(),
    })
}

/// Where the value of a dotted key (`network.epsilon`, `teacher.durations_s`) is written in a
/// TOML text: the byte offset of its value, found by its table header and key; `None` for a
/// key not written (a default) or in an array of tables.
///
/// ```
/// let text = "[network]\nepsilon = 0.1\n[teacher]\norder = [1, 3, 2]\n";
/// let at = engine::config::offset_of_key(text, "teacher.order").unwrap();
/// assert!(text[at..].starts_with("[1, 3, 2]"));
/// assert_eq!(engine::config::offset_of_key(text, "run.periods"), None);
/// ```
pub fn offset_of_key(text: &str, dotted: &str) -> Option<usize> {
    let (table, name) = dotted.rsplit_once('.').unwrap_or(("", dotted));
    let mut current = String::new();
    let mut offset = 0;
    for line in text.split_inclusive('\n') {
        let start = offset;
        offset += line.len();
        let body = line.split('#').next().unwrap_or("").trim();
        if body.starts_with("[[") {
            current = String::from("\u{0}"); // an array of tables: not searched
            continue;
        }
        if let Some(h) = body.strip_prefix('[') {
            current = h.trim_end_matches(']').trim().to_string();
            continue;
        }
        let Some((key, _)) = body.split_once('=') else {
            continue;
        };
        let key = key.trim().trim_matches('"');
        let here = (current == table && key == name)
            || (current.is_empty() && !table.is_empty() && key == dotted);
        if here {
            let eq = line.find('=')?;
            let value = line[eq + 1..].len() - line[eq + 1..].trim_start().len();
            return Some(start + eq + 1 + value);
        }
    }
    None
}

/// serde's name of an expected type, in words.
fn expected(want: &str) -> String {
    let w = want.trim();
    match w {
        "f64" | "f32" => "a number".into(),
        "i64" | "u64" | "i32" | "u32" | "usize" | "u8" => "an integer".into(),
        "a boolean" | "bool" => "true or false".into(),
        "a sequence" => "a list".into(),
        "a string" => "a string in quotes".into(),
        _ if w.starts_with("struct ") || w.starts_with("a map") || w == "map" => "a table".into(),
        _ if w.starts_with("an array of length") => w.replace("an array", "a list"),
        _ => w.into(),
    }
}

/// serde's description of what was found, in words.
fn found(got: &str) -> String {
    let g = got.trim();
    let value = |prefix: &str| {
        g.strip_prefix(prefix)
            .map(|v| v.trim_matches('`').to_string())
    };
    if let Some(v) = value("string ") {
        return format!("the string {v}");
    }
    if let Some(v) = value("integer ") {
        return format!("the integer {v}");
    }
    if let Some(v) = value("floating point ") {
        return format!("the number {v}");
    }
    if let Some(v) = value("boolean ") {
        return v;
    }
    match g {
        "sequence" => "a list".into(),
        "map" => "a table".into(),
        _ => g.into(),
    }
}

/// The dotted key whose value (or key) lies at byte `offset` of a TOML text, e.g.
/// `teacher.alpha[2]`.
///
/// ```
/// let text = "[teacher]\norder = [1, 3, 2]\nalpha = [0.2, \"x\", 0.8]\n";
/// assert_eq!(engine::config::key_at(text, text.find("\"x\"").unwrap()).as_deref(), Some("teacher.alpha[1]"));
/// ```
pub fn key_at(text: &str, offset: usize) -> Option<String> {
    let (doc, _) = DeTable::parse_recoverable(text);
    find_in_table(doc.get_ref(), "", offset)
}

/// Depth first: a key whose name or (non-table) value holds `offset`. Tables opened by a
/// `[header]` do not span their keys, so every table is searched.
fn find_in_table(table: &DeTable<'_>, path: &str, offset: usize) -> Option<String> {
    for (k, v) in table.iter() {
        let name: &str = k.get_ref();
        let here = if path.is_empty() {
            name.to_string()
        } else {
            format!("{path}.{name}")
        };
        if k.span().contains(&offset) {
            return Some(here);
        }
        if let Some(found) = find_in_value(v, &here, offset) {
            return Some(found);
        }
    }
    None
}

fn find_in_value(v: &Spanned<DeValue<'_>>, here: &str, offset: usize) -> Option<String> {
    match v.get_ref() {
        DeValue::Table(t) => find_in_table(t, here, offset)
            .or_else(|| v.span().contains(&offset).then(|| here.to_string())),
        DeValue::Array(items) => {
            for (j, item) in items.iter().enumerate() {
                if let Some(found) = find_in_value(item, &format!("{here}[{j}]"), offset) {
                    return Some(found);
                }
            }
            v.span().contains(&offset).then(|| here.to_string())
        }
        _ => (v.span().contains(&offset) || v.span().start == offset).then(|| here.to_string()),
    }
}

#[derive(serde::Deserialize)]
struct BackendOnly<T> {
    backend: Spanned<T>,
}

/// The `[backend]` table of a config, as a plug-in receives it.
#[derive(Debug, Clone, Copy)]
pub struct BackendTable<'a> {
    /// The whole config file.
    pub source: Source<'a>,
    /// The motifs the teacher's order has; `None` when the teacher is a recording and the
    /// backend's motif table says how many there are.
    pub motifs: Option<usize>,
}

impl BackendTable<'_> {
    /// Deserialize the `[backend]` table into the plug-in's own raw type (use `Spanned` fields
    /// to keep places for messages; the type must accept the `kind` key).
    ///
    /// # Errors
    /// TOML of the wrong shape, located.
    pub fn deserialize<T: DeserializeOwned>(&self) -> Result<Spanned<T>> {
        toml::from_str::<BackendOnly<T>>(self.source.text)
            .map(|d| d.backend)
            .map_err(|e| self.source.syntax(&e))
    }

    /// Reject keys of the table at `path` (dotted, e.g. `backend` or `backend.platform`) that
    /// are not in `allowed`, or of every table of the array at `path` (`backend.motifs`). Run
    /// it before [`BackendTable::deserialize`], so that a key of another kind is named with this
    /// kind's allowed keys rather than by serde. `what` names the table in the message
    /// ("a robot key", "a robot motif key").
    ///
    /// # Errors
    /// The first unknown key, located, with the allowed ones.
    pub fn allow_keys(&self, path: &str, allowed: &[&str], what: &str) -> Result<()> {
        let Ok(doc) = DeTable::parse(self.source.text) else {
            return Ok(()); // syntax errors are reported, located, by `deserialize`
        };
        let mut tables: Vec<(String, &DeTable<'_>)> = vec![(String::new(), doc.get_ref())];
        for part in path.split('.') {
            let mut next = Vec::new();
            for (prefix, table) in &tables {
                let key = if prefix.is_empty() {
                    part.to_string()
                } else {
                    format!("{prefix}.{part}")
                };
                match table.get(part).map(Spanned::get_ref) {
                    Some(DeValue::Table(t)) => next.push((key, t)),
                    Some(DeValue::Array(items)) => {
                        for (j, item) in items.iter().enumerate() {
                            if let DeValue::Table(t) = item.get_ref() {
                                next.push((format!("{key}[{j}]"), t));
                            }
                        }
                    }
                    _ => {}
                }
            }
            tables = next;
        }
        for (prefix, table) in tables {
            for (k, _) in table.iter() {
                let name: &str = k.get_ref();
                if !allowed.contains(&name) {
                    return self.source.error(
                        k.span(),
                        format!("{prefix}.{name}"),
                        format!("not {what}: allowed {}", allowed.join(", ")),
                    );
                }
            }
        }
        Ok(())
    }

    /// The `[[backend.motifs]]` table, which must be there with one entry per motif of the
    /// teacher; `who` names the backend in the message ("a robot", "audio").
    ///
    /// # Errors
    /// A missing table (located at `whole`), or one of another length.
    pub fn motif_table<'t, T>(
        &self,
        list: &'t Option<Spanned<Vec<T>>>,
        whole: Range<usize>,
        who: &str,
    ) -> Result<&'t [T]> {
        let Some(list) = list else {
            return self.source.error(
                whole,
                "backend.motifs",
                format!(
                    "missing: {who} needs one [[backend.motifs]] entry per motif ({})",
                    self.motifs.unwrap_or(0)
                ),
            );
        };
        self.check_motif_count("backend.motifs", list.span(), list.get_ref().len())?;
        Ok(list.get_ref())
    }

    /// The motif table's length must be the teacher's motif count.
    ///
    /// # Errors
    /// A table of another length, located at the table.
    pub fn check_motif_count(&self, key: &str, span: Range<usize>, len: usize) -> Result<usize> {
        match self.motifs {
            Some(n) if n != len => self.source.error(
                span,
                key,
                format!(
                    "has {len} entries but the order has {n} motifs (one per motif, motif 1 first)"
                ),
            ),
            _ => Ok(len),
        }
    }
}
