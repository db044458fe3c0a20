//! Sliders whose typed values apply only when the typing is done (Enter, or the field losing focus), and a
//! typed value outside the slider's range is refused with the range shown beside it: typing "89" into α
//! must not apply 8° on the way, nor 25° at the end. Dragging still applies live.

use std::cell::RefCell;
use std::ops::RangeInclusive;
use std::rc::Rc;

/// A slider's description: symbol, meaning, unit.
pub fn tip(symbol: &str, meaning: &str, unit: &str) -> String {
    format!("{symbol}: {meaning} [{unit}]")
}

/// How a slider maps its track.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Track {
    Linear,
    Logarithmic,
}

/// A typed value the slider refused, kept beside the field until the next accepted edit.
#[derive(Debug, Clone, PartialEq)]
struct Refusal(String);

/// A number typed into a field: what a person writes (spaces, a Unicode minus) parsed as `f64`.
pub fn parse_typed(text: &str) -> Option<f64> {
    let cleaned: String = text
        .trim()
        .chars()
        .map(|c| if c == '−' { '-' } else { c })
        .filter(|c| !c.is_whitespace())
        .collect();
    cleaned.parse::<f64>().ok().filter(|v| v.is_finite())
}

/// Why `typed` is not applied to a field with `range` (in `unit`), or `None` when it is accepted.
pub fn refusal(typed: &str, range: &RangeInclusive<f64>, unit: &str) -> Option<String> {
    let shown = |v: f64| mecanum_scene::axis::with_unit(v, "").replace('-', "−");
    let range_text = format!("{} … {}{unit}", shown(*range.start()), shown(*range.end()));
    match parse_typed(typed) {
        None => Some(format!(
            "“{}” is not a number; range {range_text}",
            typed.trim()
        )),
        Some(v) if !range.contains(&v) => {
            Some(format!("{} is outside {range_text}: not applied", shown(v)))
        }
        Some(_) => None,
    }
}

/// A slider over `range` for `value` labelled `text`; `unit` is written after the range in a refusal.
pub fn slider(
    ui: &mut egui::Ui,
    value: &mut f64,
    range: RangeInclusive<f64>,
    text: impl Into<egui::WidgetText>,
    unit: &str,
    track: Track,
) -> egui::Response {
    let text = text.into();
    // Keyed by the panel and the label: the response's id differs while the value box is being typed in.
    let key = ui.scope_id().with(("refused", text.text().to_owned()));
    let refused: Rc<RefCell<Option<String>>> = Rc::default();
    let parser = {
        let (refused, range, unit) = (refused.clone(), range.clone(), unit.to_owned());
        move |typed: &str| match refusal(typed, &range, &unit) {
            Some(why) => {
                *refused.borrow_mut() = Some(why);
                None
            }
            None => parse_typed(typed),
        }
    };
    let response = ui.add(
        egui::Slider::new(value, range)
            .logarithmic(track == Track::Logarithmic)
            .update_while_editing(false)
            .custom_parser(parser)
            .text(text),
    );
    if let Some(why) = refused.borrow_mut().take() {
        ui.data_mut(|d| d.insert_temp(key, Refusal(why)));
    } else if response.changed() {
        ui.data_mut(|d| d.remove::<Refusal>(key));
    }
    if let Some(Refusal(why)) = ui.data(|d| d.get_temp::<Refusal>(key)) {
        ui.colored_label(egui::Color32::from_rgb(170, 30, 30), why);
    }
    response
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn typed_numbers_parse_as_people_write_them() {
        assert_eq!(parse_typed(" 12.5 "), Some(12.5));
        assert_eq!(parse_typed("−3"), Some(-3.0));
        assert_eq!(parse_typed("1e-3"), Some(1e-3));
        assert_eq!(parse_typed("abc"), None);
        assert_eq!(parse_typed("inf"), None);
    }

    #[test]
    fn out_of_range_values_are_refused_with_the_range() {
        let range = -25.0..=25.0;
        assert_eq!(refusal("10", &range, "°"), None);
        assert_eq!(
            refusal("89", &range, "°").as_deref(),
            Some("89 is outside −25 … 25°: not applied")
        );
        assert!(refusal("x", &range, "°").is_some_and(|w| w.contains("not a number")));
    }
}
