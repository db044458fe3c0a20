//! One `--vary KEY=SPEC`: which field (or element of a vector field) and which values, `lin:`, `log:` or
//! `list:`.

use super::SweepError;
use crate::scenario::path::FieldPath;
use crate::text::number;
use toml::Value;

/// The values a key takes.
#[derive(Debug, Clone, PartialEq)]
pub enum Values {
    /// `lin:START:STOP:COUNT`: evenly spaced, both ends included.
    Lin {
        /// First value.
        start: f64,
        /// Last value.
        stop: f64,
        /// How many (≥ 1).
        count: usize,
    },
    /// `log:START:STOP:COUNT`: evenly spaced in log, both ends included; START, STOP > 0.
    Log {
        /// First value.
        start: f64,
        /// Last value.
        stop: f64,
        /// How many (≥ 1).
        count: usize,
    },
    /// `list:V1,V2,...`: TOML values, so vectors work.
    List(Vec<Value>),
}

/// One `--vary`.
#[derive(Debug, Clone, PartialEq)]
pub struct Vary {
    /// The key as the user wrote it (`controller.k[0]`): the CSV column's name.
    pub key: String,
    /// The field, or the elements of it, the key names (the one path grammar of `scenario::path`).
    pub path: FieldPath,
    /// The values.
    pub values: Values,
    /// The SPEC as written, for the manifest.
    pub spec: String,
}

/// Most values one `lin:`/`log:` may ask for (the whole grid is capped separately).
const MAX_COUNT: usize = 1_000_000;

impl Values {
    /// How many values.
    pub fn len(&self) -> usize {
        match self {
            Self::Lin { count, .. } | Self::Log { count, .. } => *count,
            Self::List(v) => v.len(),
        }
    }

    /// Whether there are none (never, once parsed).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Value `i` of the grid.
    pub fn at(&self, i: usize) -> Value {
        match self {
            Self::Lin { start, stop, count } => Value::Float(lin(*start, *stop, *count, i)),
            // Both ends exactly as written, not through exp(ln(·)).
            Self::Log { start, .. } if i == 0 => Value::Float(*start),
            Self::Log { stop, count, .. } if i + 1 == *count => Value::Float(*stop),
            Self::Log { start, stop, count } => {
                Value::Float(lin(start.ln(), stop.ln(), *count, i).exp())
            }
            Self::List(v) => v[i].clone(),
        }
    }

    /// A value drawn from `u` ∈ [0, 1): uniform for `lin:`, log-uniform for `log:`, one of the list's.
    pub fn sample(&self, u: f64) -> Value {
        match self {
            Self::Lin { start, stop, .. } => Value::Float(start + (stop - start) * u),
            Self::Log { start, stop, .. } => {
                Value::Float((start.ln() + (stop.ln() - start.ln()) * u).exp())
            }
            Self::List(v) => v[((u * v.len() as f64) as usize).min(v.len() - 1)].clone(),
        }
    }
}

fn lin(start: f64, stop: f64, count: usize, i: usize) -> f64 {
    if count <= 1 {
        start
    } else if i + 1 == count {
        stop
    } else {
        start + (stop - start) * (i as f64 / (count - 1) as f64)
    }
}

fn bad(argument: &str, why: impl Into<String>) -> SweepError {
    SweepError::Spec {
        argument: argument.to_string(),
        why: why.into(),
    }
}

impl Vary {
    /// Parses `KEY=SPEC`.
    ///
    /// # Errors
    /// No `=`, an unknown SPEC kind, numbers that do not parse or are not finite, COUNT < 1, a `log:` range
    /// touching 0 or below, an empty or unparsable list, a malformed `[index]`.
    pub fn parse(argument: &str) -> Result<Self, SweepError> {
        let (key, spec) = argument.split_once('=').ok_or_else(|| {
            bad(
                argument,
                "expected KEY=SPEC, e.g. controller.k[*]=lin:20:200:10",
            )
        })?;
        let key = key.trim();
        if key.is_empty() {
            return Err(bad(argument, "the key is empty"));
        }
        let path = FieldPath::parse(key).map_err(|e| bad(argument, e.why))?;
        let values = parse_values(argument, spec.trim())?;
        Ok(Self {
            key: key.to_string(),
            path,
            values,
            spec: spec.trim().to_string(),
        })
    }
}

fn parse_values(argument: &str, spec: &str) -> Result<Values, SweepError> {
    if let Some(list) = spec.strip_prefix("list:") {
        let table: toml::Table = format!("v = [{list}]")
            .parse()
            .map_err(|_| bad(argument, "list: takes TOML values separated by commas, e.g. list:0.1,0.2 or list:[80,80,80],[120,120,120]"))?;
        let values = match table.get("v") {
            Some(Value::Array(a)) if !a.is_empty() => a.clone(),
            _ => return Err(bad(argument, "list: needs at least one value")),
        };
        return Ok(Values::List(values));
    }
    let (kind, rest) = spec.split_once(':').ok_or_else(|| {
        bad(
            argument,
            "SPEC is lin:START:STOP:COUNT, log:START:STOP:COUNT or list:V1,V2,...",
        )
    })?;
    if kind != "lin" && kind != "log" {
        return Err(bad(
            argument,
            format!("unknown SPEC kind `{kind}` (valid: lin, log, list)"),
        ));
    }
    let parts: Vec<&str> = rest.split(':').collect();
    let [start, stop, count] = parts[..] else {
        return Err(bad(
            argument,
            format!(
                "{kind}: takes START:STOP:COUNT (three fields, {} given)",
                parts.len()
            ),
        ));
    };
    let number_of = |name: &str, text: &str| -> Result<f64, SweepError> {
        match text.trim().parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            _ => Err(bad(
                argument,
                format!("{name} `{text}` is not a finite number"),
            )),
        }
    };
    let (start, stop) = (number_of("START", start)?, number_of("STOP", stop)?);
    let count: usize = match count.trim().parse::<u64>() {
        Ok(c) if c >= 1 && c <= MAX_COUNT as u64 => c as usize,
        _ => {
            return Err(bad(
                argument,
                format!("COUNT `{count}` must be a whole number from 1 to {MAX_COUNT}"),
            ));
        }
    };
    if kind == "log" {
        if start <= 0.0 || stop <= 0.0 {
            return Err(bad(
                argument,
                format!(
                    "log: needs START and STOP above 0 (got {} and {})",
                    number(start),
                    number(stop)
                ),
            ));
        }
        Ok(Values::Log { start, stop, count })
    } else {
        Ok(Values::Lin { start, stop, count })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn specs_parse_and_both_ends_are_exact() {
        let v = Vary::parse("controller.k[*]=lin:20:200:10").expect("parses");
        assert_eq!(v.path.field(), "controller.k");
        assert_eq!(v.path.indices(), [crate::scenario::path::Index::All]);
        assert_eq!(v.values.len(), 10);
        assert_eq!(v.values.at(0), Value::Float(20.0));
        assert_eq!(v.values.at(9), Value::Float(200.0));
        assert_eq!(v.values.at(1), Value::Float(40.0));
        let g = Vary::parse("controller.gamma[0]=log:0.1:10:3").expect("parses");
        assert_eq!(g.path.indices(), [crate::scenario::path::Index::One(0)]);
        let Value::Float(mid) = g.values.at(1) else {
            panic!("float")
        };
        assert!((mid - 1.0).abs() < 1e-12);
        assert_eq!(g.values.at(2), Value::Float(10.0));
        let l = Vary::parse("controller.k=list:[80,80,80],[120,120,120]").expect("parses");
        assert_eq!(l.values.len(), 2);
    }

    #[test]
    fn bad_specs_say_why() {
        for (arg, piece) in [
            ("controller.k", "KEY=SPEC"),
            ("a=lin:1:2", "three fields"),
            ("a=lin:1:2:0", "COUNT"),
            ("a=log:0:2:3", "above 0"),
            ("a=log:-1:2:3", "above 0"),
            ("a=cubic:1:2:3", "unknown SPEC kind"),
            ("a=lin:x:2:3", "START"),
            ("a=list:", "at least one"),
            ("a[x]=lin:1:2:3", "index"),
        ] {
            let e = Vary::parse(arg).expect_err(arg).to_string();
            assert!(e.contains(piece), "{arg}: {e}");
        }
    }
}
