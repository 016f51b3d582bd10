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

    /// A parser error, located.
    pub fn syntax(&self, e: &toml::de::Error) -> ConfigError {
        ConfigError::Syntax {
            location: self.locate(e.span().map_or(0, |s| s.start)),
            message: e.message().trim().to_string(),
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
                        format!("{x} is out of range: allowed {allowed}"),
                    )
                }
            }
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
                    format!("{} is out of range: allowed {allowed}", v.get_ref()),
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
