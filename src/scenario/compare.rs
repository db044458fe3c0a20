//! The second robot: the same scenario with the file's `[compare]` settings (or adaptation off when it has
//! none) and the command line's `--compare-set` on top. Both robots start from the same state on the same
//! reference, and the scenario's events hit both.

use super::{Scenario, ScenarioError, apply_override_as, set_path};
use crate::scenario::schema::ScenarioFile;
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
    /// The second robot, with `extra` overrides (`KEY=VALUE`, as `--compare-set`) after the file's own.
    ///
    /// # Errors
    /// [`ScenarioError::Compare`] when a setting is invalid or makes an invalid scenario.
    pub fn comparison(&self, extra: &[String]) -> Result<Comparison, ScenarioError> {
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
        for (key, value) in set {
            set_path(&mut table, "`compare.set`", &key, value).map_err(wrap("compare.set"))?;
        }
        for argument in extra {
            apply_override_as(&mut table, "--compare-set", argument)
                .map_err(wrap("--compare-set"))?;
        }
        let origin = if extra.is_empty() {
            "compare.set"
        } else {
            "--compare-set"
        };
        let file: ScenarioFile = serde_path_to_error::deserialize(Value::Table(table))
            .map_err(|e| ScenarioError::Type {
                origin: format!("`{origin}`"),
                field: e.path().to_string(),
                message: crate::sim::params::clip_message(
                    e.inner().to_string().lines().next().unwrap_or_default(),
                ),
            })
            .map_err(wrap(origin))?;
        let scenario =
            Scenario::from_file(&format!("{}-compare", self.slug), file).map_err(wrap(origin))?;
        let label = if extra.is_empty() {
            label
        } else {
            format!("{label}, {}", extra.join(", "))
        };
        Ok(Comparison {
            label,
            scenario: Box::new(scenario),
        })
    }
}
