//! `manifest.json` (and `manifest.shard-I-of-N.json`): what a sweep was, typed, as it is written and read back
//! by `sweep-merge` and the viewer's "Open sweep…".

use serde::{Deserialize, Serialize};

/// What identifies a sweep: the base scenario (its text, so a file edited later changes nothing), the
/// overrides, the keys and specs, the sampling and the crate version. Its hash is
/// [`SweepSpec::hash`]; shards of one sweep carry the same one.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepSpec {
    /// `-s` as given: a built-in name or a path.
    pub scenario: String,
    /// The base scenario's TOML text.
    pub scenario_toml: String,
    /// The `--set` overrides, in order.
    pub set: Vec<String>,
    /// Each `--vary` as `KEY=SPEC`.
    pub vary: Vec<String>,
    /// `--random N --seed S`, or none for the grid.
    pub random: Option<RandomSpec>,
    /// Number of points.
    pub points: u64,
    /// The version of this tool that ran it.
    pub crate_version: String,
}

/// `--random N --seed S`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RandomSpec {
    /// Points drawn.
    pub n: u64,
    /// The seed.
    pub seed: u64,
}

/// A shard's place in its sweep, and what it wrote (so that `sweep-merge` can tell its table was not
/// changed or cut since).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShardInfo {
    /// I of `--shard I/N`.
    pub index: u64,
    /// N.
    pub count: u64,
    /// Rows in its table.
    pub rows: u64,
    /// [`super::fnv1a64`] of its table's bytes, hex.
    pub table_check: String,
}

/// The version of a sweep manifest's schema, its first field: CHANGELOG.md names every change of it.
pub const MANIFEST_SCHEMA_VERSION: u32 = 1;

/// A sweep's manifest.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepManifest {
    /// [`MANIFEST_SCHEMA_VERSION`] when written; 0 for a manifest written before the field existed.
    #[serde(default)]
    pub schema_version: u32,
    /// What was swept.
    pub spec: SweepSpec,
    /// [`SweepSpec::hash`].
    pub spec_hash: String,
    /// The varied keys (the table's columns after `point`).
    pub keys: Vec<String>,
    /// The metrics of the heat map, first first.
    pub metrics: Vec<String>,
    /// Random samples rather than a grid.
    pub random: bool,
    /// The base scenario's short name.
    pub name: String,
    /// For a shard: which, and what it wrote; none for a whole sweep (or a merged one).
    pub shard: Option<ShardInfo>,
}

impl SweepSpec {
    /// A 64-bit FNV-1a hash of the spec as compact JSON, hex.
    pub fn hash(&self) -> String {
        let text = serde_json::to_string(self).unwrap_or_default();
        format!("{:016x}", super::fnv1a64(text.as_bytes()))
    }
}

impl SweepManifest {
    /// The manifest as written: pretty JSON with a final line break.
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut bytes = serde_json::to_vec_pretty(self).unwrap_or_default();
        bytes.push(b'\n');
        bytes
    }
}
