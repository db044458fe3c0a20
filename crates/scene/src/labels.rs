//! What a sweep's keys and metrics mean, for the people reading its picture: `controller.lambda[*]` is
//! "λ, x, y and φ alike (1/s)", `settle_time_s.y_5cm` is "settling time of y to 5 cm (s)". Keys and metrics
//! this table does not know keep their own text, with a unit read from their suffix where they have one.

use crate::plot_spec::{THETA_UNITS, theta_hat_name, theta_name};

/// The three axes of the pose, as gains and errors are indexed.
const AXES: [&str; 3] = ["x", "y", "φ"];

/// A scenario field: its symbol or name, and its unit per index (one entry for a scalar).
struct Field {
    path: &'static str,
    name: &'static str,
    /// Names of the indexed entries (`[0]`, `[1]`, …), empty for a scalar.
    entries: &'static [&'static str],
    /// The unit, one for all entries or one per entry; empty for a number without a unit.
    units: &'static [&'static str],
}

const FIELDS: &[Field] = &[
    Field {
        path: "robot.mass",
        name: "m, mass",
        entries: &[],
        units: &["kg"],
    },
    Field {
        path: "robot.inertia",
        name: "I_z",
        entries: &[],
        units: &["kg·m²"],
    },
    Field {
        path: "robot.cog",
        name: "CoG",
        entries: &["x_g", "y_g"],
        units: &["m"],
    },
    Field {
        path: "robot.half_width",
        name: "l_x",
        entries: &[],
        units: &["m"],
    },
    Field {
        path: "robot.half_length",
        name: "l_y",
        entries: &[],
        units: &["m"],
    },
    Field {
        path: "robot.wheel_radius",
        name: "wheel radius",
        entries: &[],
        units: &["m"],
    },
    Field {
        path: "robot.moment_arm",
        name: "L, moment arm",
        entries: &[],
        units: &["m"],
    },
    Field {
        path: "terrain.slope",
        name: "α, slope",
        entries: &[],
        units: &["rad"],
    },
    Field {
        path: "terrain.friction",
        name: "μ, friction",
        entries: &[],
        units: &[],
    },
    Field {
        path: "terrain.gravity",
        name: "g",
        entries: &[],
        units: &["m/s²"],
    },
    Field {
        path: "controller.lambda",
        name: "λ",
        entries: &AXES,
        units: &["1/s"],
    },
    Field {
        path: "controller.k",
        name: "K",
        entries: &AXES,
        units: &["N·s/m", "N·s/m", "N·m·s"],
    },
    Field {
        path: "controller.gamma",
        name: "Γ",
        entries: &["1", "2", "3", "4", "5", "6", "7"],
        units: &[],
    },
    Field {
        path: "controller.regressor",
        name: "regressor",
        entries: &[],
        units: &[],
    },
    Field {
        path: "controller.adaptation",
        name: "adaptation law",
        entries: &[],
        units: &[],
    },
    Field {
        path: "controller.allocation",
        name: "allocation",
        entries: &[],
        units: &[],
    },
    Field {
        path: "controller.sigma",
        name: "σ, leakage",
        entries: &[],
        units: &[],
    },
    Field {
        path: "controller.eta",
        name: "η, e-modification",
        entries: &[],
        units: &[],
    },
    Field {
        path: "initial.pose",
        name: "initial pose",
        entries: &["x₀", "y₀", "φ₀"],
        units: &["m", "m", "rad"],
    },
    Field {
        path: "sim.dt",
        name: "dt",
        entries: &[],
        units: &["s"],
    },
    Field {
        path: "sim.duration",
        name: "duration",
        entries: &[],
        units: &["s"],
    },
];

/// A key's base path and its index: `None` for none, `Some(None)` for `[*]`, `Some(Some(i))` for `[i]`.
fn split_index(key: &str) -> (&str, Option<Option<usize>>) {
    let Some(open) = key.rfind('[') else {
        return (key, None);
    };
    let Some(inner) = key[open + 1..].strip_suffix(']') else {
        return (key, None);
    };
    match inner {
        "*" => (&key[..open], Some(None)),
        i => match i.parse() {
            Ok(i) => (&key[..open], Some(Some(i))),
            Err(_) => (key, None),
        },
    }
}

fn with_unit(text: String, unit: Option<&str>) -> String {
    match unit {
        Some(u) if !u.is_empty() => format!("{text} ({u})"),
        _ => text,
    }
}

/// A varied key as an axis names it: what it is, its unit, and the key itself (what `--vary` takes), e.g.
/// "λ, x, y and φ alike (1/s) · controller.lambda[*]".
pub fn key_label(key: &str) -> String {
    let (path, index) = split_index(key);
    let Some(field) = FIELDS.iter().find(|f| f.path == path) else {
        return key.to_string();
    };
    let unit_of = |i: usize| {
        field
            .units
            .get(i)
            .or(if field.units.len() == 1 {
                field.units.first()
            } else {
                None
            })
            .copied()
    };
    let text = match index {
        None => with_unit(field.name.to_string(), unit_of(0)),
        Some(Some(i)) => match field.entries.get(i) {
            // A symbol takes its entry as the viewer's sliders write it: λ_x, K_φ, Γ_5.
            Some(entry) if field.name.chars().count() <= 2 => {
                with_unit(format!("{}_{entry}", field.name), unit_of(i))
            }
            Some(entry) => with_unit(format!("{entry}, {}", field.name), unit_of(i)),
            None => return key.to_string(),
        },
        Some(None) => {
            let alike = match field.entries {
                [] => String::new(),
                [a, b] => format!(", {a} and {b} alike"),
                [a, b, c] => format!(", {a}, {b} and {c} alike"),
                _ => ", all alike".to_string(),
            };
            let unit = match field.units {
                [one] => Some((*one).to_string()),
                [] => None,
                many if many.iter().all(|u| *u == many[0]) => Some(many[0].to_string()),
                many => Some(
                    field
                        .entries
                        .iter()
                        .zip(many.iter())
                        .map(|(e, u)| format!("{e}: {u}"))
                        .collect::<Vec<_>>()
                        .join(", "),
                ),
            };
            with_unit(format!("{}{alike}", field.name), unit.as_deref())
        }
    };
    format!("{text} · {key}")
}

/// A cell of `sweep.csv` as a label writes it: a number to four significant digits without trailing zeros
/// (`38.94736842105263` → `38.95`, `200.0` → `200`), a TOML string without its quotes, an array without `.0`.
pub fn value_text(text: &str) -> String {
    match text.parse::<f64>() {
        Ok(v) => {
            // Four significant digits.
            let magnitude = if v == 0.0 {
                0
            } else {
                v.abs().log10().floor() as i32
            };
            let decimals = usize::try_from(3 - magnitude).unwrap_or(0);
            let s = format!("{v:.decimals$}");
            let s = if s.contains('.') {
                s.trim_end_matches('0').trim_end_matches('.').to_string()
            } else {
                s
            };
            if s.is_empty() || s == "-0" {
                "0".to_string()
            } else {
                s
            }
        }
        Err(_) => text
            .trim_matches('"')
            .replace(".0,", ",")
            .replace(".0]", "]"),
    }
}

/// A metric (a column of `sweep.csv`) said in words, long (a title) and short (a colour bar's heading).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct MetricLabel {
    /// What it is, with its unit: "settling time of y to 5 cm (s)".
    pub long: String,
    /// A heading of about 16 characters at most: "settling (s)".
    pub short: String,
    /// The unit alone, where it has one: "s".
    pub unit: Option<&'static str>,
}

/// The units metrics come in.
const UNITS: [&str; 4] = ["s", "m", "N", "rad"];

/// The unit a metric's name ends with (`_s`, `_m`, `_n`, `_rad`).
fn suffix_unit(name: &str) -> Option<&'static str> {
    [("_s", "s"), ("_m", "m"), ("_n", "N"), ("_rad", "rad")]
        .iter()
        .find(|(suffix, _)| name.ends_with(suffix))
        .map(|(_, unit)| *unit)
}

/// `metric` in words (see [`MetricLabel`]).
pub fn metric_label(metric: &str) -> MetricLabel {
    // The unit is the one in the short heading's parentheses.
    let label = |long: String, short: &str| MetricLabel {
        long,
        short: short.to_string(),
        unit: UNITS
            .iter()
            .find(|u| short.ends_with(&format!("({u})")))
            .copied(),
    };
    if let Some(which) = metric.strip_prefix("settle_time_s.") {
        let text = match which {
            "x_5cm" => Some("x to 5 cm"),
            "x_1cm" => Some("x to 1 cm"),
            "y_5cm" => Some("y to 5 cm"),
            "y_1cm" => Some("y to 1 cm"),
            "phi_0.01rad" => Some("φ to 0.01 rad"),
            _ => None,
        };
        if let Some(text) = text {
            return label(format!("settling time of {text} (s)"), "settling (s)");
        }
    }
    if let Some((i, rest)) = indexed(metric, "wheels")
        && let Some(field) = rest.strip_prefix('.')
    {
        let wheel = i + 1;
        let known = match field {
            "peak_abs_applied_n" => Some(("peak |u_s| applied (N)", "peak |u_s| (N)")),
            "peak_abs_command_n" => Some(("peak |u| commanded (N)", "peak |u| (N)")),
            "saturated_s" => Some(("time saturated (s)", "saturated (s)")),
            "peak_time_s" => Some(("time of the peak |u_s| (s)", "peak at (s)")),
            "limit_n" => Some(("friction limit μ·N at the end (N)", "μ·N (N)")),
            _ => None,
        };
        if let Some((long, short)) = known {
            return label(format!("wheel {wheel}: {long}"), short);
        }
    }
    if let Some((i, ".recovery_s")) = indexed(metric, "events") {
        return label(
            format!("recovery after event {} (s)", i + 1),
            "recovery (s)",
        );
    }
    let known = match metric {
        "max_abs_phi_error_rad" => Some(("largest |φ − φ_d| (rad)", "|φ error| (rad)")),
        "final_errors.x_m" => Some(("x − x_d at the end (m)", "x error (m)")),
        "final_errors.y_m" => Some(("y − y_d at the end (m)", "y error (m)")),
        "final_errors.phi_rad" => Some(("φ − φ_d at the end (rad)", "φ error (rad)")),
        "feasibility.peak_rho" => Some(("peak feasibility ρ", "peak ρ")),
        "feasibility.infeasible_s" => Some(("time with ρ > 1 (s)", "ρ > 1 (s)")),
        "information.min" => Some(("smallest information λ_min", "λ_min")),
        "information.final" => Some(("information λ_min at the end", "λ_min")),
        "lyapunov.max_step_increase" => Some(("largest rise of V in one step", "rise of V")),
        _ => None,
    };
    if let Some((long, short)) = known {
        return label(long.to_string(), short);
    }
    for (array, name) in [
        ("theta_hat_final", theta_hat_name as fn(usize) -> String),
        ("theta_true", theta_name),
    ] {
        if let Some((i, "")) = indexed(metric, array)
            && let Some(&unit) = THETA_UNITS.get(i)
        {
            return MetricLabel {
                long: format!("{} at the end ({unit})", name(i)),
                short: format!("{} ({unit})", name(i)),
                unit: Some(unit),
            };
        }
    }
    let last = metric.rsplit('.').next().unwrap_or(metric);
    MetricLabel {
        long: with_unit(metric.to_string(), suffix_unit(metric)),
        short: with_unit(last.to_string(), suffix_unit(last)),
        unit: suffix_unit(last),
    }
}

/// An entry of a metrics array, `ARRAY[i]REST`: `i` and `REST` (`.saturated_s`, or empty).
fn indexed<'a>(metric: &'a str, array: &str) -> Option<(usize, &'a str)> {
    let (index, rest) = metric
        .strip_prefix(array)?
        .strip_prefix('[')?
        .split_once(']')?;
    Some((index.parse().ok()?, rest))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_are_named_with_their_units_and_keep_their_text() {
        assert_eq!(
            key_label("controller.lambda[*]"),
            "λ, x, y and φ alike (1/s) · controller.lambda[*]"
        );
        assert_eq!(
            key_label("controller.k[*]"),
            "K, x, y and φ alike (x: N·s/m, y: N·s/m, φ: N·m·s) · controller.k[*]"
        );
        assert_eq!(
            key_label("controller.k[2]"),
            "K_φ (N·m·s) · controller.k[2]"
        );
        assert_eq!(key_label("robot.cog[1]"), "y_g, CoG (m) · robot.cog[1]");
        assert_eq!(key_label("terrain.slope"), "α, slope (rad) · terrain.slope");
        assert_eq!(
            key_label("terrain.friction"),
            "μ, friction · terrain.friction"
        );
        assert_eq!(
            key_label("controller.gamma[4]"),
            "Γ_5 · controller.gamma[4]"
        );
        assert_eq!(
            key_label("controller.adaptation"),
            "adaptation law · controller.adaptation"
        );
        // Unknown keys and indices past the entries keep their own text.
        assert_eq!(
            key_label("controller.freeze_when_saturated"),
            "controller.freeze_when_saturated"
        );
        assert_eq!(key_label("controller.k[3]"), "controller.k[3]");
    }

    #[test]
    fn metrics_are_said_in_words_with_units() {
        let m = metric_label("settle_time_s.y_5cm");
        assert_eq!(m.long, "settling time of y to 5 cm (s)");
        assert_eq!(m.short, "settling (s)");
        assert_eq!(m.unit, Some("s"));
        assert_eq!(metric_label("feasibility.peak_rho").unit, None);
        assert_eq!(
            metric_label("wheels[1].saturated_s").long,
            "wheel 2: time saturated (s)"
        );
        assert_eq!(
            metric_label("theta_hat_final[4]").long,
            "θ̂₅ at the end (kg)"
        );
        assert_eq!(metric_label("theta_true[1]").short, "θ₂ (kg·m²)");
        // Unknown ones keep their name and take the unit of their suffix.
        assert_eq!(
            metric_label("events[0].recovery_s").long,
            "recovery after event 1 (s)"
        );
        let m = metric_label("events[0].at_s");
        assert_eq!(m.long, "events[0].at_s (s)");
        assert_eq!((m.short.as_str(), m.unit), ("at_s (s)", Some("s")));
        assert_eq!(metric_label("states").long, "states");
        for m in [
            "settle_time_s.y_5cm",
            "wheels[3].peak_abs_applied_n",
            "feasibility.peak_rho",
        ] {
            assert!(metric_label(m).short.chars().count() <= 16, "{m}");
        }
    }

    #[test]
    fn labels_keep_four_significant_digits_and_whole_numbers() {
        assert_eq!(value_text("200.0"), "200");
        assert_eq!(value_text("1000.0"), "1000");
        assert_eq!(value_text("38.94736842105263"), "38.95");
        assert_eq!(value_text("0.13713737056616552"), "0.1371");
        assert_eq!(value_text("0.0"), "0");
        assert_eq!(value_text("\"emod\""), "emod");
        assert_eq!(value_text("[80.0, 80.0, 80.0]"), "[80, 80, 80]");
    }
}
