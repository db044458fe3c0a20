//! Axis ticks a room can read, for the live plots and the figures alike: a few round values (1, 2, 2.5 or
//! 5 × 10ⁿ apart) across the shown range, each label at most four significant digits, with an SI prefix
//! beyond 10⁴ or below 10⁻³ (`250µ`, `1.5k`, never `0.000000000001`); and a value range that never shrinks
//! to round-off.

/// The SI prefixes from 10⁻¹⁵ to 10¹², by exponent / 3 + 5.
const PREFIXES: [&str; 10] = ["f", "p", "n", "µ", "m", "", "k", "M", "G", "T"];

/// Round tick positions across `lo..=hi`, about `target` of them (at least two where the range allows),
/// and their spacing.
pub fn ticks(lo: f64, hi: f64, target: usize) -> (Vec<f64>, f64) {
    if !(hi - lo).is_finite() || hi <= lo {
        return (Vec::new(), 0.0);
    }
    let mut step = nice_step((hi - lo) / target.max(2) as f64);
    // A range that holds one round value at that step gets the next smaller one: one number alone on an
    // axis gives no scale (±80 N at about two ticks was "0" alone). Once is enough, the loop bound a guard.
    for _ in 0..3 {
        let smaller = nice_step(0.5 * step);
        if (hi / step).floor() - (lo / step).ceil() >= 1.0 || smaller >= step {
            break;
        }
        step = smaller;
    }
    let first = (lo / step).ceil();
    let last = (hi / step).floor();
    let count = (last - first + 1.0).clamp(0.0, 1000.0) as usize;
    let values = (0..count)
        .map(|k| {
            let v = (first + k as f64) * step;
            // -0 and 1e-17 next to a round value are that value.
            if v.abs() < step * 1e-9 { 0.0 } else { v }
        })
        .collect();
    (values, step)
}

/// The round step (1, 2, 2.5 or 5 × 10ⁿ) nearest above `rough`.
pub fn nice_step(rough: f64) -> f64 {
    if !(rough.is_finite() && rough > 0.0) {
        return 1.0;
    }
    let exponent = rough.log10().floor();
    let base = 10_f64.powf(exponent);
    let mantissa = rough / base;
    let nice = [1.0, 2.0, 2.5, 5.0, 10.0]
        .into_iter()
        .find(|m| *m >= mantissa - 1e-12)
        .unwrap_or(10.0);
    nice * base
}

/// The engineering exponent (a multiple of 3) for values as large as `magnitude`: 0 between 10⁻³ and 10⁴.
fn exponent_for(magnitude: f64) -> i32 {
    if !(magnitude.is_finite() && magnitude > 0.0) || (1e-3..1e4).contains(&magnitude) {
        return 0;
    }
    ((magnitude.log10().floor() / 3.0).floor() as i32 * 3).clamp(-15, 12)
}

/// A tick's label: `value` on an axis whose ticks are `step` apart and whose largest value is `magnitude`,
/// with at most four significant digits and an SI prefix when the values are very large or very small.
pub fn label(value: f64, step: f64, magnitude: f64) -> String {
    if !value.is_finite() {
        return String::new();
    }
    let exponent = exponent_for(magnitude);
    let scale = 10_f64.powi(exponent);
    let (v, step) = (value / scale, (step / scale).abs());
    if v.abs() < step * 1e-9 || v == 0.0 {
        return "0".to_string();
    }
    // Enough decimals to tell ticks apart (2.5 × 10ⁿ needs one more), at most four significant digits.
    let mut decimals = if step > 0.0 {
        (-step.log10().floor()).max(0.0) as usize
    } else {
        0
    };
    if step > 0.0 && (step / 10_f64.powf(step.log10().floor()) - 2.5).abs() < 1e-9 {
        decimals += 1;
    }
    let integer_digits = (v.abs().log10().floor() + 1.0).max(1.0) as usize;
    let decimals = decimals.min(4usize.saturating_sub(integer_digits));
    let text = format!("{v:.decimals$}");
    // Trailing zeros say nothing a reader needs (0.50 is 0.5).
    let text = if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        text
    };
    let text = if text == "-0" { "0".to_string() } else { text };
    let prefix = PREFIXES[((exponent / 3) + 5) as usize];
    format!("{text}{prefix}")
}

/// Superscript digits and minus, for ×10ⁿ.
fn superscript(n: i32) -> String {
    n.to_string()
        .chars()
        .map(|c| match c {
            '-' => '⁻',
            d => ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹']
                [d.to_digit(10).unwrap_or(0) as usize],
        })
        .collect()
}

/// Units that take an SI prefix as they are (`mN`, `µm`); others (`kg`, `kg·m²`, none) get ×10ⁿ instead.
fn takes_prefix(unit: &str) -> bool {
    matches!(unit, "N" | "m" | "rad" | "J" | "s" | "N·s")
}

/// `value` with its unit, for a hover: four significant digits, and beyond 10⁴ or below 10⁻³ an SI prefix
/// on a plain unit (`12.35 µm`) or ×10ⁿ otherwise (`3.2×10⁻⁶`, `5×10⁷ kg`).
pub fn with_unit(value: f64, unit: &str) -> String {
    if !value.is_finite() {
        return format!("{value} {unit}").trim_end().to_string();
    }
    let exponent = exponent_for(value.abs());
    let v = value / 10_f64.powi(exponent);
    let digits = if v == 0.0 {
        0
    } else {
        (3 - v.abs().log10().floor() as i32).clamp(0, 6) as usize
    };
    let text = format!("{v:.digits$}");
    let text = if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        text
    };
    let text = if text == "-0" { "0".to_string() } else { text };
    let (text, unit) = match exponent {
        0 => (text, unit.to_string()),
        e if takes_prefix(unit) => (text, format!("{}{unit}", PREFIXES[((e / 3) + 5) as usize])),
        e => (format!("{text}×10{}", superscript(e)), unit.to_string()),
    };
    if unit.is_empty() {
        text
    } else {
        format!("{text} {unit}")
    }
}

/// The value range shown for data between `lo` and `hi`: at least `min_span` wide (centred on the data), so
/// that values that are all near zero show as near zero, not as a magnified band of round-off.
pub fn shown_range(lo: f64, hi: f64, min_span: f64) -> (f64, f64) {
    if !(lo.is_finite() && hi.is_finite()) || hi < lo {
        return (-min_span / 2.0, min_span / 2.0);
    }
    if hi - lo >= min_span {
        return (lo, hi);
    }
    let mid = 0.5 * (lo + hi);
    (mid - min_span / 2.0, mid + min_span / 2.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn labels(lo: f64, hi: f64, target: usize) -> Vec<String> {
        let (values, step) = ticks(lo, hi, target);
        let magnitude = lo.abs().max(hi.abs());
        values.iter().map(|v| label(*v, step, magnitude)).collect()
    }

    #[test]
    fn ticks_are_round_and_labels_short() {
        assert_eq!(labels(0.0, 40.0, 4), ["0", "10", "20", "30", "40"]);
        assert_eq!(labels(12.3, 42.3, 4), ["20", "30", "40"]);
        assert_eq!(labels(-2.0, 0.05, 4), ["-2", "-1", "0"]);
        assert_eq!(labels(-2.0, 0.05, 5), ["-2", "-1.5", "-1", "-0.5", "0"]);
        assert_eq!(labels(0.0, 1.0, 4), ["0", "0.25", "0.5", "0.75", "1"]);
        assert_eq!(labels(-70.0, 70.0, 4), ["-50", "0", "50"]);
        assert_eq!(labels(-80.0, 80.0, 2), ["-50", "0", "50"]);
        assert_eq!(labels(0.1, 3.13, 2), ["1", "2", "3"]);
    }

    #[test]
    fn every_range_gets_two_ticks_at_least() {
        let mut spans = Vec::new();
        for exponent in -6..=6 {
            for mantissa in [
                1.0, 1.01, 1.5, 2.01, 2.49, 2.51, 3.03, 4.99, 5.01, 7.0, 9.99,
            ] {
                spans.push(mantissa * 10_f64.powi(exponent));
            }
        }
        for span in spans {
            for offset in [0.0, 0.013, 0.1, 0.37, 0.5, 0.77, 0.99, -0.5, -1.3] {
                let lo = offset * span;
                for target in 2..=8 {
                    let (values, step) = ticks(lo, lo + span, target);
                    assert!(
                        values.len() >= 2,
                        "{lo}..{} at {target} gives {values:?} (step {step})",
                        lo + span
                    );
                }
            }
        }
    }

    #[test]
    fn tiny_and_huge_values_take_an_si_prefix_never_a_long_string() {
        assert_eq!(labels(0.0, 7.5e-7, 3), ["0", "250n", "500n", "750n"]);
        assert_eq!(labels(0.0, 3e-12, 3), ["0", "1p", "2p", "3p"]);
        assert_eq!(labels(0.0, 30_000.0, 3), ["0", "10k", "20k", "30k"]);
        for text in labels(-1e-12, 1e-12, 4) {
            assert!(text.len() <= 6, "{text}");
        }
        assert_eq!(with_unit(0.012345, "N"), "0.01235 N");
        assert_eq!(with_unit(1.2345e-5, "m"), "12.35 µm");
        assert_eq!(with_unit(0.5, "rad"), "0.5 rad");
        assert_eq!(with_unit(3.2e-6, ""), "3.2×10⁻⁶");
        assert_eq!(with_unit(5.0e7, "kg"), "50×10⁶ kg");
        assert_eq!(with_unit(45.254834, "N"), "45.25 N");
        assert_eq!(with_unit(-1.077, "m"), "-1.077 m");
    }

    #[test]
    fn a_range_of_round_off_is_shown_at_its_minimum_span() {
        assert_eq!(shown_range(-1e-12, 1e-12, 0.02), (-0.01, 0.01));
        assert_eq!(shown_range(0.0, 2.0, 0.02), (0.0, 2.0));
        let (lo, hi) = shown_range(5.0, 5.0, 1.0);
        assert_eq!((lo, hi), (4.5, 5.5));
    }
}
