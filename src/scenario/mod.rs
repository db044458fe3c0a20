//! Scenario files: parse, merge onto the `paper-flat` defaults, apply `--set` overrides, validate.
//!
//! The one place that knows about scenario files. Every error names the field by its dotted path, the value,
//! and what is allowed.

pub mod builtin;
pub mod schema;

use crate::sim::params::format_list;
use crate::sim::{
    AxisReference, ControllerConfig, CoriolisModel, Gains, ParamError, PlantParams, Reference,
    RegressorVariant, SimulationConfig, SineTerm,
};
use nalgebra::{SVector, Vector3};
use schema::{CoriolisName, FieldKind, RegressorName, ScenarioFile};
use std::path::{Path, PathBuf};
use toml::{Table, Value};

/// Why a scenario could not be loaded.
#[derive(Debug, thiserror::Error)]
pub enum ScenarioError {
    /// The scenario is neither a built-in name nor a readable file.
    #[error("cannot read scenario `{path}`: {source} (built-in scenarios: {builtins})", builtins = builtin_names())]
    Read {
        /// The path as given.
        path: PathBuf,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },
    /// The text is not valid TOML.
    #[error("scenario `{origin}` is not valid TOML: {message}")]
    Syntax {
        /// Where the text came from.
        origin: String,
        /// The parser's message.
        message: String,
    },
    /// A field the schema does not have.
    #[error(
        "unknown field `{field}` in scenario `{origin}`: did you mean `{nearest}`? (valid here: {valid})"
    )]
    UnknownField {
        /// Where the text came from.
        origin: String,
        /// The unknown dotted path.
        field: String,
        /// The closest valid field.
        nearest: String,
        /// All valid fields at that level.
        valid: String,
    },
    /// A field of the wrong type (or a missing required field).
    #[error("{field}: {message} (in scenario `{origin}`)")]
    Type {
        /// Where the text came from.
        origin: String,
        /// Dotted path of the field.
        field: String,
        /// What serde said.
        message: String,
    },
    /// A `--set` argument without `key=value` shape.
    #[error("--set {argument}: expected KEY=VALUE with a dotted key such as terrain.slope=0.2")]
    SetSyntax {
        /// The argument as given.
        argument: String,
    },
    /// A value out of range.
    #[error("{0}")]
    Param(#[from] ParamError),
}

fn builtin_names() -> String {
    builtin::BUILTIN
        .iter()
        .map(|b| b.key)
        .collect::<Vec<_>>()
        .join(", ")
}

/// A loaded, validated scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    /// Short name for file names: the built-in key or the file's stem.
    pub slug: String,
    /// The file contents after defaults and overrides, as typed values (serializes back to a scenario file).
    pub file: ScenarioFile,
    /// The simulation it describes.
    pub config: SimulationConfig,
    /// Simulated duration, s.
    pub duration_s: f64,
    /// Number of integration steps (duration / dt, exactly).
    pub steps: u64,
}

/// Largest number of steps a scenario may ask for (about a day at 1 ms).
pub const MAX_STEPS: u64 = 100_000_000;

impl Scenario {
    /// Loads `spec` (a built-in name or a path) and applies `overrides` (`key=value` strings, in order).
    ///
    /// # Errors
    /// Unreadable file, invalid TOML, unknown fields (with the nearest valid one), wrong types, out-of-range
    /// values, or a malformed override.
    pub fn load(spec: &str, overrides: &[String]) -> Result<Self, ScenarioError> {
        let (slug, origin, text) = match builtin::find(spec) {
            Some(b) => (b.key.to_string(), b.key.to_string(), b.toml.to_string()),
            None => {
                let path = Path::new(spec);
                let text = std::fs::read_to_string(path).map_err(|source| ScenarioError::Read {
                    path: path.to_path_buf(),
                    source,
                })?;
                let slug = path
                    .file_stem()
                    .map(|s| s.to_string_lossy().into_owned())
                    .unwrap_or_else(|| "scenario".to_string());
                (slug, spec.to_string(), text)
            }
        };
        Self::from_toml(&slug, &origin, &text, overrides)
    }

    /// Builds a scenario from TOML text (see [`Scenario::load`]).
    ///
    /// # Errors
    /// As [`Scenario::load`], except reading.
    pub fn from_toml(
        slug: &str,
        origin: &str,
        text: &str,
        overrides: &[String],
    ) -> Result<Self, ScenarioError> {
        let user = parse_table(origin, text)?;
        check_fields(origin, "", &user)?;
        let mut merged = parse_table("paper-flat", builtin::defaults_toml())?;
        merged.remove("name");
        merged.remove("description");
        merge(&mut merged, user, "");
        for argument in overrides {
            apply_override(&mut merged, argument)?;
        }
        let file: ScenarioFile =
            serde_path_to_error::deserialize(Value::Table(merged)).map_err(|e| {
                ScenarioError::Type {
                    origin: origin.to_string(),
                    field: e.path().to_string(),
                    // toml appends its own "in `key`" context on a second line; the field is already named.
                    message: e
                        .inner()
                        .to_string()
                        .lines()
                        .next()
                        .unwrap_or_default()
                        .to_string(),
                }
            })?;
        Self::from_file(slug, file)
    }

    /// Validates a typed scenario file.
    ///
    /// # Errors
    /// Out-of-range values.
    pub fn from_file(slug: &str, file: ScenarioFile) -> Result<Self, ScenarioError> {
        let config = to_config(&file)?;
        // Validates plant, gains and initial state the same way a live change would be.
        crate::sim::Simulation::new(config.clone())?;
        let (duration_s, steps) = check_timing(file.sim.duration, file.sim.dt)?;
        Ok(Self {
            slug: slug.to_string(),
            file,
            config,
            duration_s,
            steps,
        })
    }

    /// The scenario as TOML text that loads back to the same scenario.
    ///
    /// # Errors
    /// Only if serialization fails, which the schema does not allow in practice.
    pub fn to_toml(&self) -> Result<String, toml::ser::Error> {
        toml::to_string_pretty(&self.file)
    }

    /// Warnings worth printing but not fatal (a slope the tyres cannot hold).
    pub fn warnings(&self) -> Vec<String> {
        let plant = &self.config.plant;
        let mut warnings = Vec::new();
        if plant.slope_exceeds_friction() {
            warnings.push(format!(
                "terrain.slope = {} rad: tan|α| = {:.4} ≥ terrain.friction μ = {}, so the tyres cannot hold the robot \
                 at rest; expect saturated wheels and lost tracking",
                plant.slope_rad,
                plant.slope_rad.abs().tan(),
                plant.friction
            ));
        }
        warnings
    }
}

fn parse_table(origin: &str, text: &str) -> Result<Table, ScenarioError> {
    text.parse::<Table>().map_err(|e| {
        let position = e.span().map(|span| {
            let before = &text[..span.start.min(text.len())];
            let line = before.matches('\n').count() + 1;
            let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
            format!("line {line}, column {column}: ")
        });
        ScenarioError::Syntax {
            origin: origin.to_string(),
            message: format!("{}{}", position.unwrap_or_default(), e.message().trim_end()),
        }
    })
}

fn join(prefix: &str, key: &str) -> String {
    if prefix.is_empty() {
        key.to_string()
    } else {
        format!("{prefix}.{key}")
    }
}

fn unknown_field(origin: &str, parent: &str, path: &str) -> ScenarioError {
    let valid = schema::children_of(parent);
    let last = path.rsplit('.').next().unwrap_or(path);
    let nearest = valid
        .iter()
        .copied()
        .max_by(|a, b| {
            let score = |p: &str| strsim::jaro_winkler(last, p.rsplit('.').next().unwrap_or(p));
            score(a).total_cmp(&score(b))
        })
        .unwrap_or("name")
        .to_string();
    ScenarioError::UnknownField {
        origin: origin.to_string(),
        field: path.to_string(),
        nearest,
        valid: valid.join(", "),
    }
}

/// Checks every key of `table` (at `prefix`) against the schema.
fn check_fields(origin: &str, prefix: &str, table: &Table) -> Result<(), ScenarioError> {
    for (key, value) in table {
        let path = join(prefix, key);
        match (schema::field_kind(&path), value) {
            (None, _) => return Err(unknown_field(origin, prefix, &path)),
            (Some(FieldKind::Table | FieldKind::Axis), Value::Table(inner)) => {
                check_fields(origin, &path, inner)?
            }
            _ => {}
        }
    }
    Ok(())
}

/// Merges `user` into `base`: tables merge key by key, reference axes and values replace.
fn merge(base: &mut Table, user: Table, prefix: &str) {
    for (key, value) in user {
        let path = join(prefix, &key);
        match (schema::field_kind(&path), value, base.get_mut(&key)) {
            (Some(FieldKind::Table), Value::Table(inner), Some(Value::Table(existing))) => {
                merge(existing, inner, &path);
            }
            (_, value, _) => {
                base.insert(key, value);
            }
        }
    }
}

/// Parses a `--set` value: TOML if it parses, else a plain string.
fn parse_override_value(text: &str) -> Value {
    match format!("v = {text}").parse::<Table>() {
        Ok(mut table) => table
            .remove("v")
            .unwrap_or_else(|| Value::String(text.to_string())),
        Err(_) => Value::String(text.to_string()),
    }
}

fn apply_override(merged: &mut Table, argument: &str) -> Result<(), ScenarioError> {
    let origin = format!("--set {argument}");
    let Some((key, value_text)) = argument.split_once('=') else {
        return Err(ScenarioError::SetSyntax {
            argument: argument.to_string(),
        });
    };
    let key = key.trim();
    if key.is_empty() {
        return Err(ScenarioError::SetSyntax {
            argument: argument.to_string(),
        });
    }
    let value = parse_override_value(value_text.trim());
    let mut table = merged;
    let mut prefix = String::new();
    let segments: Vec<&str> = key.split('.').collect();
    for (i, segment) in segments.iter().enumerate() {
        let path = join(&prefix, segment);
        let Some(kind) = schema::field_kind(&path) else {
            return Err(unknown_field(&origin, &prefix, &path));
        };
        if i + 1 == segments.len() {
            if let Value::Table(inner) = &value {
                check_fields(&origin, &path, inner)?;
            }
            table.insert((*segment).to_string(), value);
            return Ok(());
        }
        if kind == FieldKind::Value {
            return Err(ScenarioError::Type {
                origin,
                field: path,
                message: "is a value, not a table, so it has no fields".to_string(),
            });
        }
        let entry = table
            .entry((*segment).to_string())
            .or_insert_with(|| Value::Table(Table::new()));
        let Value::Table(inner) = entry else {
            return Err(ScenarioError::Type {
                origin,
                field: path,
                message: "must be a table".to_string(),
            });
        };
        table = inner;
        prefix = path;
    }
    Ok(())
}

fn check_numbers(field: &str, values: &[f64]) -> Result<(), ParamError> {
    if values.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(ParamError::new(
            field,
            format_list(values),
            "every number must be finite (not nan or inf)",
        ))
    }
}

fn to_axis(field: &str, axis: &schema::AxisSection) -> Result<AxisReference, ParamError> {
    check_numbers(&format!("{field}.poly"), &axis.poly)?;
    let flat: Vec<f64> = axis.sin.iter().flatten().copied().collect();
    check_numbers(&format!("{field}.sin"), &flat)?;
    Ok(AxisReference {
        poly: axis.poly.clone(),
        sines: axis
            .sin
            .iter()
            .map(
                |&[amplitude, angular_frequency_rad_s, phase_rad]| SineTerm {
                    amplitude,
                    angular_frequency_rad_s,
                    phase_rad,
                },
            )
            .collect(),
    })
}

fn to_config(file: &ScenarioFile) -> Result<SimulationConfig, ParamError> {
    let robot = &file.robot;
    let terrain = &file.terrain;
    let controller = &file.controller;
    let plant = PlantParams {
        mass_kg: robot.mass,
        inertia_kg_m2: robot.inertia,
        half_width_m: robot.half_width,
        half_length_m: robot.half_length,
        cog_m: robot.cog,
        moment_arm_m: robot.moment_arm,
        wheel_radius_m: robot.wheel_radius,
        slope_rad: terrain.slope,
        friction: terrain.friction,
        gravity_m_s2: terrain.gravity,
        coriolis: match robot.coriolis {
            CoriolisName::Exact => CoriolisModel::Exact,
            CoriolisName::Paper => CoriolisModel::Paper,
        },
    };
    let controller = ControllerConfig {
        gains: Gains {
            lambda: Vector3::from(controller.lambda),
            k: Vector3::from(controller.k),
            gamma: SVector::from(controller.gamma),
        },
        regressor: match controller.regressor {
            RegressorName::Matched => RegressorVariant::Matched,
            RegressorName::Printed => RegressorVariant::Printed,
        },
        adapt: controller.adapt,
        theta0: SVector::from(controller.theta0),
    };
    let reference = Reference {
        x: to_axis("reference.x", &file.reference.x)?,
        y: to_axis("reference.y", &file.reference.y)?,
        phi: to_axis("reference.phi", &file.reference.phi)?,
    };
    Ok(SimulationConfig {
        plant,
        controller,
        reference,
        initial_pose: Vector3::from(file.initial.pose),
        initial_velocity_b: Vector3::from(file.initial.velocity),
        dt_s: file.sim.dt,
    })
}

/// Checks duration and dt; returns the duration and the whole number of steps.
fn check_timing(duration_s: f64, dt_s: f64) -> Result<(f64, u64), ParamError> {
    if !(duration_s.is_finite() && duration_s > 0.0) {
        return Err(ParamError::new(
            "sim.duration",
            duration_s,
            "must be positive (> 0 s)",
        ));
    }
    if !(dt_s.is_finite() && dt_s > 0.0) {
        return Err(ParamError::new("sim.dt", dt_s, "must be positive (> 0 s)"));
    }
    if dt_s > duration_s {
        return Err(ParamError::new(
            "sim.dt",
            dt_s,
            format!("must not exceed sim.duration = {duration_s} s"),
        ));
    }
    let steps_f = (duration_s / dt_s).round();
    if steps_f > MAX_STEPS as f64 {
        return Err(ParamError::new(
            "sim.duration",
            duration_s,
            format!(
                "needs {steps_f:.0} steps of sim.dt = {dt_s} s; at most {MAX_STEPS} are allowed"
            ),
        ));
    }
    if (steps_f * dt_s - duration_s).abs() > 1e-9 * duration_s.max(1.0) {
        return Err(ParamError::new(
            "sim.duration",
            duration_s,
            format!("must be a whole number of steps of sim.dt = {dt_s} s"),
        ));
    }
    Ok((duration_s, steps_f as u64))
}

#[cfg(test)]
mod tests;
