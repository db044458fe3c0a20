//! The second robot: the same scenario with the file's `[compare]` settings (or adaptation off when it has
//! none) and the command line's `--compare-set` on top. Both robots start from the same state on the same
//! reference, and the scenario's events hit both.

use super::path::FieldPath;
use super::{Scenario, ScenarioError, Setting, apply_setting, build, set_path};
use toml::{Table, Value};

/// A second robot to draw and measure beside the first.
#[derive(Debug, Clone, PartialEq)]
pub struct Comparison {
    /// What to call it.
    pub label: String,
    /// Its scenario (without a `[compare]` of its own).
    pub scenario: Box<Scenario>,
}

impl Scenario {
    /// The second robot, with `extra` settings (`--compare-set`'s) after the file's own.
    ///
    /// # Errors
    /// [`ScenarioError::Compare`] when a setting is invalid or makes an invalid scenario.
    pub fn comparison(&self, extra: &[Setting]) -> Result<Comparison, ScenarioError> {
        let mut table = match Value::try_from(&self.file) {
            Ok(Value::Table(table)) => table,
            _ => Table::new(),
        };
        table.remove("compare");
        let (label, set) = match &self.file.compare {
            Some(c) => (
                c.label.clone().unwrap_or_else(|| "comparison".to_string()),
                c.set.clone(),
            ),
            None => {
                let mut set = Table::new();
                set.insert("controller.adapt".to_string(), Value::Boolean(false));
                ("adaptation off".to_string(), set)
            }
        };
        fn wrap(origin: &'static str) -> impl Fn(ScenarioError) -> ScenarioError {
            move |source| ScenarioError::Compare {
                origin: origin.to_string(),
                source: Box::new(source),
            }
        }
        let mut set_by_override = Vec::new();
        for (key, value) in set {
            let origin = "`compare.set`";
            let path = FieldPath::parse(&key).map_err(|source| {
                wrap("compare.set")(ScenarioError::Path {
                    origin: origin.to_string(),
                    source,
                })
            })?;
            let key = set_path(&mut table, origin, &path, value).map_err(wrap("compare.set"))?;
            set_by_override.push((key, origin.to_string()));
        }
        for setting in extra {
            let key = apply_setting(&mut table, setting).map_err(wrap("--compare-set"))?;
            set_by_override.push((key, setting.origin.clone()));
        }
        // A failure blames the last setting that touched the field; a failure of the file itself cannot
        // happen (it loaded), so it is the second robot's settings, however they reached it.
        let origin = if extra.is_empty() {
            "compare.set"
        } else {
            "--compare-set"
        };
        let scenario = build(
            &format!("{}-compare", self.slug),
            &format!("`{origin}`"),
            table,
            &[],
            &set_by_override,
        )
        .map_err(wrap(origin))?;
        let label = if extra.is_empty() {
            label
        } else {
            let texts: Vec<&str> = extra.iter().map(Setting::text).collect();
            format!("{label}, {}", texts.join(", "))
        };
        Ok(Comparison {
            label,
            scenario: Box::new(scenario),
        })
    }
}
