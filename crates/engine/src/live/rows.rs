//! The lines of a live stream: JSON objects (`{"t": 0.1, "x": 0.5, "y": 2.0}`, arrays allowed
//! as values) or CSV rows under a header line (`t,x,y`), into named numbers.

/// One observation: its time and its named values (a scalar is a list of one).
///
/// ```
/// use engine::live::RowReader;
/// let mut reader = RowReader::default();
/// let row = reader.line(r#"{"t": 0.5, "x": [0.9, 0.1]}"#).unwrap().unwrap();
/// assert_eq!((row.t_s, row.get("x")), (0.5, Some(&[0.9, 0.1][..])));
/// let mut csv = RowReader::default();
/// assert!(csv.line("t,x,y").unwrap().is_none()); // the header
/// assert_eq!(csv.line("1.5,2,3").unwrap().unwrap().scalar("y"), Some(3.0));
/// assert!(csv.line("1.6,2").unwrap_err().contains("2 cells"));
/// ```
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Row {
    /// `t`, s.
    pub t_s: f64,
    /// The other values by name, in the line's order.
    pub values: Vec<(String, Vec<f64>)>,
}

impl Row {
    /// The values named `name`.
    pub fn get(&self, name: &str) -> Option<&[f64]> {
        self.values
            .iter()
            .find(|(k, _)| k == name)
            .map(|(_, v)| v.as_slice())
    }

    /// The single value named `name`.
    pub fn scalar(&self, name: &str) -> Option<f64> {
        match self.get(name) {
            Some([v]) => Some(*v),
            _ => None,
        }
    }
}

/// Reads a stream's lines one at a time; a CSV header, once seen, names the cells of every
/// later row.
#[derive(Debug, Clone, Default)]
pub struct RowReader {
    header: Option<Vec<String>>,
    json: bool,
}

impl RowReader {
    /// The CSV header, once read.
    pub fn header(&self) -> Option<&[String]> {
        self.header.as_deref()
    }

    /// One line (without its newline): `Ok(None)` for a blank line, a `#` comment or the
    /// header; an error in words for a line that is not an observation.
    ///
    /// # Errors
    /// Not JSON and not CSV, a value that is not a finite number, no `t`, a CSV row whose
    /// cells do not match the header, a row before any header.
    pub fn line(&mut self, line: &str) -> Result<Option<Row>, String> {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            return Ok(None);
        }
        if line.starts_with('{') {
            self.json = true;
            return json_row(line).map(Some);
        }
        if self.json {
            return Err(format!(
                "not a JSON object (the stream's rows are JSON): {:?}",
                line.chars().take(40).collect::<String>()
            ));
        }
        let cells = crate::table::cells(line)?;
        let Some(header) = &self.header else {
            if cells.iter().all(|c| c.parse::<f64>().is_err()) {
                if !cells.iter().any(|c| c == "t") {
                    return Err(format!("the header {line:?} has no column t (the time, s)"));
                }
                self.header = Some(cells);
                return Ok(None);
            }
            return Err("a CSV row before any header line (e.g. t,x,y)".into());
        };
        if cells.len() != header.len() {
            return Err(format!(
                "{} cells where the header {} has {}",
                cells.len(),
                header.join(","),
                header.len()
            ));
        }
        let mut row = Row::default();
        let mut t = None;
        for (name, cell) in header.iter().zip(&cells) {
            let v = number(name, cell)?;
            if name == "t" {
                t = Some(v);
            } else {
                row.values.push((name.clone(), vec![v]));
            }
        }
        row.t_s = t.ok_or("no t")?;
        Ok(Some(row))
    }
}

fn number(name: &str, cell: &str) -> Result<f64, String> {
    match cell.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => Err(format!("{name} = {cell:?} is not a finite number")),
    }
}

fn json_row(line: &str) -> Result<Row, String> {
    let value: serde_json::Value =
        serde_json::from_str(line).map_err(|e| format!("not a JSON object: {e}"))?;
    let serde_json::Value::Object(map) = value else {
        return Err("not a JSON object".into());
    };
    let mut row = Row::default();
    let mut t = None;
    for (name, v) in map {
        let finite = |x: &serde_json::Value| x.as_f64().filter(|f| f.is_finite());
        let values = match &v {
            serde_json::Value::Null => continue,
            serde_json::Value::Array(items) => items
                .iter()
                .map(finite)
                .collect::<Option<Vec<f64>>>()
                .ok_or_else(|| format!("{name} = {v} holds a value that is not a finite number"))?,
            // Other fields (a frame id, a label) are not observations; numbers are.
            serde_json::Value::String(_) | serde_json::Value::Bool(_) => continue,
            serde_json::Value::Object(_) => continue,
            n => vec![finite(n).ok_or_else(|| format!("{name} = {n} is not a finite number"))?],
        };
        if name == "t" {
            t = match values.as_slice() {
                [v] => Some(*v),
                _ => return Err(format!("t = {v} is not one number")),
            };
        } else {
            row.values.push((name, values));
        }
    }
    row.t_s = t.ok_or("no \"t\" (the time, s)")?;
    Ok(row)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bad_lines_say_what_is_wrong() {
        let mut r = RowReader::default();
        assert!(r.line("{\"x\": 1}").unwrap_err().contains("no \"t\""));
        assert!(r.line("{\"t\": 1, \"x\": \"a\"}").unwrap().is_some());
        assert!(
            r.line("{\"t\": [1, 2]}")
                .unwrap_err()
                .contains("not one number")
        );
        assert!(r.line("{nope").unwrap_err().contains("not a JSON object"));
        assert!(
            r.line("t,x")
                .unwrap_err()
                .contains("the stream's rows are JSON")
        );
        let mut r = RowReader::default();
        assert!(r.line("1,2,3").unwrap_err().contains("before any header"));
        assert!(r.line("x,y").unwrap_err().contains("no column t"));
        assert!(r.line("t,x").unwrap().is_none());
        assert!(r.line("0.1,NaN").unwrap_err().contains("x = \"NaN\""));
        assert_eq!(r.line("0.1, 2 ").unwrap().unwrap().scalar("x"), Some(2.0));
    }
}
