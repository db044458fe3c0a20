//! The controller section: Λ, K and Γ, adapting or not, the regressor, the adaptation law and its box or
//! leaks, the allocation; θ̂ back to θ̂(0), and every edit undone.

use super::{Cx, Feature, Place};
use crate::features::Action;
use crate::session::Session;
use crate::ui::number::{Track, slider, tip};
use mecanum_core::sim::{AdaptationLaw, AllocationMethod, RegressorVariant};

/// The controller's widgets (they keep no state: the controller is the simulation's).
#[derive(Debug, Default)]
pub struct ControllerEdits;

/// What the controller section asks for.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum ControllerAction {
    /// θ̂ back to θ̂(0), time running on (at the moment shown, when one is).
    ResetThetaHat,
}

impl Feature for ControllerEdits {
    type Action = ControllerAction;
    const PLACE: Place = Place::Own;

    fn new(_session: &Session) -> Self {
        Self
    }

    fn section(&mut self, cx: &mut Cx<'_>, ui: &mut egui::Ui, actions: &mut Vec<Action>) {
        ui.label("Controller");
        let mut gains = cx.session.sim.controller().gains.clone();
        let before = gains.clone();
        for (i, axis) in ["x", "y", "φ"].iter().enumerate() {
            let text = format!("λ_{axis}");
            slider(
                ui,
                &mut gains.lambda[i],
                0.01..=10.0,
                text,
                " 1/s",
                Track::Logarithmic,
            )
            .on_hover_text(tip(
                &format!("λ_{axis}"),
                "convergence rate of the pose error in q̇_r = q̇_d − Λq̃",
                "1/s",
            ));
        }
        for (i, axis) in ["x", "y", "φ"].iter().enumerate() {
            let unit = if i == 2 { "N·m·s/rad" } else { "N·s/m" };
            let text = format!("K_{axis}");
            slider(
                ui,
                &mut gains.k[i],
                1.0..=1000.0,
                text,
                &format!(" {unit}"),
                Track::Logarithmic,
            )
            .on_hover_text(tip(
                &format!("K_{axis}"),
                "feedback gain on the filtered error s = v_b − v_r",
                unit,
            ));
        }
        let names = [
            "m",
            "I_z",
            "m·x_g",
            "m·y_g",
            "m·sin α",
            "m·x_g·sin α",
            "m·y_g·sin α",
        ];
        for (i, name) in names.iter().enumerate() {
            let text = format!("Γ_{}", i + 1);
            slider(
                ui,
                &mut gains.gamma[i],
                1e-3..=1e3,
                text,
                "",
                Track::Logarithmic,
            )
            .on_hover_text(tip(
                &format!("Γ_{}", i + 1),
                &format!("adaptation gain of θ̂{} = {name} in θ̂̇ = −Γ·Yᵀ·s", i + 1),
                "θ_i² per unit of Yᵀs",
            ));
        }
        if gains != before {
            cx.session.set_gains(gains);
        }
        let sim = &mut cx.session.sim;
        let mut regressor = sim.controller().regressor;
        egui::ComboBox::from_label("regressor Y")
            .selected_text(match regressor {
                RegressorVariant::Matched => "matched (exact)",
                RegressorVariant::Printed => "printed (paper)",
            })
            .show_ui(ui, |ui| {
                ui.selectable_value(&mut regressor, RegressorVariant::Matched, "matched (exact)");
                ui.selectable_value(&mut regressor, RegressorVariant::Printed, "printed (paper)");
            });
        if regressor != sim.controller().regressor {
            sim.set_regressor(regressor);
        }
        let mut adapt = sim.controller().adapt;
        if ui
            .checkbox(&mut adapt, "adapt θ̂")
            .on_hover_text("off freezes θ̂: the non-adaptive baseline")
            .changed()
        {
            sim.set_adapt(adapt);
        }
        laws(cx, ui);
        ui.horizontal(|ui| {
            if ui.button("reset θ̂ to θ̂(0)").clicked() {
                actions.push(ControllerAction::ResetThetaHat.into());
            }
            if ui.button("Restore scenario values").clicked() {
                actions.push(Action::Restore);
            }
        });
    }

    fn at_moment(_action: &ControllerAction) -> super::AtMoment {
        super::AtMoment::Keep
    }

    fn apply(&mut self, cx: &mut Cx<'_>, action: ControllerAction) -> Vec<Action> {
        match action {
            ControllerAction::ResetThetaHat => cx.session.sim.reset_theta_hat(),
        }
        Vec::new()
    }
}

/// The adaptation law with its parameters, freezing under saturation, and the allocation.
fn laws(cx: &mut Cx<'_>, ui: &mut egui::Ui) {
    let before = cx.session.sim.controller().clone();
    let mut c = before.clone();
    let law_name = |law: AdaptationLaw| match law {
        AdaptationLaw::Plain => "plain (the paper)",
        AdaptationLaw::Projection => "projection onto a box",
        AdaptationLaw::Sigma => "σ-modification",
        AdaptationLaw::Emod => "e-modification",
    };
    egui::ComboBox::from_label("adaptation law")
        .selected_text(law_name(c.adaptation))
        .show_ui(ui, |ui| {
            for (law, tip_text) in [
                (AdaptationLaw::Plain, "θ̂̇ = −Γ·Yᵀ·s: no protection against wind-up"),
                (
                    AdaptationLaw::Projection,
                    "θ̂ stays in the box controller.theta_min..theta_max (physical bounds): a component at a \
                     face does not move outward",
                ),
                (
                    AdaptationLaw::Sigma,
                    "θ̂̇ = −Γ·Yᵀ·s − Γ·σ·θ̂: a constant leak toward 0. It biases the estimates (y settles \
                     σ·θ̂5/(λg) low on the slope) and does NOT stop wind-up under saturation",
                ),
                (
                    AdaptationLaw::Emod,
                    "θ̂̇ = −Γ·Yᵀ·s − Γ·η·‖s‖·θ̂: a leak that acts only while the error is large; bounds θ̂ \
                     and the forces on the μ = 0.3 slope",
                ),
            ] {
                ui.selectable_value(&mut c.adaptation, law, law_name(law))
                    .on_hover_text(tip_text);
            }
        });
    match c.adaptation {
        AdaptationLaw::Sigma => {
            slider(ui, &mut c.sigma, 1e-4..=10.0, "σ", "", Track::Logarithmic)
            .on_hover_text(
                "σ-modification's leak Γ·σ·θ̂. Not a fix for wind-up: on the μ = 0.3 slope θ̂ still grows \
                 to hundreds of kg; on paper-slope it costs a steady y error of σ·θ̂5/(λg)",
            );
        }
        AdaptationLaw::Emod => {
            slider(ui, &mut c.eta, 1e-3..=100.0, "η", "", Track::Logarithmic).on_hover_text(
                "e-modification's leak Γ·η·‖s‖₂·θ̂: strong while tracking is poor, gone when s → 0",
            );
        }
        AdaptationLaw::Projection => {
            ui.label(format!(
                "box: θ̂ from θ_min = {}\nto θ_max = {}",
                mecanum_core::text::format_list(c.theta_min.as_slice()),
                mecanum_core::text::format_list(c.theta_max.as_slice())
            ))
            .on_hover_text(
                "set controller.theta_min / theta_max in the scenario file to change it",
            );
        }
        AdaptationLaw::Plain => {}
    }
    ui.checkbox(&mut c.freeze_when_saturated, "freeze θ̂ while a wheel slips")
        .on_hover_text(
            "θ̂̇ = 0 while any commanded wheel force exceeds its friction limit μ·N_i (with any law)",
        );
    let allocation_name = |a: AllocationMethod| match a {
        AllocationMethod::PseudoInverse => "pseudo-inverse (the paper)",
        AllocationMethod::MinMax => "min-max",
    };
    egui::ComboBox::from_label("allocation")
        .selected_text(allocation_name(c.allocation))
        .show_ui(ui, |ui| {
            ui.selectable_value(
                &mut c.allocation,
                AllocationMethod::PseudoInverse,
                allocation_name(AllocationMethod::PseudoInverse),
            )
            .on_hover_text("u = B⁺·F: the minimum-norm split");
            ui.selectable_value(
                &mut c.allocation,
                AllocationMethod::MinMax,
                allocation_name(AllocationMethod::MinMax),
            )
            .on_hover_text(
                "u = B⁺·F + c·n along B's null direction n, c minimising max_i |u_i|/w_i: the same wrench \
                 with the largest weighted wheel force as small as it can be",
            );
        });
    if c.allocation == AllocationMethod::MinMax {
        ui.horizontal(|ui| {
            ui.label("w");
            for i in 0..4 {
                ui.add(
                    egui::DragValue::new(&mut c.allocation_weights[i])
                        .range(1e-3..=1e6)
                        .speed(0.5),
                )
                .on_hover_text(format!("weight of wheel {}", i + 1));
            }
        });
        if ui
            .button("weights = nominal loads")
            .on_hover_text(
                "w_i = N_i of the scenario's plant: the split then spares lightly loaded wheels (the \
                 controller is given the loads; by default it knows nothing of them)",
            )
            .clicked()
        {
            c.allocation_weights =
                nalgebra::Vector4::from(cx.session.scenario.config.plant.normal_forces_n());
        }
    }
    if c != before
        && let Err(e) = cx.session.sim.set_controller(c)
    {
        cx.session.refused(e.to_string());
    }
}
