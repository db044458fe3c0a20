//! The sweep's picture (plotters, the look of `figures`): for two or more varied keys a heat map of one metric
//! over the first two (the rest held at the best point's values) with a colour bar; for one key a line; for
//! random samples a scatter. Diverged points are black with a white ×, never-settled (empty) ones grey with a
//! dash, invalid ones white with a "?", none of them a colour of the scale; the best point (the smallest value)
//! is circled.

use crate::figures::{FONT, FigureError, register_font};
use mecanum_core::sweep::rows::{SweepRow, SweepTable};
use mecanum_scene::labels::{key_label, metric_label, value_text};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::colors::colormaps::ViridisRGB;

/// Pixel size of the picture.
pub const SIZE_PX: (u32, u32) = (1100, 850);

/// What to draw.
#[derive(Debug, Clone)]
pub struct HeatmapInput<'a> {
    /// The sweep's rows.
    pub table: &'a SweepTable,
    /// The varied keys, in order.
    pub keys: &'a [String],
    /// The metric column coloured.
    pub metric: &'a str,
    /// Whether the points are random samples rather than a grid.
    pub random: bool,
    /// The base scenario's name, for the title.
    pub scenario: &'a str,
}

/// A point's state as the picture shows it.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Cell {
    Value(f64),
    Diverged,
    Unsettled,
    Invalid,
}

fn cell(row: &SweepRow, metric: usize) -> Cell {
    if row.invalid() {
        return Cell::Invalid;
    }
    if row.diverged() {
        return Cell::Diverged;
    }
    match row.metrics.get(metric).and_then(|m| m.as_ref()?.as_f64()) {
        Some(v) if v.is_finite() => Cell::Value(v),
        _ => Cell::Unsettled,
    }
}

/// Draws the picture into PNG and SVG bytes.
///
/// # Errors
/// The font or the drawing backend fails; a table with rows of the wrong length or no keys.
pub fn draw(input: &HeatmapInput<'_>) -> Result<(Vec<u8>, String), FigureError> {
    // The callers check their tables row by row; a ragged one or one without keys is refused, not indexed.
    let columns = &input.table.columns;
    let ragged =
        input.table.rows.iter().any(|r| {
            r.values.len() != columns.keys.len() || r.metrics.len() != columns.metrics.len()
        });
    if input.keys.is_empty() || ragged || input.keys.iter().any(|k| columns.key(k).is_none()) {
        return Err(FigureError::Empty);
    }
    register_font()?;
    let (w, h) = SIZE_PX;
    let mut pixels = vec![0_u8; w as usize * h as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut pixels, (w, h)).into_drawing_area();
        paint(&root, input).map_err(|e| FigureError::Draw(Box::new(e)))?;
        root.present().map_err(|e| FigureError::Draw(Box::new(e)))?;
    }
    let png = mecanum_io::output::png::encode_rgb(&pixels, w, h)?;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (w, h)).into_drawing_area();
        paint(&root, input).map_err(|e| FigureError::Draw(Box::new(e)))?;
        root.present().map_err(|e| FigureError::Draw(Box::new(e)))?;
    }
    Ok((png, svg))
}

type DrawResult<DB> = Result<(), DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

/// Distinct texts of a key's values in order of first appearance.
fn axis_values(rows: &[&Vec<String>], column: usize) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for r in rows {
        if let Some(v) = r.get(column)
            && !out.contains(v)
        {
            out.push(v.clone());
        }
    }
    out
}

fn paint<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    input: &HeatmapInput<'_>,
) -> DrawResult<DB> {
    root.fill(&WHITE)?;
    let t = input.table;
    let Some(metric) = t.columns.metric(input.metric) else {
        return Ok(());
    };
    let cells: Vec<Cell> = t.rows.iter().map(|r| cell(r, metric)).collect();
    // Each point's key values as the picture writes them (as `--vary` and the table do).
    let keys: Vec<Vec<String>> = t
        .rows
        .iter()
        .map(|r| r.values.iter().map(ToString::to_string).collect())
        .collect();
    let best = cells
        .iter()
        .enumerate()
        .filter_map(|(i, c)| match c {
            Cell::Value(v) => Some((i, *v)),
            _ => None,
        })
        .fold(None, |acc: Option<(usize, f64)>, (i, v)| match acc {
            Some((_, b)) if b <= v => acc,
            _ => Some((i, v)),
        });
    let (lo, hi) = cells
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), c| match c {
            Cell::Value(v) => (lo.min(*v), hi.max(*v)),
            _ => (lo, hi),
        });
    let (lo, hi) = if lo.is_finite() {
        (lo, if hi > lo { hi } else { lo + 1.0 })
    } else {
        (0.0, 1.0)
    };
    let colour = |v: f64| ViridisRGB::get_color(((v - lo) / (hi - lo)) as f32);
    let key_col = |k: &str| t.columns.key(k).unwrap_or(0);
    // The rows drawn: all, or for more than two keys those at the best point's values of the rest.
    let mut rows: Vec<usize> = (0..t.rows.len()).collect();
    let mut held = Vec::new();
    if input.keys.len() > 2
        && !input.random
        && let Some((b, _)) = best
    {
        {
            for k in &input.keys[2..] {
                let c = key_col(k);
                let v = keys[b][c].clone();
                rows.retain(|&r| keys[r][c] == v);
                held.push(format!("{k} = {}", value_text(&v)));
            }
        }
    }
    let metric_words = metric_label(input.metric);
    let mut title = format!("{}: {}", input.scenario, metric_words.long);
    if !held.is_empty() {
        title.push_str(&format!(" (rest at the best point: {})", held.join(", ")));
    }
    let (title_area, body) = root.split_vertically(60);
    title_area.draw(&Text::new(
        title,
        (24, 18),
        (FONT, 26).into_font().color(&BLACK),
    ))?;
    let (plot_area, bar_area) = body.split_horizontally(w_of(root) - 170);
    // The best point in words (its keys' values and the metric), then what the marks mean.
    let best_text = match best {
        Some((b, v)) => {
            let at: Vec<String> = input
                .keys
                .iter()
                .filter_map(|k| Some(format!("{k} = {}", value_text(&keys[b][t.columns.key(k)?]))))
                .collect();
            let value = value_text(&format!("{v}"));
            let value = match metric_words.unit {
                Some(unit) => format!("{value} {unit}"),
                None => value,
            };
            format!("best (circled): {value} at {}", at.join(", "))
        }
        None => "no point has a value".to_string(),
    };
    let legend = "diverged ■× · never settled ▒– · invalid ?";
    let (plot_area, legend_area) = plot_area.split_vertically(plot_area.dim_in_pixel().1 - 56);
    legend_area.draw(&Text::new(
        best_text,
        (100, 2),
        (FONT, 20).into_font().color(&BLACK),
    ))?;
    legend_area.draw(&Text::new(
        legend,
        (100, 28),
        (FONT, 20).into_font().color(&BLACK),
    ))?;
    draw_bar(&bar_area, lo, hi, &metric_words.short)?;
    let row_refs: Vec<&Vec<String>> = rows.iter().map(|&r| &keys[r]).collect();
    let x_col = key_col(&input.keys[0]);
    let xs = axis_values(&row_refs, x_col);
    let numeric = |v: &[String]| v.iter().all(|s| s.parse::<f64>().is_ok());
    let mark =
        |chart_point: (i32, i32), c: Cell, area: &DrawingArea<DB, Shift>| -> DrawResult<DB> {
            let (x, y) = chart_point;
            match c {
                Cell::Diverged => area.draw(&Text::new(
                    "×",
                    (x - 7, y - 12),
                    (FONT, 24).into_font().color(&WHITE),
                ))?,
                Cell::Unsettled => area.draw(&Text::new(
                    "–",
                    (x - 6, y - 12),
                    (FONT, 24).into_font().color(&BLACK),
                ))?,
                Cell::Invalid => area.draw(&Text::new(
                    "?",
                    (x - 6, y - 12),
                    (FONT, 24).into_font().color(&BLACK),
                ))?,
                Cell::Value(_) => {}
            }
            Ok(())
        };
    let fill = |c: Cell| match c {
        Cell::Value(v) => colour(v),
        Cell::Diverged => RGBColor(20, 20, 20),
        Cell::Unsettled => RGBColor(200, 200, 200),
        Cell::Invalid => RGBColor(255, 255, 255),
    };
    if input.keys.len() == 1 || input.random {
        // A line (one key) or a scatter (random samples) over the first key, the value on y.
        let second = (input.keys.len() > 1).then(|| key_col(&input.keys[1]));
        let pos = |r: &Vec<String>, col: usize, vals: &[String]| -> f64 {
            let s = &r[col];
            if numeric(vals) {
                s.parse().unwrap_or(0.0)
            } else {
                vals.iter().position(|v| v == s).unwrap_or(0) as f64
            }
        };
        let x_num: Vec<f64> = row_refs.iter().map(|r| pos(r, x_col, &xs)).collect();
        let (x0, x1) = range(&x_num);
        let (y_label, ys_num): (String, Vec<f64>) = match second {
            Some(c) => {
                let ys = axis_values(&row_refs, c);
                (
                    key_label(&input.keys[1]),
                    row_refs.iter().map(|r| pos(r, c, &ys)).collect(),
                )
            }
            None => (
                metric_words.long.clone(),
                rows.iter()
                    .map(|&r| match cells[r] {
                        Cell::Value(v) => v,
                        _ => lo,
                    })
                    .collect(),
            ),
        };
        let (y0, y1) = range(&ys_num);
        let mut chart = ChartBuilder::on(&plot_area)
            .margin(16)
            .x_label_area_size(60)
            .y_label_area_size(100)
            .build_cartesian_2d(x0..x1, y0..y1)?;
        chart
            .configure_mesh()
            .x_desc(key_label(&input.keys[0]))
            .y_desc(y_label.as_str())
            .axis_desc_style((FONT, 22))
            .label_style((FONT, 18))
            .draw()?;
        if second.is_none() {
            let line: Vec<(f64, f64)> = x_num.iter().copied().zip(ys_num.iter().copied()).collect();
            chart.draw_series(LineSeries::new(line, BLACK.stroke_width(2)))?;
        }
        for (k, &r) in rows.iter().enumerate() {
            let p = (x_num[k], ys_num[k]);
            chart.draw_series(std::iter::once(Circle::new(p, 7, fill(cells[r]).filled())))?;
            let px = chart.backend_coord(&p);
            mark(px, cells[r], root)?;
            if best.is_some_and(|(b, _)| b == r) {
                chart.draw_series(std::iter::once(Circle::new(p, 14, RED.stroke_width(3))))?;
            }
        }
        return Ok(());
    }
    let y_col = key_col(&input.keys[1]);
    let ys = axis_values(&row_refs, y_col);
    let (nx, ny) = (xs.len() as f64, ys.len() as f64);
    let mut chart = ChartBuilder::on(&plot_area)
        .margin(16)
        .x_label_area_size(60)
        .y_label_area_size(110)
        .build_cartesian_2d(0.0..nx, 0.0..ny)?;
    let x_names = xs.clone();
    let y_names = ys.clone();
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(key_label(&input.keys[0]))
        .y_desc(key_label(&input.keys[1]))
        .axis_desc_style((FONT, 22))
        .label_style((FONT, 18))
        // Ticks every half cell, so that every centre has one; the formatter names every stride-th centre.
        .x_labels(xs.len() * 2 + 1)
        .y_labels(ys.len() * 2 + 1)
        .x_label_formatter(&|v| index_label(*v, &x_names))
        .y_label_formatter(&|v| index_label(*v, &y_names))
        .draw()?;
    for &r in &rows {
        let row = &keys[r];
        let (Some(i), Some(j)) = (
            xs.iter().position(|v| *v == row[x_col]),
            ys.iter().position(|v| *v == row[y_col]),
        ) else {
            continue;
        };
        let (i, j) = (i as f64, j as f64);
        chart.draw_series(std::iter::once(Rectangle::new(
            [(i, j), (i + 1.0, j + 1.0)],
            fill(cells[r]).filled(),
        )))?;
        let centre = chart.backend_coord(&(i + 0.5, j + 0.5));
        mark(centre, cells[r], root)?;
        if best.is_some_and(|(b, _)| b == r) {
            let radius =
                (chart.backend_coord(&(i + 1.0, j)).0 - chart.backend_coord(&(i, j)).0) / 2;
            chart.draw_series(std::iter::once(Circle::new(
                (i + 0.5, j + 0.5),
                radius.clamp(6, 40),
                RED.stroke_width(3),
            )))?;
        }
    }
    Ok(())
}

fn w_of<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>) -> u32 {
    area.dim_in_pixel().0
}

/// The label of a grid axis at `v`: the value's text at the centres of the labelled cells (see
/// [`labelled`]), nothing elsewhere.
fn index_label(v: f64, names: &[String]) -> String {
    let i = v - 0.5;
    if (i - i.round()).abs() < 1e-6 && i >= 0.0 && labelled(i.round() as usize, names.len()) {
        names
            .get(i.round() as usize)
            .map(|s| value_text(s))
            .unwrap_or_default()
    } else {
        String::new()
    }
}

/// Whether cell `i` of `n` is labelled: every stride-th from the first (at most ten in all) and the last
/// always (the ends of the range are what a reader looks for), never two within a stride of each other.
fn labelled(i: usize, n: usize) -> bool {
    let stride = n.div_ceil(10).max(1);
    i + 1 == n || (i.is_multiple_of(stride) && i + stride < n)
}

fn range(values: &[f64]) -> (f64, f64) {
    let lo = values.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let pad = ((hi - lo) * 0.06).max(1e-9 + 0.06 * lo.abs().max(1e-3));
    (lo - pad, hi + pad)
}

/// The colour bar's labelled values, lowest first: its two ends (the smallest and largest value drawn) and
/// the round numbers between them (multiples of 1, 2 or 5 × 10ⁿ, at most six steps over the range), leaving
/// out those closer to an end than `min_gap` (a fraction of the range).
fn bar_ticks(lo: f64, hi: f64, min_gap: f64) -> Vec<f64> {
    let range = hi - lo;
    if !(range.is_finite() && range > 0.0) {
        return vec![lo];
    }
    // The finest step with at most six steps over the range.
    let magnitude = 10_f64.powf((range / 6.0).log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * magnitude)
        .find(|&s| range / s <= 6.0)
        .unwrap_or(10.0 * magnitude);
    let mut ticks = vec![lo];
    let first = (lo / step).ceil();
    // At most seven round numbers fit; counting them also ends the loop where `first + j` no longer changes
    // (a range of round-off on large values).
    for j in 0..8_u8 {
        let v = (first + f64::from(j)) * step;
        if v > hi {
            break;
        }
        let last = ticks.last().copied().unwrap_or(lo);
        if v > last && v - lo >= min_gap * range && hi - v >= min_gap * range {
            ticks.push(v);
        }
    }
    ticks.push(hi);
    ticks
}

fn draw_bar<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    lo: f64,
    hi: f64,
    heading: &str,
) -> DrawResult<DB> {
    let (_, h) = area.dim_in_pixel();
    let (top, bottom) = (40_i32, h as i32 - 80);
    let steps = 100;
    for k in 0..steps {
        let f0 = f64::from(k) / f64::from(steps);
        let y0 = bottom - ((bottom - top) as f64 * f0) as i32;
        let y1 = bottom - ((bottom - top) as f64 * (f0 + 1.0 / f64::from(steps))) as i32;
        area.draw(&Rectangle::new(
            [(20, y1), (50, y0 + 1)],
            ViridisRGB::get_color(f0 as f32).filled(),
        ))?;
    }
    // Labels at least 30 px apart: the ends and the round numbers between them.
    let min_gap = 30.0 / f64::from((bottom - top).max(1));
    for v in bar_ticks(lo, hi, min_gap) {
        let f = (v - lo) / (hi - lo);
        let y = bottom - ((bottom - top) as f64 * f) as i32;
        area.draw(&PathElement::new(vec![(50, y), (56, y)], BLACK))?;
        area.draw(&Text::new(
            value_text(&format!("{v}")),
            (60, y - 9),
            (FONT, 18).into_font().color(&BLACK),
        ))?;
    }
    area.draw(&Text::new(
        heading.to_string(),
        (10, 10),
        (FONT, 18).into_font().color(&BLACK),
    ))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::{bar_ticks, labelled, value_text};

    #[test]
    fn the_colour_bar_labels_its_ends_and_round_numbers_between() {
        let shown = |lo, hi| -> Vec<String> {
            bar_ticks(lo, hi, 0.05)
                .iter()
                .map(|v| value_text(&format!("{v}")))
                .collect()
        };
        assert_eq!(shown(1.47, 39.91), ["1.47", "10", "20", "30", "39.91"]);
        assert_eq!(
            shown(0.002, 0.029),
            ["0.002", "0.005", "0.01", "0.015", "0.02", "0.025", "0.029"]
        );
        // 0 is within 5 % of the end -0.01, so only the end is labelled there.
        assert_eq!(
            shown(-0.01, 1.0),
            ["-0.01", "0.2", "0.4", "0.6", "0.8", "1"]
        );
        assert_eq!(shown(3.0, 3.0), ["3"]);
        // Round-off on large values: 1e17 and the next float up, 16 apart, where the step (5) times the count
        // (2e16) stays the same when the count goes up by one. It ends, with the two ends only.
        assert_eq!(bar_ticks(1e17, 1e17 + 16.0, 0.05), [1e17, 1e17 + 16.0]);
        let tiny = bar_ticks(100.0, 100.0 + 1e-12, 0.05);
        assert!(
            tiny.len() <= 9 && tiny.windows(2).all(|w| w[0] < w[1]),
            "{tiny:?}"
        );
    }

    #[test]
    fn at_most_ten_cells_are_labelled_the_ends_always() {
        for n in 1..=40 {
            let shown: Vec<usize> = (0..n).filter(|&i| labelled(i, n)).collect();
            assert!(shown.len() <= 10, "{n}: {shown:?}");
            assert_eq!((shown[0], shown[shown.len() - 1]), (0, n - 1), "{n}");
            // Every cell up to ten; beyond that no two side by side (their labels would overlap).
            if n <= 10 {
                assert_eq!(shown.len(), n);
            } else {
                assert!(shown.windows(2).all(|w| w[1] - w[0] >= 2), "{n}: {shown:?}");
            }
        }
    }
}
