//! The paper's six panels as one composite figure, PNG and SVG, drawn with plotters and a bundled font.
//!
//! (a) x, (b) y, (c) φ with their references; (d) the tracking errors; (e) the applied wheel forces with their
//! ±μN_i limits; (f) θ̂(t) with the true θ dashed. With a baseline (adaptation off) its curves are overlaid.
//! On request a fourth row adds (g) the feasibility ρ(t) with the line ρ = 1 and (h) the information λ_min(t).

use crate::output::atomic::AtomicFile;
use crate::palette;
use crate::sim::Snapshot;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// The font every figure uses, bundled so the output is the same on every machine (DejaVu Sans, see
/// `assets/fonts/DejaVu-LICENSE.txt`).
const FONT_BYTES: &[u8] = include_bytes!("../assets/fonts/DejaVuSans.ttf");
pub(crate) const FONT: &str = "sans-serif";

/// Pixel size of the composite (two panels across, three down, for a printed column).
pub const FIGURE_SIZE_PX: (u32, u32) = (1400, 1650);
/// Height the fourth row (ρ, λ_min) adds, pixels.
pub const EXTRA_ROW_PX: u32 = 527;

/// The panels beyond the paper's six.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct ExtraPanels {
    /// (g) the feasibility ρ(t) with the line ρ = 1.
    pub feasibility: bool,
    /// (h) λ_min(t) of the information window.
    pub information: bool,
}

impl ExtraPanels {
    /// Whether any is asked for.
    pub fn any(&self) -> bool {
        self.feasibility || self.information
    }
}

/// Why a figure could not be drawn.
#[derive(Debug, thiserror::Error)]
pub enum FigureError {
    /// The bundled font failed to load.
    #[error("the bundled font could not be loaded")]
    Font,
    /// Nothing to draw.
    #[error("no samples to plot")]
    Empty,
    /// The drawing backend failed.
    #[error("drawing the figure failed")]
    Draw(#[source] Box<dyn std::error::Error + Send + Sync>),
    /// Writing the file failed.
    #[error("{0}")]
    Output(#[from] crate::output::OutputError),
    /// Encoding the PNG failed.
    #[error(transparent)]
    Png(#[from] crate::output::png::PngError),
}

/// The time series a figure needs, one entry per sample.
#[derive(Debug, Clone, Default)]
pub struct Series {
    t: Vec<f64>,
    pose: [Vec<f64>; 3],
    desired: [Vec<f64>; 3],
    error: [Vec<f64>; 3],
    applied: [Vec<f64>; 4],
    limits: [Vec<f64>; 4],
    theta_hat: [Vec<f64>; 7],
    theta: [Vec<f64>; 7],
    rho: Vec<f64>,
    info_min: Vec<f64>,
}

impl Series {
    /// Appends one sample.
    pub fn push(&mut self, s: &Snapshot) {
        self.t.push(s.t_s);
        for i in 0..3 {
            self.pose[i].push(s.pose[i]);
            self.desired[i].push(s.desired.pose[i]);
            self.error[i].push(s.pose_error[i]);
        }
        for i in 0..4 {
            self.applied[i].push(s.applied_n[i]);
            self.limits[i].push(s.limits_n[i]);
        }
        for i in 0..7 {
            self.theta_hat[i].push(s.theta_hat[i]);
            self.theta[i].push(s.theta[i]);
        }
        self.rho.push(s.rho);
        self.info_min.push(s.info_min);
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// Whether there are no samples.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }
}

/// What to draw.
#[derive(Debug, Clone, Copy)]
pub struct FigureInput<'a> {
    /// Title above the panels.
    pub title: &'a str,
    /// The MRAC run.
    pub mrac: &'a Series,
    /// The second robot (by default adaptation off), overlaid when present, with its label.
    pub baseline: Option<(&'a Series, &'a str)>,
    /// The panels beyond the paper's six.
    pub extra: ExtraPanels,
}

const fn rgb([r, g, b]: palette::Srgb8) -> RGBColor {
    RGBColor(r, g, b)
}

const AXIS_COLORS: [RGBColor; 3] = [
    rgb(palette::AXES[0]),
    rgb(palette::AXES[1]),
    rgb(palette::AXES[2]),
];
const WHEEL_COLORS: [RGBColor; 4] = [
    rgb(palette::WHEELS[0]),
    rgb(palette::WHEELS[1]),
    rgb(palette::WHEELS[2]),
    rgb(palette::WHEELS[3]),
];
const THETA_COLORS: [RGBColor; 7] = [
    rgb(palette::PARAMETERS[0]),
    rgb(palette::PARAMETERS[1]),
    rgb(palette::PARAMETERS[2]),
    rgb(palette::PARAMETERS[3]),
    rgb(palette::PARAMETERS[4]),
    rgb(palette::PARAMETERS[5]),
    rgb(palette::PARAMETERS[6]),
];
const BASELINE_COLOR: RGBColor = rgb(palette::BASELINE);

pub(crate) fn register_font() -> Result<(), FigureError> {
    static REGISTERED: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| {
        plotters::style::register_font(FONT, FontStyle::Normal, FONT_BYTES).is_ok()
            && plotters::style::register_font(FONT, FontStyle::Italic, FONT_BYTES).is_ok()
    });
    if ok { Ok(()) } else { Err(FigureError::Font) }
}

/// Draws the figure and writes `png_path` and `svg_path`: both appear, or (on any error) neither.
///
/// # Errors
/// Font or drawing failure, no samples, or an output error.
pub fn write_figure(
    input: &FigureInput<'_>,
    png_path: &Path,
    svg_path: &Path,
) -> Result<(), FigureError> {
    register_font()?;
    if input.mrac.is_empty() {
        return Err(FigureError::Empty);
    }
    let (w, mut h) = FIGURE_SIZE_PX;
    if input.extra.any() {
        h += EXTRA_ROW_PX;
    }
    let mut pixels = vec![0_u8; w as usize * h as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut pixels, (w, h)).into_drawing_area();
        draw(&root, input).map_err(|e| FigureError::Draw(Box::new(e)))?;
        root.present().map_err(|e| FigureError::Draw(Box::new(e)))?;
    }
    let png = crate::output::png::encode_rgb(&pixels, w, h)?;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (w, h)).into_drawing_area();
        draw(&root, input).map_err(|e| FigureError::Draw(Box::new(e)))?;
        root.present().map_err(|e| FigureError::Draw(Box::new(e)))?;
    }
    let mut png_file = AtomicFile::create("--out", png_path)?;
    png_file.write_all(&png)?;
    let mut svg_file = AtomicFile::create("--out", svg_path)?;
    svg_file.write_all(svg.as_bytes())?;
    crate::output::atomic::commit_all(vec![png_file, svg_file])?;
    Ok(())
}

type DrawResult<DB> = Result<(), DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

#[expect(
    clippy::needless_range_loop,
    reason = "series, colours and labels are parallel arrays indexed by axis, wheel or parameter"
)]
fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    input: &FigureInput<'_>,
) -> DrawResult<DB> {
    root.fill(&WHITE)?;
    let title_h = 70;
    let (title_area, body) = root.split_vertically(title_h);
    let title = match input.baseline {
        Some((_, label)) => format!("{}  —  MRAC (colour) vs {label} (grey)", input.title),
        None => input.title.to_string(),
    };
    title_area.draw(&Text::new(
        title,
        (30, 20),
        (FONT, 34).into_font().color(&BLACK),
    ))?;
    let panels = body.split_evenly((if input.extra.any() { 4 } else { 3 }, 2));
    let m = input.mrac;
    let b = input.baseline.map(|(series, _)| series);
    let b_label = input.baseline.map_or("", |(_, label)| label);
    // (a), (b), (c): pose and reference.
    let labels = [
        ("(a) x(t)", "x (m)"),
        ("(b) y(t)", "y (m)"),
        ("(c) φ(t)", "φ (rad)"),
    ];
    let names = ["x", "y", "φ"];
    for axis in 0..3 {
        let mut curves = Vec::new();
        if let Some(b) = b {
            curves.push(Curve::solid(
                &b.t,
                &b.pose[axis],
                BASELINE_COLOR,
                b_label.to_string(),
            ));
        }
        curves.push(Curve::solid(
            &m.t,
            &m.pose[axis],
            AXIS_COLORS[axis],
            format!("{}-actual", names[axis]),
        ));
        curves.push(Curve::dashed(
            &m.t,
            &m.desired[axis],
            BLACK,
            format!("{}-desired", names[axis]),
        ));
        panel(&panels[axis], labels[axis].0, labels[axis].1, &curves, &[])?;
    }
    // (d) errors.
    let mut curves = b.map_or_else(Vec::new, |b| {
        baseline_curves(&b.t, &b.error, &AXIS_COLORS, b_label)
    });
    for i in 0..3 {
        let label = ["x − x_d (m)", "y − y_d (m)", "φ − φ_d (rad)"][i].to_string();
        curves.push(Curve::solid(&m.t, &m.error[i], AXIS_COLORS[i], label));
    }
    panel(
        &panels[3],
        "(d) tracking errors (±5 cm dashed)",
        "error (m, rad)",
        &curves,
        &[-0.05, 0.05],
    )?;
    // (e) applied wheel forces with limits.
    let mut curves = b.map_or_else(Vec::new, |b| {
        baseline_curves(&b.t, &b.applied, &WHEEL_COLORS, b_label)
    });
    for i in 0..4 {
        curves.push(Curve::solid(
            &m.t,
            &m.applied[i],
            WHEEL_COLORS[i],
            format!("wheel {}", i + 1),
        ));
    }
    let negated: Vec<Vec<f64>> = (0..4)
        .map(|i| m.limits[i].iter().map(|v| -v).collect())
        .collect();
    for i in 0..4 {
        let label = if i == 0 {
            "±μ·N_i".to_string()
        } else {
            String::new()
        };
        curves.push(Curve::dotted(
            &m.t,
            &m.limits[i],
            blend(WHEEL_COLORS[i]),
            label,
        ));
        curves.push(Curve::dotted(
            &m.t,
            &negated[i],
            blend(WHEEL_COLORS[i]),
            String::new(),
        ));
    }
    panel(
        &panels[4],
        "(e) applied wheel forces u_s",
        "force (N)",
        &curves,
        &[],
    )?;
    // (f) estimates with true values dashed.
    let mut curves: Vec<Curve<'_>> = Vec::new();
    for i in 0..7 {
        curves.push(Curve::dashed(
            &m.t,
            &m.theta[i],
            THETA_COLORS[i],
            String::new(),
        ));
    }
    for i in 0..7 {
        curves.push(Curve::solid(
            &m.t,
            &m.theta_hat[i],
            THETA_COLORS[i],
            format!("θ{} estimate", i + 1),
        ));
    }
    panel(
        &panels[5],
        "(f) estimates (solid), true θ (dashed)",
        "θ (kg, kg·m², kg·m)",
        &curves,
        &[],
    )?;
    let mut next = 6;
    if input.extra.feasibility {
        let one = vec![1.0; m.t.len()];
        let mut curves = scalar_curves(input, |s| &s.rho, "ρ");
        curves.insert(
            curves.len() - 1,
            Curve::dotted(&m.t, &one, RGBColor(200, 40, 40), "ρ = 1".to_string()),
        );
        let caption = format!(
            "({}) feasibility: best wheel utilisation ρ",
            panel_letter(next)
        );
        panel(&panels[next], &caption, "ρ", &curves, &[])?;
        next += 1;
    }
    if input.extra.information {
        let curves = scalar_curves(input, |s| &s.info_min, "λ_min");
        let caption = format!(
            "({}) information: λ_min of ∫YᵀY dt over 10 s",
            panel_letter(next)
        );
        panel(&panels[next], &caption, "λ_min", &curves, &[])?;
    }
    Ok(())
}

/// Height of one row of a panel's key, pixels.
const KEY_ROW_PX: u32 = 30;
/// Width of a key entry's line sample, pixels.
const KEY_SAMPLE_PX: i32 = 30;

/// One key entry placed in its row: x offset, colour, dash and label.
type KeyEntry = (i32, RGBColor, Dash, String);

/// Places the labelled curves left to right, wrapping to a new row where the panel's width ends.
fn key_layout<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[&Curve<'_>],
) -> Vec<Vec<KeyEntry>> {
    let width = i32::try_from(area.dim_in_pixel().0).unwrap_or(i32::MAX);
    let font: TextStyle<'_> = (FONT, 22).into_font().into();
    let mut rows: Vec<Vec<KeyEntry>> = Vec::new();
    let mut x = width;
    for c in entries {
        let text_w = area
            .estimate_text_size(&c.label, &font)
            .map_or(12 * c.label.chars().count() as i32, |(w, _)| w as i32);
        let w = KEY_SAMPLE_PX + 8 + text_w + 24;
        if x + w > width {
            rows.push(Vec::new());
            x = 100;
        }
        if let Some(row) = rows.last_mut() {
            row.push((x, c.color, c.dash, c.label.clone()));
        }
        x += w;
    }
    rows
}

fn draw_key<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    rows: &[Vec<KeyEntry>],
) -> DrawResult<DB> {
    let font = (FONT, 22).into_font().color(&BLACK);
    for (r, row) in rows.iter().enumerate() {
        let y = KEY_ROW_PX as i32 * r as i32 + KEY_ROW_PX as i32 / 2 + 2;
        for (x, color, dash, label) in row {
            let style = color.stroke_width(3);
            let segments: Vec<(i32, i32)> = match dash {
                Dash::Solid => vec![(0, KEY_SAMPLE_PX)],
                Dash::Dashed => vec![(0, 11), (19, KEY_SAMPLE_PX)],
                Dash::Dotted => vec![(0, 4), (9, 13), (18, 22), (27, KEY_SAMPLE_PX)],
            };
            for (a, b) in segments {
                area.draw(&PathElement::new(vec![(x + a, y), (x + b, y)], style))?;
            }
            area.draw(&Text::new(
                label.clone(),
                (x + KEY_SAMPLE_PX + 8, y - 11),
                font.clone(),
            ))?;
        }
    }
    Ok(())
}

/// The second robot's curves of a panel: one dashed, paler curve per series, labelled once.
fn baseline_curves<'a>(
    t: &'a [f64],
    series: &'a [Vec<f64>],
    colors: &[RGBColor],
    label: &str,
) -> Vec<Curve<'a>> {
    series
        .iter()
        .zip(colors)
        .enumerate()
        .map(|(i, (v, c))| {
            let label = if i == 0 {
                label.to_string()
            } else {
                String::new()
            };
            Curve::dashed(t, v, blend(*c), label)
        })
        .collect()
}

fn blend(c: RGBColor) -> RGBColor {
    let mix = |v: u8| ((u16::from(v) + 2 * 200) / 3) as u8;
    RGBColor(mix(c.0), mix(c.1), mix(c.2))
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum Dash {
    Solid,
    Dashed,
    Dotted,
}

struct Curve<'a> {
    t: &'a [f64],
    v: &'a [f64],
    color: RGBColor,
    label: String,
    dash: Dash,
}

impl<'a> Curve<'a> {
    fn solid(t: &'a [f64], v: &'a [f64], color: RGBColor, label: String) -> Self {
        Self {
            t,
            v,
            color,
            label,
            dash: Dash::Solid,
        }
    }
    fn dashed(t: &'a [f64], v: &'a [f64], color: RGBColor, label: String) -> Self {
        Self {
            t,
            v,
            color,
            label,
            dash: Dash::Dashed,
        }
    }
    fn dotted(t: &'a [f64], v: &'a [f64], color: RGBColor, label: String) -> Self {
        Self {
            t,
            v,
            color,
            label,
            dash: Dash::Dotted,
        }
    }
}

fn value_range(curves: &[Curve<'_>], extra: &[f64]) -> (f64, f64) {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for v in curves.iter().flat_map(|c| c.v.iter()).chain(extra.iter()) {
        if v.is_finite() {
            lo = lo.min(*v);
            hi = hi.max(*v);
        }
    }
    if !lo.is_finite() {
        return (-1.0, 1.0);
    }
    let span = (hi - lo).max(1e-3 * hi.abs().max(lo.abs())).max(1e-6);
    let pad = 0.06 * span;
    let mid = 0.5 * (lo + hi);
    let half = 0.5 * span + pad;
    (mid - half, mid + half)
}

fn panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    caption: &str,
    y_label: &str,
    curves: &[Curve<'_>],
    guides: &[f64],
) -> DrawResult<DB> {
    let t_max = curves
        .iter()
        .filter_map(|c| c.t.last().copied())
        .fold(0.0_f64, f64::max)
        .max(1e-3);
    let (lo, hi) = value_range(curves, &[]);
    let area = area.margin(8, 16, 8, 40);
    // The key goes in a strip under the chart, never over the curves.
    let entries: Vec<&Curve<'_>> = curves.iter().filter(|c| !c.label.is_empty()).collect();
    let key_rows = key_layout(&area, &entries);
    let key_h = KEY_ROW_PX * key_rows.len() as u32 + 4;
    let (area, key_area) = area.split_vertically(area.dim_in_pixel().1.saturating_sub(key_h));
    draw_key(&key_area, &key_rows)?;
    let mut chart = ChartBuilder::on(&area)
        .caption(caption, (FONT, 32))
        .x_label_area_size(62)
        .y_label_area_size(100)
        .build_cartesian_2d(0.0..t_max, lo..hi)?;
    chart
        .configure_mesh()
        .x_desc("t (s)")
        .y_desc(y_label)
        .axis_desc_style((FONT, 27))
        .label_style((FONT, 24))
        .light_line_style(RGBColor(235, 235, 235))
        .bold_line_style(RGBColor(215, 215, 215))
        .x_labels(6)
        .y_labels(6)
        .x_label_formatter(&|v| tick_label(*v))
        .y_label_formatter(&|v| tick_label(*v))
        .draw()?;
    for &g in guides {
        if g > lo && g < hi {
            chart.draw_series(DashedLineSeries::new(
                [(0.0, g), (t_max, g)],
                6,
                6,
                RGBColor(170, 170, 170).stroke_width(1),
            ))?;
        }
    }
    for c in curves {
        let points = c.t.iter().copied().zip(c.v.iter().copied());
        let style = c.color.stroke_width(3);
        match c.dash {
            Dash::Solid => chart.draw_series(LineSeries::new(points, style))?,
            Dash::Dashed => chart.draw_series(DashedLineSeries::new(points, 14, 8, style))?,
            Dash::Dotted => {
                chart.draw_series(DashedLineSeries::new(points, 4, 6, c.color.stroke_width(2)))?
            }
        };
    }
    Ok(())
}

/// One scalar series of both robots: the second robot's dashed grey (first), the MRAC run's solid (last).
fn scalar_curves<'a>(
    input: &FigureInput<'a>,
    series: impl Fn(&'a Series) -> &'a [f64],
    name: &str,
) -> Vec<Curve<'a>> {
    let mut curves: Vec<Curve<'a>> = input.baseline.map_or_else(Vec::new, |(b, label)| {
        vec![Curve::dashed(
            &b.t,
            series(b),
            BASELINE_COLOR,
            label.to_string(),
        )]
    });
    curves.push(Curve::solid(
        &input.mrac.t,
        series(input.mrac),
        rgb(palette::LYAPUNOV),
        name.to_string(),
    ));
    curves
}

/// The letter of the panel at `index` (0 = a).
fn panel_letter(index: usize) -> char {
    char::from(b'a' + u8::try_from(index.min(25)).unwrap_or(25))
}

/// A tick label without float noise: up to four significant decimals, trailing zeros dropped, no "-0".
fn tick_label(v: f64) -> String {
    let text = format!("{:.4}", v);
    let trimmed = text.trim_end_matches('0').trim_end_matches('.');
    match trimmed {
        "-0" | "" => "0".to_string(),
        t => t.to_string(),
    }
}
