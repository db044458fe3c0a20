//! Shareable links: a URL query naming a built-in scenario and `--set` overrides
//! (`?scenario=circle-slope&set=terrain.slope=0.25&set=controller.k=[120,120,120]`), read into a scenario with
//! the command line's messages for what is wrong, and written from the viewer's current settings.

use mecanum_core::scenario::{Scenario, Setting, builtin};
use percent_encoding::{AsciiSet, CONTROLS, percent_decode_str, utf8_percent_encode};

/// The scenario a link without `scenario=` opens (the desktop viewer's default).
pub const DEFAULT_SCENARIO: &str = "paper-slope";

/// The query parameters a link may carry.
const KEYS: &[&str] = &[
    "scenario",
    "set",
    "compare",
    "compare-set",
    "paused",
    "backend",
    "run",
];

/// Why a link could not be read or written.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum LinkError {
    /// A link names built-in scenarios only.
    #[error(
        "`{slug}` came from a file; a link can name only a built-in scenario: use \"Save as TOML\" to share it"
    )]
    FileScenario {
        /// The scenario's short name.
        slug: String,
    },
    /// The scenario (or its settings) could not be loaded or written: the message.
    #[error("{0}")]
    Scenario(String),
    /// A changed field a `set=` cannot carry (the events).
    #[error("a link cannot carry a change to `{field}`; use \"Save as TOML\"")]
    Unsayable {
        /// The field's dotted path.
        field: String,
    },
    /// A flag's value that is not a yes or a no.
    #[error("link: {key}={value}: expected 1 or 0 (or true/false, on/off)")]
    Flag {
        /// `compare` or `paused`.
        key: String,
        /// What it said.
        value: String,
    },
}

/// What a link asks for, as typed (nothing checked against the scenario yet).
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct LinkRequest {
    /// `scenario=`: a built-in scenario's name.
    pub scenario: Option<String>,
    /// Every `set=KEY=VALUE`, in order, as `--set` takes them.
    pub overrides: Vec<String>,
    /// `compare` (or `compare=1`): add the second robot.
    pub compare: bool,
    /// Every `compare-set=KEY=VALUE`, as `--compare-set` takes them.
    pub compare_overrides: Vec<String>,
    /// `paused` (or `paused=1`): start paused.
    pub paused: bool,
    /// `backend=webgpu|webgl2|auto`, as typed.
    pub backend: Option<String>,
    /// `run=URL`: a recording to fetch and open (relative to the page, or any URL the browser may fetch).
    pub run: Option<String>,
    /// What could not be read: unknown parameters, repeated ones, bad flags.
    pub errors: Vec<String>,
}

/// Reads a query string (with or without its leading `?`). `+` is a space and `%XX` a byte, as browsers
/// encode forms; a value keeps every `=` after the first.
pub fn parse_query(query: &str) -> LinkRequest {
    let mut request = LinkRequest::default();
    let query = query.strip_prefix('?').unwrap_or(query);
    for pair in query.split('&').filter(|p| !p.is_empty()) {
        let (raw_key, raw_value) = pair.split_once('=').unwrap_or((pair, ""));
        let (key, value) = (decode(raw_key), decode(raw_value));
        match key.as_str() {
            "scenario" if request.scenario.is_some() => request
                .errors
                .push("link: `scenario=` is given twice; a link opens one scenario".to_string()),
            "scenario" => request.scenario = Some(value),
            "set" => request.overrides.push(value),
            "compare-set" => request.compare_overrides.push(value),
            "compare" => match flag(&key, &value) {
                Ok(on) => request.compare = on,
                Err(e) => request.errors.push(e.to_string()),
            },
            "paused" => match flag(&key, &value) {
                Ok(on) => request.paused = on,
                Err(e) => request.errors.push(e.to_string()),
            },
            "backend" => request.backend = Some(value),
            "run" if request.run.is_some() => request
                .errors
                .push("link: `run=` is given twice; a link opens one recording".to_string()),
            "run" => request.run = Some(value),
            other => request.errors.push(format!(
                "link: unknown parameter `{other}`{} (valid: {})",
                nearest(other, KEYS).map_or(String::new(), |n| format!("; did you mean `{n}`?")),
                KEYS.join(", ")
            )),
        }
    }
    request
}

/// The scenario a link opens: its built-in scenario with every `set=` that is valid applied in order; each
/// one that is not is left out and its message (the command line's) returned. An unknown scenario opens
/// [`DEFAULT_SCENARIO`].
pub fn scenario_from_link(request: &LinkRequest) -> (Scenario, Vec<String>) {
    let mut errors = request.errors.clone();
    let name = match request.scenario.as_deref() {
        None => DEFAULT_SCENARIO,
        Some(name) if builtin::find(name).is_some() => name,
        Some(name) => {
            let keys: Vec<&str> = builtin::BUILTIN.iter().map(|b| b.key).collect();
            errors.push(format!(
                "scenario={name}: not a built-in scenario{} (built-in scenarios: {}); opened {DEFAULT_SCENARIO}",
                nearest(name, &keys).map_or(String::new(), |n| format!("; did you mean `{n}`?")),
                keys.join(", ")
            ));
            DEFAULT_SCENARIO
        }
    };
    let mut accepted: Vec<String> = Vec::new();
    let mut scenario = None;
    for argument in &request.overrides {
        accepted.push(argument.clone());
        match Scenario::load(name, &accepted) {
            Ok(s) => scenario = Some(s),
            Err(e) => {
                accepted.pop();
                errors.push(mecanum_core::error_text(&e));
            }
        }
    }
    let scenario = match scenario {
        Some(s) => s,
        None => match Scenario::load(name, &[]) {
            Ok(s) => s,
            // Built-in scenarios are valid (tests/scenarios.rs loads every one).
            Err(e) => unreachable!("built-in scenario {name} is invalid: {e}"),
        },
    };
    (scenario, errors)
}

/// The second robot's settings a link asks for (`compare-set=`), each that parses; the messages of those that
/// do not.
pub fn compare_settings(request: &LinkRequest) -> (Vec<Setting>, Vec<String>) {
    let mut settings = Vec::new();
    let mut errors = Vec::new();
    for argument in &request.compare_overrides {
        match Setting::parse("compare-set=", argument) {
            Ok(s) => settings.push(s),
            Err(e) => errors.push(mecanum_core::error_text(&e)),
        }
    }
    (settings, errors)
}

/// The link query (`scenario=…&set=…`, no `?`) that reopens `edited`: `scenario`'s built-in with a `set=` for
/// every field of `edited` that differs from it.
///
/// # Errors
/// [`LinkError`]: the scenario is not a built-in one, or a field differs in a way `--set` cannot say (the
/// events).
pub fn link_query(
    slug: &str,
    edited: &mecanum_core::scenario::schema::ScenarioFile,
) -> Result<String, LinkError> {
    if builtin::find(slug).is_none() {
        return Err(LinkError::FileScenario {
            slug: slug.to_string(),
        });
    }
    let base =
        Scenario::load(slug, &[]).map_err(|e| LinkError::Scenario(mecanum_core::error_text(&e)))?;
    let base = base.edited_file(&base.config.plant, &base.config.controller);
    let table = |file: &mecanum_core::scenario::schema::ScenarioFile| {
        toml::Table::try_from(file)
            .map_err(|e| LinkError::Scenario(format!("cannot write the settings as a link: {e}")))
    };
    let (base, edited) = (table(&base)?, table(edited)?);
    let mut sets = Vec::new();
    differences("", &base, &edited, &mut sets)?;
    let mut query = format!("scenario={}", encode(slug));
    for (key, value) in sets {
        query.push_str(&format!("&set={}={}", encode(&key), encode(&value)));
    }
    Ok(query)
}

/// The query of a link that opens the recording at `url` (`run=URL`).
pub fn run_query(url: &str) -> String {
    format!("run={}", encode(url))
}

/// `KEY=VALUE` for every leaf of `edited` that `base` lacks or holds with another value.
fn differences(
    prefix: &str,
    base: &toml::Table,
    edited: &toml::Table,
    out: &mut Vec<(String, String)>,
) -> Result<(), LinkError> {
    for (key, value) in edited {
        let path = if prefix.is_empty() {
            key.clone()
        } else {
            format!("{prefix}.{key}")
        };
        match (base.get(key), value) {
            (Some(toml::Value::Table(b)), toml::Value::Table(e)) => differences(&path, b, e, out)?,
            (Some(b), e) if b == e => {}
            (_, toml::Value::Table(e)) => differences(&path, &toml::Table::new(), e, out)?,
            (_, e) if path == "name" || path == "description" => {
                let _ = e;
            }
            (_, e) if contains_table(e) => return Err(LinkError::Unsayable { field: path }),
            (_, e) => out.push((path, compact(e))),
        }
    }
    Ok(())
}

fn contains_table(value: &toml::Value) -> bool {
    match value {
        toml::Value::Table(_) => true,
        toml::Value::Array(items) => items.iter().any(contains_table),
        _ => false,
    }
}

/// A value as `--set` reads it, without spaces: `0.25`, `[120,120,120]`, `"sigma"`, `true`.
fn compact(value: &toml::Value) -> String {
    match value {
        toml::Value::Array(items) => {
            let inner: Vec<String> = items.iter().map(compact).collect();
            format!("[{}]", inner.join(","))
        }
        // Shortest text that reads back to the same f64 (a whole number keeps its `.0`, staying a float).
        toml::Value::Float(x) if x.is_finite() => format!("{x:?}"),
        other => other.to_string(),
    }
}

/// What a query value must escape: controls, space and what ends or changes a parameter (`&`, `#`, `+`, `%`),
/// plus what some mail and chat programs break links at. `=`, `[`, `]`, `,` and `.` stay readable.
const QUERY_VALUE: &AsciiSet = &CONTROLS
    .add(b' ')
    .add(b'"')
    .add(b'#')
    .add(b'%')
    .add(b'&')
    .add(b'+')
    .add(b'<')
    .add(b'>')
    .add(b'`')
    .add(b'{')
    .add(b'}')
    .add(b'|')
    .add(b'\\')
    .add(b'^');

fn encode(text: &str) -> String {
    utf8_percent_encode(text, QUERY_VALUE).to_string()
}

fn decode(text: &str) -> String {
    percent_decode_str(&text.replace('+', " "))
        .decode_utf8_lossy()
        .into_owned()
}

fn flag(key: &str, value: &str) -> Result<bool, LinkError> {
    match value {
        "" | "1" | "true" | "on" => Ok(true),
        "0" | "false" | "off" => Ok(false),
        other => Err(LinkError::Flag {
            key: key.to_string(),
            value: other.to_string(),
        }),
    }
}

fn nearest<'a>(name: &str, candidates: &[&'a str]) -> Option<&'a str> {
    candidates
        .iter()
        .map(|c| (strsim::jaro_winkler(name, c), *c))
        .filter(|(score, _)| *score > 0.8)
        .max_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, c)| c)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_documented_example_parses_raw_and_encoded() {
        let raw = parse_query(
            "?scenario=circle-slope&set=terrain.slope=0.25&set=controller.k=[120,120,120]",
        );
        let encoded = parse_query(
            "scenario=circle-slope&set=terrain.slope%3D0.25&set=controller.k%3D%5B120%2C120%2C120%5D",
        );
        assert_eq!(raw, encoded);
        assert_eq!(raw.scenario.as_deref(), Some("circle-slope"));
        assert_eq!(
            raw.overrides,
            ["terrain.slope=0.25", "controller.k=[120,120,120]"]
        );
        assert!(raw.errors.is_empty());
    }

    #[test]
    fn unknown_and_repeated_parameters_are_named() {
        let r = parse_query("senario=x&scenario=a&scenario=b&compare=maybe");
        assert_eq!(r.errors.len(), 3, "{:?}", r.errors);
        assert!(
            r.errors[0].contains("`senario`") && r.errors[0].contains("did you mean `scenario`")
        );
        assert!(r.errors[1].contains("twice"));
        assert!(r.errors[2].contains("compare=maybe"));
    }

    #[test]
    fn valid_sets_apply_and_invalid_ones_give_the_command_line_message() {
        let r = parse_query(
            "scenario=circle-slope&set=terrain.slope=0.25&set=terrain.slop=1&set=terrain.slope=5",
        );
        let (scenario, errors) = scenario_from_link(&r);
        assert_eq!(scenario.slug, "circle-slope");
        assert_eq!(scenario.config.plant.slope_rad, 0.25);
        assert_eq!(errors.len(), 2, "{errors:?}");
        let cli = Scenario::load("circle-slope", &["terrain.slop=1".to_string()])
            .err()
            .map(|e| mecanum_core::error_text(&e));
        assert_eq!(errors[0], cli.unwrap_or_default());
        assert!(
            errors[1].starts_with("terrain.slope = 5: must satisfy"),
            "{}",
            errors[1]
        );
    }

    #[test]
    fn an_unknown_scenario_suggests_and_opens_the_default() {
        let (scenario, errors) = scenario_from_link(&parse_query("scenario=circle-slop"));
        assert_eq!(scenario.slug, DEFAULT_SCENARIO);
        assert!(
            errors[0].contains("did you mean `circle-slope`"),
            "{errors:?}"
        );
    }

    #[test]
    fn a_written_link_reopens_the_same_settings() {
        let base = Scenario::load("icy-slope", &[]).expect("built-in");
        let mut plant = base.config.plant.clone();
        plant.slope_rad = 0.123_456_789;
        plant.cog_m = [0.031, -0.02];
        let mut controller = base.config.controller.clone();
        controller.gains.k[1] = 77.5;
        controller.adaptation = mecanum_core::sim::AdaptationLaw::Sigma;
        let edited = base.edited_file(&plant, &controller);
        let query = link_query("icy-slope", &edited).expect("link");
        assert!(!query.contains(' '), "{query}");
        let (reopened, errors) = scenario_from_link(&parse_query(&query));
        assert!(errors.is_empty(), "{errors:?} from {query}");
        assert_eq!(reopened.config.plant, plant, "{query}");
        assert_eq!(reopened.config.controller, controller, "{query}");
        // Nothing changed: the link is the scenario alone.
        let same = base.edited_file(&base.config.plant, &base.config.controller);
        assert_eq!(
            link_query("icy-slope", &same).as_deref(),
            Ok("scenario=icy-slope")
        );
    }

    #[test]
    fn a_file_scenario_cannot_be_linked() {
        let base = Scenario::load("paper-slope", &[]).expect("built-in");
        let file = base.edited_file(&base.config.plant, &base.config.controller);
        let err = link_query("my-robot", &file).expect_err("not built-in");
        assert!(err.to_string().contains("Save as TOML"), "{err}");
    }
}
