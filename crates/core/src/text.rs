//! Numbers and values as messages and files show them: compact numbers, lists as a scenario file writes them,
//! simulated times without round-off, long texts cut.

/// Longest value text a message repeats; longer ones are cut with their length noted.
const MAX_VALUE_CHARS: usize = 80;

/// `text`, cut to [`MAX_VALUE_CHARS`] characters with "… (N characters)" when longer.
pub fn clip(text: &str) -> String {
    let count = text.chars().count();
    if count <= MAX_VALUE_CHARS {
        text.to_string()
    } else {
        let head: String = text.chars().take(MAX_VALUE_CHARS - 20).collect();
        format!("{head}… ({count} characters)")
    }
}

/// Longest message kept whole; a longer one (quoting a long value) keeps its start and its end.
const MAX_MESSAGE_CHARS: usize = 200;

/// `message` with its middle cut out when it is longer than [`MAX_MESSAGE_CHARS`], so that what it says
/// after a long quoted value ("expected f64") survives.
pub fn clip_message(message: &str) -> String {
    let chars: Vec<char> = message.chars().collect();
    if chars.len() <= MAX_MESSAGE_CHARS {
        return message.to_string();
    }
    let head: String = chars[..100].iter().collect();
    let tail: String = chars[chars.len() - 60..].iter().collect();
    format!("{head} … {tail} ({} characters)", chars.len())
}

/// A number the way a person would type it: plain between 1e-4 and 1e15, in exponent form outside (the
/// shortest text that reads back as the same number either way).
pub fn number(value: f64) -> String {
    let magnitude = value.abs();
    if value == 0.0 || !value.is_finite() || (1e-4..1e15).contains(&magnitude) {
        format!("{value}")
    } else {
        format!("{value:e}")
    }
}

/// A simulated time as a message shows it: to the nanosecond, without the round-off of summing steps
/// (`1.001`, not `1.0010000000000001`).
pub fn seconds(t_s: f64) -> String {
    // Beyond 10¹⁵ s nanoseconds mean nothing, and the fixed form would print hundreds of digits.
    if !t_s.is_finite() || t_s.abs() >= 1e15 {
        return number(t_s);
    }
    let text = format!("{t_s:.9}");
    let text = text.trim_end_matches('0').trim_end_matches('.');
    if text == "-0" {
        "0".to_string()
    } else {
        text.to_string()
    }
}

/// Formats a slice of numbers the way a scenario file writes them: `[0.1, 0.2]`.
pub fn format_list(values: &[f64]) -> String {
    let parts: Vec<String> = values
        .iter()
        .map(|&v| {
            let text = number(v);
            if v.is_finite() && !text.contains(['.', 'e']) {
                format!("{text}.0")
            } else {
                text
            }
        })
        .collect();
    format!("[{}]", parts.join(", "))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seconds_drop_the_round_off_of_summed_steps() {
        assert_eq!(
            1001.0 * 0.001_f64,
            1.0010000000000001,
            "the round-off shown"
        );
        assert_eq!(seconds(1001.0 * 0.001), "1.001");
        assert_eq!(seconds(40.0), "40");
        assert_eq!(seconds(0.0), "0");
        assert_eq!(seconds(-0.0), "0");
        assert_eq!(seconds(2.5e-7), "0.00000025");
        assert_eq!(seconds(f64::INFINITY), "inf");
        assert_eq!(seconds(1e300), "1e300", "not 301 digits");
    }
}
