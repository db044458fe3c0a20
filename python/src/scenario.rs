//! `Scenario`: a built-in, a file or TOML text, with `--set` overrides applied in order. It keeps its source
//! and overrides, so that a sweep or a render starts from exactly what the command line would read.

use crate::errors;
use mecanum_core::scenario::builtin;
use mecanum_core::scenario::{Scenario, Source};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};

/// A loaded, validated scenario.
#[pyclass(name = "Scenario", module = "mecanum_mrac._native", from_py_object)]
#[derive(Clone)]
pub struct PyScenario {
    /// What `-s` would be: the built-in name, the path, or `<text>` for TOML given as text.
    pub spec: String,
    /// Its text, as read.
    pub source: (String, String, String),
    /// `--set` arguments, in order.
    pub overrides: Vec<String>,
    /// The scenario they give.
    pub scenario: Scenario,
}

impl PyScenario {
    fn build(spec: String, source: Source, overrides: Vec<String>) -> PyResult<Self> {
        let scenario = Scenario::from_toml(&source.slug, &source.origin, &source.text, &overrides)
            .map_err(|e| errors::scenario(&e))?;
        Ok(Self {
            spec,
            source: (source.slug, source.origin, source.text),
            overrides,
            scenario,
        })
    }

    /// The scenario's text as the library's [`Source`].
    pub fn source(&self) -> Source {
        Source {
            slug: self.source.0.clone(),
            origin: self.source.1.clone(),
            text: self.source.2.clone(),
        }
    }
}

/// A Python value as the TOML value text of a `--set KEY=VALUE`.
fn toml_value(value: &Bound<'_, PyAny>) -> PyResult<String> {
    if value.is_instance_of::<PyBool>() {
        return Ok(if value.extract::<bool>()? {
            "true"
        } else {
            "false"
        }
        .to_string());
    }
    if value.is_instance_of::<PyInt>() {
        return Ok(value.extract::<i64>()?.to_string());
    }
    if value.is_instance_of::<PyFloat>() {
        let v: f64 = value.extract()?;
        // Shortest round-trip text; TOML spells the non-finite ones itself.
        return Ok(if v.is_nan() {
            "nan".to_string()
        } else if v.is_infinite() {
            if v > 0.0 { "inf" } else { "-inf" }.to_string()
        } else {
            format!("{v:?}")
        });
    }
    if value.is_instance_of::<PyString>() {
        let text: String = value.extract()?;
        return Ok(toml::Value::String(text).to_string());
    }
    if value.is_instance_of::<PyList>() || value.is_instance_of::<PyTuple>() {
        let items: Vec<String> = value
            .try_iter()?
            .map(|item| toml_value(&item?))
            .collect::<PyResult<_>>()?;
        return Ok(format!("[{}]", items.join(", ")));
    }
    // NumPy scalars and anything else that is a number.
    if let Ok(v) = value.extract::<f64>() {
        return Ok(format!("{v:?}"));
    }
    Err(errors::ScenarioError::new_err(format!(
        "cannot use a {} as a scenario value (give a number, bool, string or list)",
        value.get_type().name()?
    )))
}

#[pymethods]
impl PyScenario {
    /// Loads a built-in scenario by name or a scenario file by path, applying `overrides` (`"key=value"`
    /// strings, the `--set` grammar) in order.
    #[staticmethod]
    #[pyo3(signature = (spec, overrides = Vec::new()))]
    fn load(spec: String, overrides: Vec<String>) -> PyResult<Self> {
        let source = Source::find(&spec).map_err(|e| errors::scenario(&e))?;
        Self::build(spec, source, overrides)
    }

    /// A scenario from TOML text (missing fields take the defaults, as in a file).
    #[staticmethod]
    #[pyo3(signature = (text, name = "text".to_string()))]
    fn from_toml(text: String, name: String) -> PyResult<Self> {
        let source = Source {
            slug: name.clone(),
            origin: format!("<{name}>"),
            text,
        };
        Self::build(format!("<{name}>"), source, Vec::new())
    }

    /// Sets `key` to `value` (one `--set key=value`), or every `key: value` of a dict given alone, in order;
    /// returns the scenario itself, so calls chain. Raises `ScenarioError` with the command line's message,
    /// leaving the scenario as it was.
    #[pyo3(signature = (key, value = None))]
    fn set<'py>(
        mut slf: PyRefMut<'py, Self>,
        key: &Bound<'py, PyAny>,
        value: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<PyRefMut<'py, Self>> {
        let mut overrides = slf.overrides.clone();
        match (key.cast::<PyDict>(), value) {
            (Ok(values), None) => {
                for (k, v) in values.iter() {
                    let k: String = k.extract()?;
                    overrides.push(format!("{k}={}", toml_value(&v)?));
                }
            }
            (Err(_), Some(value)) => {
                let k: String = key.extract()?;
                overrides.push(format!("{k}={}", toml_value(value)?));
            }
            _ => {
                return Err(pyo3::exceptions::PyTypeError::new_err(
                    "set(key, value) or set({key: value, ...})",
                ));
            }
        }
        let built = Self::build(slf.spec.clone(), slf.source(), overrides)?;
        *slf = built;
        Ok(slf)
    }

    /// A copy of this scenario (what `set` changes is then its own).
    fn copy(&self) -> Self {
        self.clone()
    }

    fn __copy__(&self) -> Self {
        self.clone()
    }

    /// The scenario as TOML text that loads back to the same scenario.
    fn to_toml(&self) -> PyResult<String> {
        self.scenario
            .to_toml()
            .map_err(|e| errors::ScenarioError::new_err(e.to_string()))
    }

    /// The built-in name or file stem.
    #[getter]
    fn slug(&self) -> String {
        self.scenario.slug.clone()
    }

    /// The scenario's `name`.
    #[getter]
    fn name(&self) -> String {
        self.scenario.file.name.clone()
    }

    /// What `-s` would be.
    #[getter]
    fn spec(&self) -> String {
        self.spec.clone()
    }

    /// The `--set` arguments applied, in order.
    #[getter]
    fn overrides(&self) -> Vec<String> {
        self.overrides.clone()
    }

    /// Simulated duration, s.
    #[getter]
    fn duration_s(&self) -> f64 {
        self.scenario.duration_s
    }

    /// Integration step, s.
    #[getter]
    fn dt_s(&self) -> f64 {
        self.scenario.config.dt_s
    }

    /// Warnings worth reading (a slope the tyres cannot hold).
    fn warnings(&self) -> Vec<String> {
        self.scenario.warnings()
    }

    fn __repr__(&self) -> String {
        let sets: Vec<String> = self.overrides.iter().map(|o| format!("{o:?}")).collect();
        format!(
            "Scenario({:?}{}{})",
            self.spec,
            if sets.is_empty() { "" } else { ", " },
            sets.join(", ")
        )
    }

    /// Equal when they describe the same run (the same fields after overrides), whatever their source.
    fn __eq__(&self, other: &Self) -> bool {
        let (a, b) = (&self.scenario, &other.scenario);
        a.file == b.file && a.config == b.config && a.compare == b.compare
    }
}

/// The built-in scenarios: name → title, in the order `scenarios` lists them.
#[pyfunction]
pub fn scenarios() -> PyResult<Vec<(String, String)>> {
    builtin::BUILTIN
        .iter()
        .map(|b| {
            let scenario = Scenario::load(b.key, &[]).map_err(|e| errors::scenario(&e))?;
            Ok((b.key.to_string(), scenario.file.name.clone()))
        })
        .collect()
}
