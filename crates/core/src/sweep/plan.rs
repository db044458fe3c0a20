//! The points of a sweep: the full grid of the `--vary` values (first key outermost) or `--random N` samples,
//! each turned into `--set` overrides on the base scenario, so that a point is exactly what `simulate --set`
//! would run.

use super::SweepError;
use super::manifest::{RandomSpec, SweepManifest, SweepSpec};
use super::spec::Vary;
use crate::scenario::path::Index;
use crate::scenario::{Scenario, ScenarioError, Setting, Source, schema};
use toml::Value;

/// Points a sweep may have without `--yes`.
pub const MAX_POINTS_UNASKED: u64 = 1_000_000;
/// Points a sweep may have at all: its table is held in memory to be written in grid order.
pub const MAX_POINTS: u64 = 10_000_000;

/// What to sweep.
#[derive(Debug, Clone)]
pub struct Plan {
    /// The scenario as given (`-s`).
    pub scenario: String,
    /// Its `--set` overrides.
    pub sets: Vec<String>,
    /// The varied keys, in order.
    pub varies: Vec<Vary>,
    /// `--random N --seed S`, instead of the grid.
    pub random: Option<(u64, u64)>,
    slug: String,
    origin: String,
    text: String,
    /// Number of points.
    pub points: u64,
}

fn nearest_field(field: &str) -> String {
    let best = schema::FIELDS
        .iter()
        .filter(|(_, kind)| *kind == schema::FieldKind::Value)
        .map(|(p, _)| *p)
        .min_by_key(|p| strsim::levenshtein(p, field));
    match best {
        Some(p) => format!("did you mean `{p}`?"),
        None => String::new(),
    }
}

fn lookup(table: &toml::Table, path: &str) -> Option<Value> {
    let mut segments = path.split('.');
    let mut value = table.get(segments.next()?)?;
    for segment in segments {
        value = value.as_table()?.get(segment)?;
    }
    Some(value.clone())
}

/// Whether two index lists on one field may name one element: they do unless, at some place, both name
/// different elements.
fn may_overlap(a: &[Index], b: &[Index]) -> bool {
    !a.iter()
        .zip(b)
        .any(|(x, y)| matches!((x, y), (Index::One(i), Index::One(j)) if i != j))
}

/// Refuses two `--vary` that set the same value: the same key twice, or a whole vector beside one of its
/// elements, or `[*]` beside any other key on that field.
fn check_overlaps(varies: &[Vary]) -> Result<(), SweepError> {
    for (j, later) in varies.iter().enumerate() {
        for earlier in &varies[..j] {
            if earlier.path.field() != later.path.field()
                || !may_overlap(earlier.path.indices(), later.path.indices())
            {
                continue;
            }
            let why = if earlier.key == later.key {
                "is given twice; give each key once".to_string()
            } else {
                format!(
                    "sets a value that --vary {} also sets; give each element once",
                    earlier.key
                )
            };
            return Err(SweepError::Key {
                key: later.key.clone(),
                why,
            });
        }
    }
    Ok(())
}

/// splitmix64: a fixed, portable sequence, so `--random N --seed S` draws the same points everywhere.
fn splitmix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

impl Plan {
    /// Checks the keys against the base scenario and counts the points.
    ///
    /// # Errors
    /// An unreadable or invalid base scenario, an unknown key (with the nearest valid name), an index on a
    /// field that is not a vector or beyond its length, no `--vary`, more than 10⁶ points without `yes`.
    pub fn new(
        scenario: &str,
        sets: &[String],
        varies: Vec<Vary>,
        random: Option<(u64, u64)>,
        yes: bool,
    ) -> Result<Self, SweepError> {
        Self::with_source(scenario, Source::find(scenario)?, sets, varies, random, yes)
    }

    /// As [`Plan::new`], with the scenario's text already read.
    ///
    /// # Errors
    /// As [`Plan::new`].
    pub fn with_source(
        scenario: &str,
        source: Source,
        sets: &[String],
        varies: Vec<Vary>,
        random: Option<(u64, u64)>,
        yes: bool,
    ) -> Result<Self, SweepError> {
        let Source { slug, origin, text } = source;
        let base_scenario = Scenario::from_toml(&slug, &origin, &text, sets)?;
        if varies.is_empty() {
            return Err(SweepError::Usage(
                "give at least one --vary KEY=SPEC".to_string(),
            ));
        }
        let table = toml::Table::try_from(&base_scenario.file)
            .map_err(|e| SweepError::Usage(format!("the scenario does not serialise: {e}")))?;
        for v in &varies {
            let field = v.path.field();
            let why = match schema::field_kind(&field) {
                None => Some(format!("no such field; {}", nearest_field(&field))),
                Some(schema::FieldKind::Value)
                    if ![
                        "name",
                        "description",
                        "events",
                        "compare.label",
                        "compare.set",
                    ]
                    .contains(&field.as_str()) =>
                {
                    None
                }
                Some(_) => Some(
                    "is not a value that can be varied (give a numeric, vector or switch field)"
                        .to_string(),
                ),
            };
            if let Some(why) = why {
                return Err(SweepError::Key {
                    key: v.key.clone(),
                    why,
                });
            }
            // An index must name elements the base scenario's value has.
            if !v.path.is_whole() {
                let value = lookup(&table, &field);
                let selected = match &value {
                    Some(value) => v.path.select(value).map(drop).map_err(|e| e.to_string()),
                    None => Err("has no value".to_string()),
                };
                if let Err(why) = selected {
                    let why = match value {
                        Some(Value::Array(a)) => match v.path.indices().first() {
                            Some(Index::One(i)) if *i >= a.len() => {
                                format!("index {i} is beyond the {} elements of {field}", a.len())
                            }
                            _ => format!("{field} {why}"),
                        },
                        _ => format!("{field} is not a vector, so it has no elements"),
                    };
                    return Err(SweepError::Key {
                        key: v.key.clone(),
                        why,
                    });
                }
            }
        }
        check_overlaps(&varies)?;
        let points = match random {
            Some((n, _)) => u128::from(n),
            None => varies
                .iter()
                .try_fold(1_u128, |acc, v| acc.checked_mul(v.values.len() as u128))
                .unwrap_or(u128::MAX),
        };
        let count_text = || {
            if points == u128::MAX {
                let product: f64 = varies.iter().map(|v| v.values.len() as f64).product();
                format!("about {product:e}")
            } else {
                points.to_string()
            }
        };
        if points == 0 {
            return Err(SweepError::Usage(
                "--random 0: N must be at least 1".to_string(),
            ));
        }
        if points > u128::from(MAX_POINTS) {
            return Err(SweepError::Usage(format!(
                "the sweep has {} points; at most {MAX_POINTS} can be run, even with --yes (the table is held \
                 in memory): split it into several sweeps",
                count_text()
            )));
        }
        if points > u128::from(MAX_POINTS_UNASKED) && !yes {
            return Err(SweepError::Usage(format!(
                "the sweep has {} points, more than {MAX_POINTS_UNASKED}; add --yes to run it anyway (at most \
                 {MAX_POINTS})",
                count_text()
            )));
        }
        let points = points as u64;
        Ok(Self {
            scenario: scenario.to_string(),
            sets: sets.to_vec(),
            varies,
            random,
            slug,
            origin,
            text,
            points,
        })
    }

    /// The base scenario's short name.
    pub fn slug(&self) -> &str {
        &self.slug
    }

    /// The varied values of point `index` (grid order: the first key outermost).
    pub fn values(&self, index: u64) -> Vec<Value> {
        match self.random {
            Some((_, seed)) => self
                .varies
                .iter()
                .enumerate()
                .map(|(j, v)| {
                    let bits = splitmix(splitmix(seed ^ splitmix(index)) ^ j as u64);
                    v.values.sample((bits >> 11) as f64 / (1_u64 << 53) as f64)
                })
                .collect(),
            None => {
                let mut rest = index;
                let mut out = vec![Value::Boolean(false); self.varies.len()];
                for (j, v) in self.varies.iter().enumerate().rev() {
                    let n = v.values.len() as u64;
                    out[j] = v.values.at((rest % n) as usize);
                    rest /= n;
                }
                out
            }
        }
    }

    /// The settings that make point `values` of the base scenario: the `--set`s, then each key's value
    /// (several keys on one vector compose, each setting its elements).
    ///
    /// # Errors
    /// A `--set` that does not parse (the plan's were parsed when it was made).
    pub fn settings(&self, values: &[Value]) -> Result<Vec<Setting>, ScenarioError> {
        let mut out = self
            .sets
            .iter()
            .map(|s| Setting::set(s))
            .collect::<Result<Vec<_>, _>>()?;
        out.extend(point_settings(&self.varies, values));
        Ok(out)
    }

    /// The scenario of point `index`.
    ///
    /// # Errors
    /// The point is not a valid scenario (its message names the field).
    pub fn scenario(&self, index: u64) -> Result<Scenario, ScenarioError> {
        let settings = self.settings(&self.values(index))?;
        Scenario::from_toml_with(&self.slug, &self.origin, &self.text, &settings)
    }

    /// The point's values as text, `key = value` joined by commas, for messages.
    pub fn describe(&self, index: u64) -> String {
        let parts: Vec<String> = self
            .varies
            .iter()
            .zip(self.values(index))
            .map(|(v, value)| format!("{} = {value}", v.key))
            .collect();
        parts.join(", ")
    }

    /// What identifies this sweep (the manifest's `spec`).
    pub fn spec(&self) -> SweepSpec {
        SweepSpec {
            scenario: self.scenario.clone(),
            scenario_toml: self.text.clone(),
            set: self.sets.clone(),
            vary: self
                .varies
                .iter()
                .map(|v| format!("{}={}", v.key, v.spec))
                .collect(),
            random: self.random.map(|(n, seed)| RandomSpec { n, seed }),
            points: self.points,
            crate_version: env!("CARGO_PKG_VERSION").to_string(),
        }
    }

    /// [`SweepSpec::hash`] of [`Plan::spec`]: shards of one sweep carry the same one.
    pub fn spec_hash(&self) -> String {
        self.spec().hash()
    }

    /// The plan a manifest describes, from the scenario text it recorded (a file edited since changes
    /// nothing).
    ///
    /// # Errors
    /// The spec does not parse or describes an invalid sweep.
    pub fn from_manifest(manifest: &SweepManifest) -> Result<Self, SweepError> {
        let spec = &manifest.spec;
        let varies = spec
            .vary
            .iter()
            .map(|v| Vary::parse(v))
            .collect::<Result<Vec<_>, _>>()?;
        let source = Source {
            slug: manifest.name.clone(),
            origin: spec.scenario.clone(),
            text: spec.scenario_toml.clone(),
        };
        Self::with_source(
            &spec.scenario,
            source,
            &spec.set,
            varies,
            spec.random.map(|r| (r.n, r.seed)),
            true,
        )
    }
}

/// The settings that give `values` to the keys of `varies`, each quoting its `--vary` in messages.
pub fn point_settings(varies: &[Vary], values: &[Value]) -> Vec<Setting> {
    varies
        .iter()
        .zip(values)
        .map(|(v, value)| {
            Setting::new(
                v.path.clone(),
                value.clone(),
                format!("`--vary {}={}`", v.key, v.spec),
            )
        })
        .collect()
}
