//! The sweep's table: one row per point with the varied values and every scalar of the metrics JSON that
//! `simulate --metrics` writes, as CSV text (and back, for merging shards and drawing heat maps).

use serde_json::Value;

/// The columns before the metrics.
pub const LEAD: [&str; 3] = ["point", "diverged", "invalid"];

/// Every scalar of a JSON value as (dotted key, cell text): objects by key, arrays by `[i]`; numbers in
/// serde_json's shortest round-trip text, booleans as `true`/`false`, null as an empty cell; strings are left
/// out (names and labels, which no map can colour).
pub fn flatten(prefix: &str, value: &Value, out: &mut Vec<(String, String)>) {
    match value {
        Value::Object(map) => {
            for (k, v) in map {
                let key = if prefix.is_empty() {
                    k.clone()
                } else {
                    format!("{prefix}.{k}")
                };
                flatten(&key, v, out);
            }
        }
        Value::Array(items) => {
            for (i, v) in items.iter().enumerate() {
                flatten(&format!("{prefix}[{i}]"), v, out);
            }
        }
        Value::Number(n) => out.push((prefix.to_string(), n.to_string())),
        Value::Bool(b) => out.push((prefix.to_string(), b.to_string())),
        Value::Null => out.push((prefix.to_string(), String::new())),
        Value::String(_) => {}
    }
}

/// A cell as CSV writes it: quoted when it holds a comma, a quote or a line break.
pub fn quote(cell: &str) -> String {
    if cell.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", cell.replace('"', "\"\""))
    } else {
        cell.to_string()
    }
}

/// One CSV line from its cells.
pub fn line(cells: &[String]) -> String {
    let quoted: Vec<String> = cells.iter().map(|c| quote(c)).collect();
    quoted.join(",")
}

/// Splits one CSV line written by [`line`] into its cells.
pub fn split(line: &str) -> Vec<String> {
    let mut cells = Vec::new();
    let mut cell = String::new();
    let mut quoted = false;
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match (c, quoted) {
            ('"', true) if chars.peek() == Some(&'"') => {
                cell.push('"');
                chars.next();
            }
            ('"', true) => quoted = false,
            ('"', false) if cell.is_empty() => quoted = true,
            (',', false) => cells.push(std::mem::take(&mut cell)),
            (c, _) => cell.push(c),
        }
    }
    cells.push(cell);
    cells
}

/// A whole sweep table read back: the header and the rows' cells.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// Column names.
    pub header: Vec<String>,
    /// Rows, in file order.
    pub rows: Vec<Vec<String>>,
}

impl Table {
    /// Parses CSV text.
    pub fn parse(text: &str) -> Self {
        let mut lines = text.lines();
        let header = lines.next().map(split).unwrap_or_default();
        let rows = lines.filter(|l| !l.is_empty()).map(split).collect();
        Self { header, rows }
    }

    /// The index of column `name`.
    pub fn column(&self, name: &str) -> Option<usize> {
        self.header.iter().position(|h| h == name)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cells_with_commas_and_quotes_round_trip() {
        let cells = vec![
            "3".to_string(),
            "[80.0, 80.0, 80.0]".to_string(),
            "say \"hi\"".to_string(),
            String::new(),
        ];
        assert_eq!(split(&line(&cells)), cells);
    }

    #[test]
    fn flatten_names_arrays_and_skips_strings() {
        let v =
            serde_json::json!({"a": {"b": 1.5, "c": null}, "w": [{"n": "x", "s": 2}], "ok": true});
        let mut out = Vec::new();
        flatten("", &v, &mut out);
        let keys: Vec<&str> = out.iter().map(|(k, _)| k.as_str()).collect();
        assert_eq!(keys, ["a.b", "a.c", "w[0].s", "ok"]);
        assert_eq!(out[0].1, "1.5");
        assert_eq!(out[1].1, "");
    }
}
