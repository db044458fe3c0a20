//! The sweep table's CSV text: its lead columns, and cells quoted into a line and split back (the rows
//! themselves, typed, are [`super::rows`]).

/// The columns before the metrics.
pub const LEAD: [&str; 3] = ["point", "diverged", "invalid"];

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
}
