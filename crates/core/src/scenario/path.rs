//! The one grammar every place a user names a field of a scenario uses (`--set`, `--compare-set`, `--vary`,
//! a link's `set=`, Python's dicts): dotted keys, then indices into a vector field.
//!
//! ```text
//! robot.mass            a field
//! controller.k[0]       one element of a vector field (from 0)
//! controller.k[*]       every element, set to the same value
//! reference.x.sin[0][2] an element of a list of lists
//! ```
//!
//! Keys are checked against the schema (the nearest valid name is suggested); indices against the field's
//! value where the setting is applied. docs/SCENARIOS.md, "Naming a field", has the rule for every name a
//! user types or reads.

use std::fmt;

/// One index into a vector field.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Index {
    /// `[n]`: element n, from 0.
    One(usize),
    /// `[*]`: every element.
    All,
}

/// A field path: its dotted keys and the indices after them.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct FieldPath {
    keys: Vec<String>,
    indices: Vec<Index>,
}

/// Why a path does not parse.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error(
    "`{text}` is not a field path ({why}): write keys joined by dots and indices after them, as in \
         controller.k[0], controller.k[*] or reference.x.sin[0][2]"
)]
pub struct PathError {
    /// The text, cut when long.
    pub text: String,
    /// What is wrong.
    pub why: String,
}

impl FieldPath {
    /// Parses `text` (see the module's grammar).
    ///
    /// # Errors
    /// [`PathError`]: an empty key, a character that is not a letter, digit or `_` in a key, an index that is
    /// not a whole number or `*`, a bracket not closed, keys after an index.
    pub fn parse(text: &str) -> Result<Self, PathError> {
        let bad = |why: &str| PathError {
            text: crate::text::clip(text),
            why: why.to_string(),
        };
        let text = text.trim();
        let (keys_text, mut rest) = match text.find('[') {
            Some(at) => (&text[..at], &text[at..]),
            None => (text, ""),
        };
        let mut keys = Vec::new();
        for key in keys_text.split('.') {
            if key.is_empty() {
                return Err(bad("a key is empty"));
            }
            if !key.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
                return Err(bad(&format!(
                    "key `{}` has a character other than a letter, digit or _",
                    crate::text::clip(key)
                )));
            }
            keys.push(key.to_string());
        }
        let mut indices = Vec::new();
        while !rest.is_empty() {
            let Some(inner) = rest.strip_prefix('[') else {
                return Err(bad("nothing may follow an index but another index"));
            };
            let Some((index, after)) = inner.split_once(']') else {
                return Err(bad("an index's `[` is not closed"));
            };
            indices.push(match index.trim() {
                "*" => Index::All,
                n => Index::One(n.parse().map_err(|_| {
                    bad(&format!(
                        "index `{}` is not a whole number or *",
                        crate::text::clip(n)
                    ))
                })?),
            });
            rest = after;
        }
        Ok(Self { keys, indices })
    }

    /// A path of keys only.
    pub fn of_keys(dotted: &str) -> Result<Self, PathError> {
        let path = Self::parse(dotted)?;
        if path.indices.is_empty() {
            Ok(path)
        } else {
            Err(PathError {
                text: crate::text::clip(dotted),
                why: "an index is not allowed here".into(),
            })
        }
    }

    /// The dotted keys: the scenario field the path names (`controller.k` for `controller.k[0]`).
    pub fn field(&self) -> String {
        self.keys.join(".")
    }

    /// The keys, in order.
    pub fn keys(&self) -> &[String] {
        &self.keys
    }

    /// The indices after the keys.
    pub fn indices(&self) -> &[Index] {
        &self.indices
    }

    /// Whether this path addresses the whole field (no index).
    pub fn is_whole(&self) -> bool {
        self.indices.is_empty()
    }

    /// The values this path addresses in `value` (the field's own value): the field itself, one element, or
    /// each element of an `[*]`.
    ///
    /// # Errors
    /// [`IndexError`]: what is wrong with an index (the caller names the field).
    pub fn select<'a>(&self, value: &'a toml::Value) -> Result<Vec<&'a toml::Value>, IndexError> {
        let mut at = vec![value];
        for index in &self.indices {
            let mut next = Vec::new();
            for v in at {
                let toml::Value::Array(items) = v else {
                    return Err(IndexError::NotAList);
                };
                match index {
                    Index::All => next.extend(items.iter()),
                    Index::One(i) => next.push(items.get(*i).ok_or(IndexError::Beyond {
                        index: *i,
                        len: items.len(),
                    })?),
                }
            }
            at = next;
        }
        Ok(at)
    }

    /// Sets what this path addresses inside `target` (the field's own value) to `value`.
    ///
    /// # Errors
    /// [`IndexError`]: what is wrong with an index (the caller names the field).
    pub fn assign(&self, target: &mut toml::Value, value: &toml::Value) -> Result<(), IndexError> {
        assign(target, &self.indices, value)
    }
}

/// Why an index does not name an element of a field's value.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum IndexError {
    /// An index on a value that is not a list.
    #[error("is not a list, so it takes no index")]
    NotAList,
    /// An index past the list's end.
    #[error("has {len} element{}; index {index} is beyond them (indices count from 0)", if *len == 1 { "" } else { "s" })]
    Beyond {
        /// The index.
        index: usize,
        /// The list's length.
        len: usize,
    },
}

fn assign(
    target: &mut toml::Value,
    indices: &[Index],
    value: &toml::Value,
) -> Result<(), IndexError> {
    let Some((first, rest)) = indices.split_first() else {
        *target = value.clone();
        return Ok(());
    };
    let toml::Value::Array(items) = target else {
        return Err(IndexError::NotAList);
    };
    match first {
        Index::All => {
            for item in items.iter_mut() {
                assign(item, rest, value)?;
            }
            Ok(())
        }
        Index::One(i) => {
            let len = items.len();
            let item = items
                .get_mut(*i)
                .ok_or(IndexError::Beyond { index: *i, len })?;
            assign(item, rest, value)
        }
    }
}

impl fmt::Display for FieldPath {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.keys.join("."))?;
        for index in &self.indices {
            match index {
                Index::One(i) => write!(f, "[{i}]")?,
                Index::All => f.write_str("[*]")?,
            }
        }
        Ok(())
    }
}

impl std::str::FromStr for FieldPath {
    type Err = PathError;

    fn from_str(text: &str) -> Result<Self, PathError> {
        Self::parse(text)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_parse_print_back_and_refuse_what_is_not_one() {
        for text in [
            "robot.mass",
            "controller.k[0]",
            "controller.k[*]",
            "reference.x.sin[0][2]",
        ] {
            let path = FieldPath::parse(text).expect(text);
            assert_eq!(path.to_string(), text);
        }
        let sin = FieldPath::parse("reference.x.sin[1][*]").expect("parses");
        assert_eq!(sin.field(), "reference.x.sin");
        assert_eq!(sin.indices(), [Index::One(1), Index::All]);
        for (text, why) in [
            ("robot..mass", "a key is empty"),
            ("", "a key is empty"),
            ("controller.k[x]", "index `x`"),
            ("controller.k[0", "not closed"),
            ("controller.k[0].a", "nothing may follow an index"),
            ("robot.mass!", "character other than"),
        ] {
            let err = FieldPath::parse(text).expect_err(text).to_string();
            assert!(err.contains(why), "{text}: {err}");
        }
    }

    #[test]
    fn an_index_selects_and_assigns_one_element_or_all() {
        let mut value: toml::Value = "v = [[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]]"
            .parse::<toml::Table>()
            .expect("toml")["v"]
            .clone();
        let one = FieldPath::parse("a[1][2]").expect("parses");
        assert_eq!(
            one.select(&value).expect("selects"),
            [&toml::Value::Float(6.0)]
        );
        FieldPath::parse("a[*][0]")
            .expect("parses")
            .assign(&mut value, &toml::Value::Float(0.5))
            .expect("assigns");
        assert_eq!(value.to_string(), "[[0.5, 2.0, 3.0], [0.5, 5.0, 6.0]]");
        let err = FieldPath::parse("a[2]")
            .expect("parses")
            .select(&value)
            .expect_err("beyond");
        assert_eq!(
            err.to_string(),
            "has 2 elements; index 2 is beyond them (indices count from 0)"
        );
        let err = FieldPath::parse("a[0][0][0]")
            .expect("parses")
            .assign(&mut value, &toml::Value::Float(1.0))
            .expect_err("a number");
        assert_eq!(err, IndexError::NotAList);
    }
}
