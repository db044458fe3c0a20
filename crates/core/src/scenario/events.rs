//! A scenario's `[[events]]`, checked at load and turned into the simulation's events: each is applied to the
//! scenario as it stands after the events before it, and the result must be a valid scenario, so a payload
//! that would lift a wheel or an inertia below m·|cog|² is refused naming the event.

use super::schema::{EVENT_FIELDS, PayloadSection, ScenarioFile};
use super::{ScenarioError, WHOLE_STEP_TOLERANCE, set_path, to_config};
use crate::sim::{ControllerChange, Event, ParamError, PlantChange};
use crate::text::{clip, format_list, number};
use nalgebra::{SVector, Vector3};
use toml::{Table, Value};

/// The file's events, in order, as the simulation takes them.
///
/// # Errors
/// [`ScenarioError::Event`] naming the event by index and label: a time outside the run, not a whole number
/// of steps or before the previous event's; a field an event may not set; an invalid value or resulting
/// scenario; a non-finite impulse; an event that does nothing.
pub(super) fn resolve(file: &ScenarioFile, duration_s: f64) -> Result<Vec<Event>, ScenarioError> {
    if file.events.is_empty() {
        return Ok(Vec::new());
    }
    if file.events.len() > super::MAX_EVENTS {
        return Err(ParamError::new(
            "events",
            format!("{} events", file.events.len()),
            format!("a scenario holds at most {} events", super::MAX_EVENTS),
        )
        .into());
    }
    let mut table = match Value::try_from(file) {
        Ok(Value::Table(table)) => table,
        _ => Table::new(),
    };
    table.remove("events");
    table.remove("compare");
    let dt = file.sim.dt;
    let mut previous_s = 0.0;
    let mut events = Vec::new();
    for (index, section) in file.events.iter().enumerate() {
        let name = match &section.label {
            Some(label) => format!("\"{}\"", clip(label)),
            None => format!("at {} s", number(section.at)),
        };
        let wrap = |source: ScenarioError| ScenarioError::Event {
            index,
            name: name.clone(),
            source: Box::new(source),
        };
        let step =
            check_time(section.at, previous_s, duration_s, dt).map_err(|e| wrap(e.into()))?;
        previous_s = section.at;
        let mut set = section.set.clone().unwrap_or_default();
        if set.is_empty() && section.impulse.is_none() && section.payload.is_none() {
            return Err(wrap(
                ParamError::new(
                    "set",
                    "{}",
                    "an event must change something: give `set`, `impulse`, `payload` or several",
                )
                .into(),
            ));
        }
        if let Some(payload) = &section.payload {
            payload_sets(&table, payload, &mut set).map_err(|e| wrap(e.into()))?;
        }
        for (key, value) in &set {
            if !EVENT_FIELDS.contains(&key.as_str()) {
                return Err(wrap(
                    ParamError::new(
                        clip(key),
                        super::value_text(value),
                        format!(
                            "an event cannot change this field; it may set {}",
                            EVENT_FIELDS.join(", ")
                        ),
                    )
                    .into(),
                ));
            }
            let origin = "the event's `set`";
            let path = super::path::FieldPath::parse(key).map_err(|source| {
                wrap(ScenarioError::Path {
                    origin: origin.to_string(),
                    source,
                })
            })?;
            set_path(&mut table, origin, &path, value.clone()).map_err(&wrap)?;
        }
        super::check_choices(&table).map_err(|e| wrap(e.into()))?;
        let after: ScenarioFile = serde_path_to_error::deserialize(Value::Table(table.clone()))
            .map_err(|e| {
                wrap(ScenarioError::Type {
                    origin: "the event's `set`".to_string(),
                    field: e.path().to_string(),
                    message: super::serde_message(
                        e.inner().to_string().lines().next().unwrap_or_default(),
                    ),
                })
            })?;
        // A check that fails on a field the event did not set blames the one it did (inertia ← mass).
        let keys: Vec<&str> = set.keys().map(String::as_str).collect();
        let blamed = |e: ParamError| wrap(super::blame(e, &table, &keys, &[]).into());
        let config = to_config(&after).map_err(blamed)?;
        crate::sim::model::Model::new(config.plant.clone()).map_err(blamed)?;
        config.controller.validate().map_err(blamed)?;
        let impulse = match section.impulse {
            Some(j) if j.iter().all(|x| x.is_finite()) => Some(Vector3::from(j)),
            Some(j) => {
                return Err(wrap(
                    ParamError::new(
                        "impulse",
                        format_list(&j),
                        "must be three finite numbers (N·s, N·s, N·m·s)",
                    )
                    .into(),
                ));
            }
            None => None,
        };
        let has = |key: &str| set.contains_key(key);
        let (p, c) = (&config.plant, &config.controller);
        events.push(Event {
            step,
            label: section.label.clone().unwrap_or_default(),
            plant: PlantChange {
                mass_kg: has("robot.mass").then_some(p.mass_kg),
                inertia_kg_m2: has("robot.inertia").then_some(p.inertia_kg_m2),
                cog_m: has("robot.cog").then_some(p.cog_m),
                slope_rad: has("terrain.slope").then_some(p.slope_rad),
                friction: has("terrain.friction").then_some(p.friction),
                gravity_m_s2: has("terrain.gravity").then_some(p.gravity_m_s2),
            },
            controller: ControllerChange {
                lambda: has("controller.lambda").then_some(c.gains.lambda),
                k: has("controller.k").then_some(c.gains.k),
                gamma: has("controller.gamma").then_some(SVector::from(c.gains.gamma)),
                adapt: has("controller.adapt").then_some(c.adapt),
                regressor: has("controller.regressor").then_some(c.regressor),
                adaptation: has("controller.adaptation").then_some(c.adaptation),
                theta_min: has("controller.theta_min").then_some(c.theta_min),
                theta_max: has("controller.theta_max").then_some(c.theta_max),
                sigma: has("controller.sigma").then_some(c.sigma),
                eta: has("controller.eta").then_some(c.eta),
                freeze_when_saturated: has("controller.freeze_when_saturated")
                    .then_some(c.freeze_when_saturated),
                allocation: has("controller.allocation").then_some(c.allocation),
                allocation_weights: has("controller.allocation_weights")
                    .then_some(c.allocation_weights),
            },
            impulse_body: impulse,
        });
    }
    Ok(events)
}

/// Adds the CoG and the inertia a sliding payload gives (from the scenario as it stands before the event) to
/// the event's `set`.
fn payload_sets(
    table: &Table,
    payload: &PayloadSection,
    set: &mut Table,
) -> Result<(), ParamError> {
    for key in ["robot.mass", "robot.cog", "robot.inertia"] {
        if set.contains_key(key) {
            return Err(ParamError::new(
                "payload",
                format!("with set {key}"),
                "a payload's move sets robot.cog and robot.inertia itself; give one or the other",
            ));
        }
    }
    let before: ScenarioFile = serde_path_to_error::deserialize(Value::Table(table.clone()))
        .map_err(|e| {
            ParamError::new(
                "payload",
                e.to_string(),
                "the scenario before it is invalid",
            )
        })?;
    let plant = to_config(&before)?.plant;
    let numbers = [
        payload.mass,
        payload.from[0],
        payload.from[1],
        payload.to[0],
        payload.to[1],
    ];
    if !numbers.iter().all(|v| v.is_finite()) {
        return Err(ParamError::new(
            "payload",
            format_list(&numbers),
            "mass, from and to must be finite numbers (kg, m, m)",
        ));
    }
    if !(payload.mass > 0.0 && payload.mass < plant.mass_kg) {
        return Err(ParamError::new(
            "payload.mass",
            payload.mass,
            format!(
                "must lie between 0 and the robot's mass {} kg, of which the payload is a part",
                number(plant.mass_kg)
            ),
        ));
    }
    let (lx, ly) = (plant.half_width_m, plant.half_length_m);
    for (name, p) in [("payload.from", payload.from), ("payload.to", payload.to)] {
        if p[0].abs() > lx || p[1].abs() > ly {
            return Err(ParamError::new(
                name,
                format_list(&p),
                format!(
                    "must lie on the robot: |x| ≤ robot.half_width = {} m, |y| ≤ robot.half_length = {} m",
                    number(lx),
                    number(ly)
                ),
            ));
        }
    }
    let change = crate::sim::payload_moved(&plant, payload.mass, payload.from, payload.to);
    if let (Some([x, y]), Some(inertia)) = (change.cog_m, change.inertia_kg_m2) {
        set.insert(
            "robot.cog".to_string(),
            Value::Array(vec![Value::Float(x), Value::Float(y)]),
        );
        set.insert("robot.inertia".to_string(), Value::Float(inertia));
    }
    Ok(())
}

/// The step of an event at `at_s`: within the run, not before `previous_s`, on a whole step.
fn check_time(at_s: f64, previous_s: f64, duration_s: f64, dt_s: f64) -> Result<u64, ParamError> {
    if !(at_s.is_finite() && (0.0..=duration_s).contains(&at_s)) {
        return Err(ParamError::new(
            "at",
            at_s,
            format!(
                "must lie between 0 and the scenario's duration {} s",
                number(duration_s)
            ),
        ));
    }
    if at_s < previous_s {
        return Err(ParamError::new(
            "at",
            at_s,
            format!(
                "must not come before the previous event's {} s (events are listed in order of time)",
                number(previous_s)
            ),
        ));
    }
    let exact = at_s / dt_s;
    let steps = exact.round();
    if (exact - steps).abs() > WHOLE_STEP_TOLERANCE {
        return Err(ParamError::new(
            "at",
            at_s,
            format!(
                "must be a whole number of steps of sim.dt = {} s",
                number(dt_s)
            ),
        ));
    }
    Ok(steps as u64)
}
