//! Live events: the buttons that fire a payload shift, a push or ice at both robots now (the controller is
//! not told).

use super::{AtMoment, Cx, Feature, Place};
use crate::features::Action;
use crate::session::Session;
use mecanum_core::sim::{Event, PlantChange, payload_moved};
use nalgebra::Vector3;

/// The settings of the live-event buttons.
#[derive(Debug, Clone, PartialEq)]
pub struct EventSettings {
    /// The payload "shift payload" slides: its mass (kg, part of the robot's) …
    pub payload_kg: f64,
    /// … and how far it slides, body frame (m); the CoG and the inertia follow (`sim::payload_moved`).
    pub payload_move_m: [f64; 2],
    /// The size of "push", N·s.
    pub push_n_s: f64,
    /// Its direction in the body frame, degrees from +x (right) towards +y (forward).
    pub push_direction_deg: f64,
    /// The friction "ice" sets.
    pub ice_friction: f64,
}

impl Default for EventSettings {
    fn default() -> Self {
        Self {
            payload_kg: 10.0,
            payload_move_m: [0.2, -0.3],
            push_n_s: 20.0,
            push_direction_deg: 0.0,
            ice_friction: 0.3,
        }
    }
}

/// The live-event buttons' settings.
#[derive(Debug, Default)]
pub struct LiveEvents {
    /// Payload shift (kg, m), push (N·s, direction in degrees), ice (μ).
    pub settings: EventSettings,
}

/// What the live-event section asks for.
#[derive(Debug, Clone, PartialEq)]
pub enum EventAction {
    /// Fire an event now, at both robots (at a moment shown, the run continues from there first).
    Fire(Box<Event>),
}

impl Feature for LiveEvents {
    type Action = EventAction;
    const PLACE: Place = Place::Own;

    fn new(_session: &Session) -> Self {
        Self::default()
    }

    fn section(&mut self, cx: &mut Cx<'_>, ui: &mut egui::Ui, actions: &mut Vec<Action>) {
        ui.label("Events now (both robots; the controller is not told)");
        let settings = &mut self.settings;
        let plant = cx.session.sim.model().params();
        ui.horizontal(|ui| {
            if ui.button("shift payload").clicked() {
                // The payload sits at c while the CoG is the scenario's; where it is now follows from the CoG.
                let loaded = cx.session.scenario.config.plant.cog_m;
                let share = plant.mass_kg / settings.payload_kg;
                let from = [
                    share * (plant.cog_m[0] - loaded[0]),
                    share * (plant.cog_m[1] - loaded[1]),
                ];
                let to = [
                    from[0] + settings.payload_move_m[0],
                    from[1] + settings.payload_move_m[1],
                ];
                actions.push(EventAction::Fire(Box::new(Event {
                    label: "payload shift".into(),
                    plant: payload_moved(plant, settings.payload_kg, from, to),
                    ..Event::default()
                }))
                .into());
            }
            ui.add(
                egui::DragValue::new(&mut settings.payload_kg)
                    .speed(0.5)
                    .range(0.5..=(plant.mass_kg - 0.5).max(0.5))
                    .suffix(" kg"),
            )
            .on_hover_text("the payload's mass, part of the robot's m");
            ui.add(
                egui::DragValue::new(&mut settings.payload_move_m[0])
                    .speed(0.01)
                    .range(-1.0..=1.0)
                    .prefix("Δx "),
            );
            ui.add(
                egui::DragValue::new(&mut settings.payload_move_m[1])
                    .speed(0.01)
                    .range(-1.0..=1.0)
                    .prefix("Δy "),
            );
        })
        .response
        .on_hover_text(
            "slides a point-mass payload by (Δx, Δy) m: the CoG moves by payload/m of that and the inertia \
             about c follows",
        );
        ui.horizontal(|ui| {
            if ui.button("push").clicked() {
                let a = settings.push_direction_deg.to_radians();
                let j = settings.push_n_s;
                actions.push(
                    EventAction::Fire(Box::new(Event {
                        label: "push".into(),
                        impulse_body: Some(Vector3::new(j * a.cos(), j * a.sin(), 0.0)),
                        ..Event::default()
                    }))
                    .into(),
                );
            }
            ui.add(
                egui::DragValue::new(&mut settings.push_n_s)
                    .speed(0.5)
                    .range(0.0..=200.0)
                    .suffix(" N·s"),
            );
            ui.add(
                egui::DragValue::new(&mut settings.push_direction_deg)
                    .speed(1.0)
                    .range(-180.0..=180.0)
                    .suffix("° from +x"),
            );
        });
        ui.horizontal(|ui| {
            if ui.button("ice").clicked() {
                actions.push(
                    EventAction::Fire(Box::new(Event {
                        label: format!("ice (μ = {})", settings.ice_friction),
                        plant: PlantChange {
                            friction: Some(settings.ice_friction),
                            ..PlantChange::default()
                        },
                        ..Event::default()
                    }))
                    .into(),
                );
            }
            ui.add(
                egui::DragValue::new(&mut settings.ice_friction)
                    .speed(0.01)
                    .range(0.05..=1.5)
                    .prefix("μ "),
            );
        });
    }

    fn at_moment(_action: &EventAction) -> AtMoment {
        AtMoment::Continue
    }

    fn apply(&mut self, cx: &mut Cx<'_>, action: EventAction) -> Vec<Action> {
        match action {
            EventAction::Fire(event) => cx.session.fire(&event),
        }
        Vec::new()
    }
}
