//! Scenario files: parse, merge onto the `paper-flat` defaults, apply `--set` overrides, validate.
//!
//! The one place that knows about scenario files. Every error names the field by its dotted path, the value,
//! and what is allowed.

pub mod builtin;
pub mod compare;
pub mod edited;
mod events;
pub mod path;
pub mod schema;

use crate::sim::{
    AdaptationLaw, AllocationMethod, AxisReference, ControllerConfig, CoriolisModel, Gains,
    Integrator, ParamError, PlantParams, Reference, RegressorVariant, SimulationConfig, SineTerm,
};
use crate::text::{clip, clip_message, format_list, number};
use nalgebra::{SVector, Vector3, Vector4};
use path::{FieldPath, PathError};
use schema::{
    AdaptationName, AllocationName, CoriolisName, FieldKind, RegressorName, ScenarioFile,
};
use std::path::{Path, PathBuf};
use toml::{Table, Value};

/// Why a scenario could not be loaded.
#[derive(Debug, thiserror::Error)]
pub enum ScenarioError {
    /// The scenario is neither a built-in name nor a readable file.
    #[error("cannot read scenario `{}`: {source} (built-in scenarios: {builtins})", path.display(), builtins = builtin_names())]
    Read {
        /// The path as given.
        path: PathBuf,
        /// Why.
        #[source]
        source: crate::input::InputError,
    },
    /// The text is not valid TOML.
    #[error("{origin} is not valid TOML: {message}")]
    Syntax {
        /// Where the text came from.
        origin: String,
        /// The parser's message.
        message: String,
    },
    /// A field the schema does not have.
    #[error("unknown field `{field}` in {origin}: {}", suggestion(nearest, valid))]
    UnknownField {
        /// Where the text came from.
        origin: String,
        /// The unknown dotted path.
        field: String,
        /// The closest valid field, if there are any.
        nearest: Option<String>,
        /// All valid fields at that level.
        valid: String,
    },
    /// A field of the wrong type (or a missing required field; `field` is then empty).
    #[error("{}{message} (in {origin})", if field.is_empty() { String::new() } else { format!("{field}: ") })]
    Type {
        /// Where the text came from.
        origin: String,
        /// Dotted path of the field.
        field: String,
        /// What serde said.
        message: String,
    },
    /// A `--set` (or `--compare-set`, …) argument without `key=value` shape.
    #[error("{origin}: expected KEY=VALUE with a dotted key such as terrain.slope=0.2")]
    SetSyntax {
        /// The option and argument as given, quoted.
        origin: String,
    },
    /// A setting's key that is not a field path.
    #[error("{origin}: {source}")]
    Path {
        /// The option and argument as given, quoted.
        origin: String,
        /// What is wrong with the path.
        source: PathError,
    },
    /// A value out of range.
    #[error(transparent)]
    Param(#[from] ParamError),
    /// One of the scenario's `[[events]]` is invalid.
    #[error("events[{index}] ({name}): {source}")]
    Event {
        /// Index in the file's list, from 0.
        index: usize,
        /// Its label, quoted, or its time.
        name: String,
        /// What is wrong.
        source: Box<ScenarioError>,
    },
    /// The scenario's `[compare]` (or `--compare-set`) makes an invalid second robot.
    #[error("{origin}: {source}")]
    Compare {
        /// `compare.set` or `--compare-set`.
        origin: String,
        /// What is wrong.
        source: Box<ScenarioError>,
    },
}

fn suggestion(nearest: &Option<String>, valid: &str) -> String {
    match nearest {
        Some(nearest) => format!("did you mean `{nearest}`? (valid here: {valid})"),
        None => "this field has no sub-fields".to_string(),
    }
}

fn builtin_names() -> String {
    builtin::BUILTIN
        .iter()
        .map(|b| b.key)
        .collect::<Vec<_>>()
        .join(", ")
}

/// A scenario's text and names, before parsing: a built-in's, or a file's (read once, at most
/// [`crate::input::SCENARIO_LIMIT_BYTES`]).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Source {
    /// Short name for file names: the built-in key or the file's stem.
    pub slug: String,
    /// What messages call it: the built-in key or the path as given.
    pub origin: String,
    /// The TOML text.
    pub text: String,
}

impl Source {
    /// The built-in named `spec`, else the file at that path.
    ///
    /// # Errors
    /// [`ScenarioError::Read`]: not a built-in, and the file is missing, a directory, too large or not UTF-8.
    pub fn find(spec: &str) -> Result<Self, ScenarioError> {
        if let Some(b) = builtin::find(spec) {
            return Ok(Self {
                slug: b.key.to_string(),
                origin: b.key.to_string(),
                text: b.toml.to_string(),
            });
        }
        let path = Path::new(spec);
        let text =
            crate::input::read_text(path, crate::input::SCENARIO_LIMIT_BYTES, "scenario file")
                .map_err(|source| ScenarioError::Read {
                    path: path.to_path_buf(),
                    source,
                })?;
        let slug = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "scenario".to_string());
        Ok(Self {
            slug,
            origin: spec.to_string(),
            text,
        })
    }
}

/// One setting of a field: its path (the one grammar of [`path`]), its value, and what messages call it (the
/// option or place it came from, as the user wrote it). Parsed at the edge (`--set`, a link, a text box,
/// Python) and applied as a value, never as text.
#[derive(Debug, Clone, PartialEq)]
pub struct Setting {
    /// The field, or the elements of it, that is set.
    pub path: FieldPath,
    /// The value.
    pub value: Value,
    /// Where it came from, quoted as messages show it: `` `--set terrain.slope=0.2` ``.
    pub origin: String,
    /// `KEY=VALUE` as the user wrote it (labels and manifests repeat it so).
    written: String,
}

impl Setting {
    /// A setting of `path` to `value` that messages call `origin`.
    pub fn new(path: FieldPath, value: Value, origin: impl Into<String>) -> Self {
        let written = format!("{path}={value}");
        Self {
            path,
            value,
            origin: origin.into(),
            written,
        }
    }

    /// A `--set KEY=VALUE` argument.
    ///
    /// # Errors
    /// As [`Setting::parse`].
    pub fn set(argument: &str) -> Result<Self, ScenarioError> {
        Self::parse("--set", argument)
    }

    /// An argument `KEY=VALUE` of option `flag` (`--compare-set`, a link's `set=`): the key a field path, the
    /// value TOML (a word that is not TOML is a string).
    ///
    /// # Errors
    /// [`ScenarioError::SetSyntax`] without `=` or a key; [`ScenarioError::Path`] for a key that is not a
    /// field path.
    pub fn parse(flag: &str, argument: &str) -> Result<Self, ScenarioError> {
        let origin = format!("`{flag} {}`", clip(argument));
        let Some((key, value_text)) = argument.split_once('=') else {
            return Err(ScenarioError::SetSyntax { origin });
        };
        if key.trim().is_empty() {
            return Err(ScenarioError::SetSyntax { origin });
        }
        let path = FieldPath::parse(key).map_err(|source| ScenarioError::Path {
            origin: origin.clone(),
            source,
        })?;
        Ok(Self {
            path,
            value: parse_override_value(value_text.trim()),
            origin,
            written: argument.to_string(),
        })
    }

    /// The setting as `KEY=VALUE` text, as it was written (a manifest, a link, a label).
    pub fn text(&self) -> &str {
        &self.written
    }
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
    /// The file's `[compare]` robot, if it has one (see [`Scenario::comparison`]).
    pub compare: Option<compare::Comparison>,
}

/// Largest number of steps a scenario may ask for (about a day at 1 ms).
pub const MAX_STEPS: u64 = 100_000_000;

/// Most `[[events]]` of a scenario (the built-in ones have one or two; the viewer, the renderer and every
/// reader of a recording are measured to handle this many, docs/SCENARIOS.md).
pub const MAX_EVENTS: usize = 1000;

/// How far from a whole number of steps a duration may be, in steps (floating-point rounding only).
const WHOLE_STEP_TOLERANCE: f64 = 1e-6;

impl Scenario {
    /// Loads `spec` (a built-in name or a path) and applies `overrides` (`key=value` strings, in order).
    ///
    /// # Errors
    /// Unreadable file, invalid TOML, unknown fields (with the nearest valid one), wrong types, out-of-range
    /// values, or a malformed override.
    pub fn load(spec: &str, overrides: &[String]) -> Result<Self, ScenarioError> {
        let source = Source::find(spec)?;
        Self::from_toml(&source.slug, &source.origin, &source.text, overrides)
    }

    /// Builds a scenario from TOML text (see [`Scenario::load`]); `overrides` are `--set` arguments.
    ///
    /// # Errors
    /// As [`Scenario::load`], except reading.
    pub fn from_toml(
        slug: &str,
        origin: &str,
        text: &str,
        overrides: &[String],
    ) -> Result<Self, ScenarioError> {
        let settings = overrides
            .iter()
            .map(|o| Setting::set(o))
            .collect::<Result<Vec<_>, _>>()?;
        Self::from_toml_with(slug, origin, text, &settings)
    }

    /// As [`Scenario::from_toml`], with each override naming the option it came from in messages.
    ///
    /// # Errors
    /// As [`Scenario::load`], except reading.
    pub fn from_toml_with(
        slug: &str,
        origin: &str,
        text: &str,
        overrides: &[Setting],
    ) -> Result<Self, ScenarioError> {
        let file_origin = format!("scenario `{origin}`");
        let user = parse_table(&file_origin, text)?;
        check_fields(&file_origin, "", &user)?;
        let mut set_in_file = Vec::new();
        leaf_paths("", &user, &mut set_in_file);
        let mut merged = parse_table("scenario `paper-flat`", builtin::defaults_toml())?;
        merged.remove("name");
        merged.remove("description");
        merge(&mut merged, user, "");
        let mut set_by_override = Vec::new();
        for setting in overrides {
            let key = apply_setting(&mut merged, setting)?;
            set_by_override.push((key, setting.origin.clone()));
        }
        build(slug, &file_origin, merged, &set_in_file, &set_by_override)
    }

    /// `file` with `settings` applied in order, as values (no trip through TOML text), validated; `slug` names
    /// it. A refusal blames the setting that changed the field.
    ///
    /// # Errors
    /// As [`Scenario::load`], except reading.
    pub fn from_file_with(
        slug: &str,
        file: &ScenarioFile,
        settings: &[Setting],
    ) -> Result<Self, ScenarioError> {
        let origin = format!("scenario `{slug}`");
        let mut table = match Value::try_from(file) {
            Ok(Value::Table(table)) => table,
            _ => Table::new(),
        };
        let mut set_by_override = Vec::new();
        for setting in settings {
            let key = apply_setting(&mut table, setting)?;
            set_by_override.push((key, setting.origin.clone()));
        }
        build(slug, &origin, table, &[], &set_by_override)
    }

    /// Validates a typed scenario file.
    ///
    /// # Errors
    /// Out-of-range values.
    pub fn from_file(slug: &str, mut file: ScenarioFile) -> Result<Self, ScenarioError> {
        resolve_integrator(&mut file.sim)?;
        let mut config = to_config(&file)?;
        // Validates plant, gains and initial state the same way a live change would be.
        crate::sim::Simulation::new(config.clone())?;
        let (duration_s, steps) = check_timing(file.sim.duration, file.sim.dt)?;
        config.events = events::resolve(&file, duration_s)?;
        config.end_s = Some(steps as f64 * file.sim.dt);
        let mut scenario = Self {
            slug: slug.to_string(),
            file,
            config,
            duration_s,
            steps,
            compare: None,
        };
        // The file's own second robot is checked at load, like everything else.
        if scenario.file.compare.is_some() {
            scenario.compare = Some(scenario.comparison(&[])?);
        }
        Ok(scenario)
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

/// Checks and types a merged table. `set_in_file` and `set_by_override` (key and where it came from, in
/// order) decide what a message blames: a type error names the override that set the field, and a range
/// error on a field that depends on others names the one the user changed.
fn build(
    slug: &str,
    file_origin: &str,
    merged: Table,
    set_in_file: &[String],
    set_by_override: &[(String, String)],
) -> Result<Scenario, ScenarioError> {
    let origin_of = |field: &str| {
        set_by_override
            .iter()
            .rev()
            .find(|(key, _)| covers(key, field) || covers(field, key))
            .map_or_else(|| file_origin.to_string(), |(_, origin)| origin.clone())
    };
    check_choices(&merged)?;
    let file: ScenarioFile = serde_path_to_error::deserialize(Value::Table(merged.clone()))
        .map_err(|e| {
            let field = match e.path().to_string() {
                root if root == "." => String::new(),
                path => path,
            };
            ScenarioError::Type {
                origin: origin_of(&field),
                // toml appends its own "in `key`" context on a second line; the field is already named.
                message: serde_message(e.inner().to_string().lines().next().unwrap_or_default()),
                field,
            }
        })?;
    Scenario::from_file(slug, file).map_err(|e| match e {
        ScenarioError::Param(p) => {
            let overridden: Vec<&str> = set_by_override
                .iter()
                .rev()
                .map(|(key, _)| key.as_str())
                .collect();
            let in_file: Vec<&str> = set_in_file.iter().map(String::as_str).collect();
            ScenarioError::Param(blame(p, &merged, &overridden, &in_file))
        }
        other => other,
    })
}

/// A serde message in the words of a scenario file: tables, lists and numbers instead of the schema's Rust
/// type names.
pub(crate) fn serde_message(message: &str) -> String {
    let mut text = message.to_string();
    if let Some(at) = text.find("expected struct ") {
        let end = text[at + 16..]
            .find(|c: char| !c.is_alphanumeric() && c != '_')
            .map_or(text.len(), |n| at + 16 + n);
        text.replace_range(at..end, "expected a table");
    }
    for (from, to) in [
        (
            "expected fewer elements in array",
            "the list has too many elements",
        ),
        ("expected f64", "expected a number"),
        ("expected f32", "expected a number"),
        ("expected u64", "expected a whole number"),
        ("expected usize", "expected a whole number"),
        ("expected a sequence", "expected a list"),
        ("expected a map", "expected a table"),
    ] {
        text = text.replace(from, to);
    }
    clip_message(&text)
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
        .map(str::to_string);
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

/// Applies one setting; returns its path as text (what messages blame).
fn apply_setting(merged: &mut Table, setting: &Setting) -> Result<String, ScenarioError> {
    set_path(
        merged,
        &setting.origin,
        &setting.path,
        setting.value.clone(),
    )
}

/// Sets the field (or the elements of it) at `path` of `merged` to `value`, checking the keys against the
/// schema and the indices against the field's value; returns the path as text. `origin` names where the
/// setting came from, for messages.
fn set_path(
    merged: &mut Table,
    origin: &str,
    path: &FieldPath,
    value: Value,
) -> Result<String, ScenarioError> {
    let origin = origin.to_string();
    let mut table = merged;
    let mut prefix = String::new();
    let keys = path.keys();
    for (i, segment) in keys.iter().enumerate() {
        let field = join(&prefix, segment);
        let Some(kind) = schema::field_kind(&field) else {
            return Err(unknown_field(&origin, &prefix, &field));
        };
        if i + 1 == keys.len() {
            if path.is_whole() {
                if let (FieldKind::Table | FieldKind::Axis, Value::Table(inner)) = (kind, &value) {
                    check_fields(&origin, &field, inner)?;
                }
                table.insert(segment.clone(), value);
                return Ok(path.to_string());
            }
            let index_error = |message: String| ScenarioError::Type {
                origin: origin.clone(),
                field: field.clone(),
                message,
            };
            if kind != FieldKind::Value {
                return Err(index_error("is a table, so it takes no index".to_string()));
            }
            let target = table
                .get_mut(segment.as_str())
                .ok_or_else(|| index_error("has no value to take an index of".to_string()))?;
            path.assign(target, &value)
                .map_err(|e| index_error(e.to_string()))?;
            return Ok(path.to_string());
        }
        if kind == FieldKind::Value {
            return Err(ScenarioError::Type {
                origin,
                field,
                message: "is a value, not a table, so it has no fields".to_string(),
            });
        }
        let entry = table
            .entry(segment.clone())
            .or_insert_with(|| Value::Table(Table::new()));
        let Value::Table(inner) = entry else {
            return Err(ScenarioError::Type {
                origin,
                field,
                message: "must be a table".to_string(),
            });
        };
        table = inner;
        prefix = field;
    }
    Ok(prefix)
}

/// True when field path `outer` is `inner` or one of its parents (`controller` covers `controller.k[0]`).
fn covers(outer: &str, inner: &str) -> bool {
    inner == outer
        || inner
            .strip_prefix(outer)
            .is_some_and(|rest| rest.starts_with(['.', '[']))
}

/// Every value's dotted path in `table` (tables are walked, not listed).
fn leaf_paths(prefix: &str, table: &Table, out: &mut Vec<String>) {
    for (key, value) in table {
        let path = join(prefix, key);
        match value {
            Value::Table(inner) => leaf_paths(&path, inner, out),
            _ => out.push(path),
        }
    }
}

/// Fields whose check also depends on other fields: the first is refused, but when the user changed one of the
/// others and not it, the one they changed is what the message blames.
const DEPENDS_ON: &[(&str, &[&str])] = &[
    ("robot.inertia", &["robot.mass", "robot.cog"]),
    ("robot.cog", &["robot.half_width", "robot.half_length"]),
    ("sim.dt", &["sim.duration"]),
    ("sim.duration", &["sim.dt"]),
    ("sim.rtol", &["sim.integrator"]),
    ("sim.atol", &["sim.integrator"]),
];

/// Re-addresses `error` to the field the user changed: the overrides first (latest first), then the file.
fn blame(error: ParamError, merged: &Table, overridden: &[&str], in_file: &[&str]) -> ParamError {
    let Some((_, depends)) = DEPENDS_ON.iter().find(|(field, _)| *field == error.field) else {
        return error;
    };
    let changed = |set: &[&str]| set.iter().any(|key| covers(key, &error.field));
    let pick = |set: &[&str]| {
        set.iter()
            .find(|key| depends.iter().any(|d| covers(key, d)))
            .map(|key| (*key).to_string())
    };
    let culprit = if changed(overridden) {
        None
    } else {
        pick(overridden).or_else(|| {
            if changed(in_file) {
                None
            } else {
                pick(in_file)
            }
        })
    };
    let Some(culprit) = culprit else {
        return error;
    };
    let value = lookup(merged, &culprit).map_or_else(String::new, value_text);
    ParamError::new(
        culprit,
        value,
        format!(
            "conflicts with {} = {}, which {}",
            error.field, error.value, error.allowed
        ),
    )
}

/// A TOML value as a message shows it: numbers compact, like every number in a message.
fn value_text(value: &Value) -> String {
    match value {
        Value::Float(x) => number(*x),
        Value::Array(items) => {
            let parts: Vec<String> = items.iter().map(value_text).collect();
            format!("[{}]", parts.join(", "))
        }
        other => other.to_string(),
    }
}

/// The value at a dotted path.
fn lookup<'a>(table: &'a Table, path: &str) -> Option<&'a Value> {
    let mut segments = path.split('.');
    let mut value = table.get(segments.next()?)?;
    for segment in segments {
        value = value.as_table()?.get(segment)?;
    }
    Some(value)
}

/// Fields that take one of a few words, checked before serde so the message lists the words.
fn check_choices(merged: &Table) -> Result<(), ParamError> {
    for (field, words) in schema::CHOICES {
        let Some(value) = lookup(merged, field) else {
            continue;
        };
        if value.as_str().is_some_and(|text| words.contains(&text)) {
            continue;
        }
        let quoted: Vec<String> = words.iter().map(|w| format!("\"{w}\"")).collect();
        return Err(ParamError::new(
            *field,
            value_text(value),
            format!("must be one of {}", quoted.join(", ")),
        ));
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
    let (box_min, box_max) =
        crate::sim::adaptation::default_box(robot.half_width, robot.half_length);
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
        adaptation: match controller.adaptation {
            AdaptationName::Plain => AdaptationLaw::Plain,
            AdaptationName::Projection => AdaptationLaw::Projection,
            AdaptationName::Sigma => AdaptationLaw::Sigma,
            AdaptationName::Emod => AdaptationLaw::Emod,
        },
        theta_min: controller.theta_min.map_or(box_min, SVector::from),
        theta_max: controller.theta_max.map_or(box_max, SVector::from),
        sigma: controller.sigma,
        eta: controller.eta,
        freeze_when_saturated: controller.freeze_when_saturated,
        allocation: match controller.allocation {
            AllocationName::PseudoInverse => AllocationMethod::PseudoInverse,
            AllocationName::MinMax => AllocationMethod::MinMax,
        },
        allocation_weights: Vector4::from(controller.allocation_weights),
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
        integrator: match file.sim.integrator {
            schema::IntegratorName::Rk4 => Integrator::Rk4,
            schema::IntegratorName::Dopri5 => Integrator::Dopri5 {
                rtol: file.sim.rtol.unwrap_or(crate::sim::adaptive::DEFAULT_RTOL),
                atol: file.sim.atol.unwrap_or(crate::sim::adaptive::DEFAULT_ATOL),
            },
        },
        end_s: None,
        events: Vec::new(),
    })
}

/// Fills in `dopri5`'s default tolerances, so that a stored scenario says the ones it ran with; refuses
/// tolerances given to `rk4`, which has none.
fn resolve_integrator(sim: &mut schema::SimSection) -> Result<(), ParamError> {
    use crate::sim::adaptive::{DEFAULT_ATOL, DEFAULT_RTOL};
    match sim.integrator {
        schema::IntegratorName::Rk4 => {
            for (field, value) in [("sim.rtol", sim.rtol), ("sim.atol", sim.atol)] {
                if let Some(value) = value {
                    return Err(ParamError::new(
                        field,
                        value,
                        "applies only with sim.integrator = \"dopri5\" (rk4 has a fixed step, sim.dt)",
                    ));
                }
            }
        }
        schema::IntegratorName::Dopri5 => {
            sim.rtol.get_or_insert(DEFAULT_RTOL);
            sim.atol.get_or_insert(DEFAULT_ATOL);
        }
    }
    Ok(())
}

/// Checks duration and dt; returns the duration and the whole number of steps.
fn check_timing(duration_s: f64, dt_s: f64) -> Result<(f64, u64), ParamError> {
    let positive = |field: &str, value: f64| {
        if value.is_finite() && value > 0.0 {
            Ok(())
        } else if value.is_finite() {
            Err(ParamError::new(field, value, "must be positive (> 0 s)"))
        } else {
            Err(ParamError::new(
                field,
                value,
                "must be a finite number of seconds (> 0 s, not nan or inf)",
            ))
        }
    };
    positive("sim.duration", duration_s)?;
    positive("sim.dt", dt_s)?;
    if dt_s > duration_s {
        return Err(ParamError::new(
            "sim.dt",
            dt_s,
            format!("must not exceed sim.duration = {} s", number(duration_s)),
        ));
    }
    let exact_steps = duration_s / dt_s;
    let steps_f = exact_steps.round();
    if steps_f > MAX_STEPS as f64 {
        return Err(ParamError::new(
            "sim.duration",
            duration_s,
            format!(
                "needs {} steps of sim.dt = {} s; at most {MAX_STEPS} are allowed",
                number(steps_f),
                number(dt_s)
            ),
        ));
    }
    // Measured in steps, so the tolerance scales with dt: a millionth of a step is rounding, more is not.
    if (exact_steps - steps_f).abs() > WHOLE_STEP_TOLERANCE {
        return Err(ParamError::new(
            "sim.duration",
            duration_s,
            format!(
                "must be a whole number of steps of sim.dt = {} s (it is {} steps)",
                number(dt_s),
                number(exact_steps)
            ),
        ));
    }
    Ok((duration_s, steps_f as u64))
}

#[cfg(test)]
mod tests;
