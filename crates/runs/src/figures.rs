//! The paper's six panels as one composite figure, PNG and SVG, drawn with plotters and a bundled font.
//!
//! (a) x, (b) y, (c) φ with their references; (d) the tracking errors; (e) the applied wheel forces with their
//! ±μN_i limits; (f) θ̂(t) with the true θ dashed. With a baseline (adaptation off) its curves are overlaid.
//! On request a fourth row adds (g) the feasibility ρ(t) with the line ρ = 1 and (h) the information λ_min(t).

use mecanum_core::sim::Snapshot;
use mecanum_io::output::atomic::AtomicFile;
use mecanum_scene::palette;
use mecanum_scene::plot_spec::{self, PlotSpec, Quantity, Role};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// The font every figure uses, bundled so the output is the same on every machine (DejaVu Sans, see
/// `assets/fonts/DejaVu-LICENSE.txt`).
const FONT_BYTES: &[u8] = mecanum_scene::fonts::SANS_TTF;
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
    Output(#[from] mecanum_io::output::OutputError),
    /// Encoding the PNG failed.
    #[error(transparent)]
    Png(#[from] mecanum_io::output::png::PngError),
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
    lyapunov: Vec<f64>,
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
        self.lyapunov.push(s.lyapunov);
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

    /// The values of `q` at every sample.
    fn column(&self, q: Quantity) -> std::borrow::Cow<'_, [f64]> {
        use std::borrow::Cow;
        match q {
            Quantity::Pose(i) => Cow::Borrowed(&self.pose[i]),
            Quantity::Desired(i) => Cow::Borrowed(&self.desired[i]),
            Quantity::Error(i) => Cow::Borrowed(&self.error[i]),
            Quantity::Applied(i) => Cow::Borrowed(&self.applied[i]),
            Quantity::Limit(i) => Cow::Borrowed(&self.limits[i]),
            Quantity::NegativeLimit(i) => Cow::Owned(self.limits[i].iter().map(|v| -v).collect()),
            Quantity::ThetaHat(j) => Cow::Borrowed(&self.theta_hat[j]),
            Quantity::Theta(j) => Cow::Borrowed(&self.theta[j]),
            Quantity::Lyapunov => Cow::Borrowed(&self.lyapunov),
            Quantity::Rho => Cow::Borrowed(&self.rho),
            Quantity::InfoMin => Cow::Borrowed(&self.info_min),
        }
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
        draw(&root, input, Glyphs::Bitmap).map_err(|e| FigureError::Draw(Box::new(e)))?;
        root.present().map_err(|e| FigureError::Draw(Box::new(e)))?;
    }
    let png = mecanum_io::output::png::encode_rgb(&pixels, w, h)?;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (w, h)).into_drawing_area();
        draw(&root, input, Glyphs::Text).map_err(|e| FigureError::Draw(Box::new(e)))?;
        root.present().map_err(|e| FigureError::Draw(Box::new(e)))?;
    }
    let mut png_file = AtomicFile::create("--out", png_path)?;
    png_file.write_all(&png)?;
    let mut svg_file = AtomicFile::create("--out", svg_path)?;
    svg_file.write_all(svg.as_bytes())?;
    mecanum_io::output::atomic::commit_all(vec![png_file, svg_file])?;
    Ok(())
}

/// How a backend sets text: the SVG keeps it as text (a browser shapes "θ̂" with its mark); the bitmap goes
/// through plotters' own rasteriser, which puts each glyph at the pen and so would draw the circumflex beside
/// the θ: there θ̂ is the font's precomposed glyph at U+E000 (made by `assets/fonts/subset.sh`).
#[derive(Debug, Clone, Copy, PartialEq)]
enum Glyphs {
    Text,
    Bitmap,
}

impl Glyphs {
    fn set(self, text: &str) -> String {
        match self {
            Glyphs::Text => text.to_owned(),
            Glyphs::Bitmap => text.replace("θ\u{302}", "\u{E000}"),
        }
    }
}

type DrawResult<DB> = Result<(), DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

/// The figure's panels: the paper's six ((a)–(c) each pose component, (d) the errors, (e) the wheel forces,
/// (f) the estimates), then ρ and λ_min when asked; each is a [`plot_spec`] definition the live plots share.
fn panel_specs(extra: ExtraPanels) -> Vec<PlotSpec> {
    let mut specs: Vec<PlotSpec> = (0..3).map(plot_spec::pose_axis).collect();
    specs.extend([
        plot_spec::errors(),
        plot_spec::forces(),
        plot_spec::estimates(),
    ]);
    if extra.feasibility {
        specs.push(plot_spec::feasibility());
    }
    if extra.information {
        specs.push(plot_spec::information());
    }
    specs
}

fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    input: &FigureInput<'_>,
    glyphs: Glyphs,
) -> DrawResult<DB> {
    root.fill(&WHITE)?;
    let title_h = 70;
    let (title_area, body) = root.split_vertically(title_h);
    let title = match input.baseline {
        Some((_, label)) => format!("{}  —  MRAC (colour) vs {label} (grey)", input.title),
        None => input.title.to_string(),
    };
    title_area.draw(&Text::new(
        glyphs.set(&title),
        (30, 20),
        (FONT, 34).into_font().color(&BLACK),
    ))?;
    let areas = body.split_evenly((if input.extra.any() { 4 } else { 3 }, 2));
    for (index, (spec, area)) in panel_specs(input.extra).iter().zip(&areas).enumerate() {
        let columns: Vec<std::borrow::Cow<'_, [f64]>> = spec
            .series
            .iter()
            .map(|s| input.mrac.column(s.quantity))
            .collect();
        let baseline: Option<Vec<std::borrow::Cow<'_, [f64]>>> = input
            .baseline
            .map(|(b, _)| spec.series.iter().map(|s| b.column(s.quantity)).collect());
        let mut curves = Vec::new();
        // The second robot first (under the first robot's curves), one dashed paler curve per value.
        if let (Some(b), Some((series, _))) = (&baseline, input.baseline) {
            for (s, column) in spec.series.iter().zip(b) {
                if s.role == Role::Value {
                    curves.push(Curve::dashed(&series.t, column, blend(rgb(s.colour))));
                }
            }
        }
        for (s, column) in spec.series.iter().zip(&columns) {
            let colour = rgb(s.colour);
            curves.push(match s.role {
                Role::Value => Curve::solid(&input.mrac.t, column, colour),
                Role::Reference => Curve::dashed(&input.mrac.t, column, colour),
                Role::Limit => Curve::dotted(&input.mrac.t, column, blend(colour)),
                Role::Guide => Curve::dotted(&input.mrac.t, column, colour),
            });
        }
        let mut key: Vec<KeyItem> = spec
            .key
            .iter()
            .map(|k| KeyItem {
                colour: k.colour.map_or(BLACK, rgb),
                dash: dash_of(k.role),
                text: glyphs.set(&k.text),
            })
            .collect();
        if let Some((_, label)) = input.baseline {
            key.push(KeyItem {
                colour: BASELINE_COLOR,
                dash: Dash::Dashed,
                text: label.to_string(),
            });
        }
        let mut guides = Vec::new();
        for g in &spec.guides {
            guides.push(g.value);
            if spec.symmetric_guides {
                guides.push(-g.value);
            }
        }
        let caption = glyphs.set(&format!("({}) {}", panel_letter(index), spec.title));
        let y_label = glyphs.set(spec.y_label);
        panel(
            area,
            &caption,
            &y_label,
            spec.min_span,
            &curves,
            &key,
            &guides,
        )?;
    }
    Ok(())
}

/// A key's swatch style for a role.
fn dash_of(role: Role) -> Dash {
    match role {
        Role::Value => Dash::Solid,
        Role::Reference => Dash::Dashed,
        Role::Limit | Role::Guide => Dash::Dotted,
    }
}

/// One entry of a panel's key.
struct KeyItem {
    colour: RGBColor,
    dash: Dash,
    text: String,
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
    entries: &[KeyItem],
) -> Vec<Vec<KeyEntry>> {
    let width = i32::try_from(area.dim_in_pixel().0).unwrap_or(i32::MAX);
    let font: TextStyle<'_> = (FONT, 22).into_font().into();
    let mut rows: Vec<Vec<KeyEntry>> = Vec::new();
    let mut x = width;
    for c in entries {
        let text_w = area
            .estimate_text_size(&c.text, &font)
            .map_or(12 * c.text.chars().count() as i32, |(w, _)| w as i32);
        let w = KEY_SAMPLE_PX + 8 + text_w + 24;
        if x + w > width {
            rows.push(Vec::new());
            x = 100;
        }
        if let Some(row) = rows.last_mut() {
            row.push((x, c.colour, c.dash, c.text.clone()));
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
    dash: Dash,
}

impl<'a> Curve<'a> {
    fn solid(t: &'a [f64], v: &'a [f64], color: RGBColor) -> Self {
        Self {
            t,
            v,
            color,
            dash: Dash::Solid,
        }
    }
    fn dashed(t: &'a [f64], v: &'a [f64], color: RGBColor) -> Self {
        Self {
            t,
            v,
            color,
            dash: Dash::Dashed,
        }
    }
    fn dotted(t: &'a [f64], v: &'a [f64], color: RGBColor) -> Self {
        Self {
            t,
            v,
            color,
            dash: Dash::Dotted,
        }
    }
}

/// The value axis' range: the data's (at least `min_span` wide, so round-off is not magnified) with a margin.
fn value_range(curves: &[Curve<'_>], min_span: f64) -> (f64, f64) {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for v in curves.iter().flat_map(|c| c.v.iter()) {
        if v.is_finite() {
            lo = lo.min(*v);
            hi = hi.max(*v);
        }
    }
    if !lo.is_finite() {
        return (-1.0, 1.0);
    }
    let (lo, hi) = mecanum_scene::axis::shown_range(lo, hi, min_span);
    let span = (hi - lo).max(1e-3 * hi.abs().max(lo.abs())).max(1e-12);
    let pad = 0.06 * span;
    let mid = 0.5 * (lo + hi);
    let half = 0.5 * span + pad;
    (mid - half, mid + half)
}

fn panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    caption: &str,
    y_label: &str,
    min_span: f64,
    curves: &[Curve<'_>],
    key: &[KeyItem],
    guides: &[f64],
) -> DrawResult<DB> {
    let t_max = curves
        .iter()
        .filter_map(|c| c.t.last().copied())
        .fold(0.0_f64, f64::max)
        .max(1e-3);
    let (lo, hi) = value_range(curves, min_span);
    let area = area.margin(8, 16, 8, 40);
    // The key goes in a strip under the chart, never over the curves.
    let key_rows = key_layout(&area, key);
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
        .x_label_formatter(&|v| tick_label(*v, 0.0, t_max))
        .y_label_formatter(&|v| tick_label(*v, lo, hi))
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

/// The letter of the panel at `index` (0 = a).
fn panel_letter(index: usize) -> char {
    char::from(b'a' + u8::try_from(index.min(25)).unwrap_or(25))
}

/// A tick's label on an axis from `lo` to `hi` (plotters places about six): at most four significant digits,
/// an SI prefix for very large or small values (the live plots' rule, [`mecanum_scene::axis::label`]).
fn tick_label(v: f64, lo: f64, hi: f64) -> String {
    let step = mecanum_scene::axis::nice_step((hi - lo).abs() / 6.0);
    mecanum_scene::axis::label(v, step, lo.abs().max(hi.abs()))
}

/// What `figures` is asked for.
#[derive(Debug, Clone)]
pub struct FiguresOptions {
    /// The directory for `<scenario>.png` and `.svg` (created with its parents if missing).
    pub out: std::path::PathBuf,
    /// The second robot, drawn dashed beside the first.
    pub compare: Option<mecanum_core::scenario::compare::Comparison>,
    /// Samples per simulated second.
    pub sample_hz: f64,
    /// Panels beyond the paper's six.
    pub extra: ExtraPanels,
}

/// What `figures` wrote and ran.
#[derive(Debug, Clone)]
pub struct FiguresSummary {
    /// The PNG.
    pub png: std::path::PathBuf,
    /// The SVG.
    pub svg: std::path::PathBuf,
    /// The first robot's run.
    pub robot: mecanum_core::run::RunSummary,
    /// The second robot's, with its label.
    pub compare: Option<(String, mecanum_core::run::RunSummary)>,
}

/// Why `figures` stopped.
#[derive(Debug, thiserror::Error)]
pub enum FiguresError {
    /// `--sample-hz` or another option.
    #[error(transparent)]
    Usage(#[from] mecanum_core::failures::UsageError),
    /// A parameter.
    #[error(transparent)]
    Param(#[from] mecanum_core::sim::ParamError),
    /// The output directory.
    #[error(transparent)]
    Output(#[from] mecanum_io::output::OutputError),
    /// Drawing or writing the figure.
    #[error(transparent)]
    Figure(#[from] FigureError),
    /// A signal.
    #[error(transparent)]
    Interrupted(#[from] mecanum_io::interrupt::Interrupted),
}

/// Runs a robot, keeping the series a figure needs.
fn collect(
    scenario: &mecanum_core::scenario::Scenario,
    sampling: mecanum_core::run::Sampling,
) -> Result<(Series, mecanum_core::run::RunSummary), FiguresError> {
    let mut series = Series::default();
    let summary = mecanum_core::run::run(scenario, sampling, |s| -> Result<(), FiguresError> {
        mecanum_io::interrupt::check()?;
        series.push(s);
        Ok(())
    })?;
    Ok((series, summary))
}

/// `figures`: runs `scenario` (and its second robot) and draws the paper's panels into `options.out`.
///
/// # Errors
/// A bad `--sample-hz` or output directory (before any work), a signal, drawing or writing the figure.
pub fn run_figures(
    scenario: &mecanum_core::scenario::Scenario,
    options: &FiguresOptions,
) -> Result<FiguresSummary, FiguresError> {
    use mecanum_io::output::dir::{Contents, OutputDir};
    let sampling = mecanum_core::run::Sampling::from_hz(options.sample_hz, scenario.config.dt_s)?;
    let compare_sampling = options
        .compare
        .as_ref()
        .map(|c| crate::simulate::compare_sampling(options.sample_hz, c))
        .transpose()?;
    let dir = OutputDir::claim("--out", &options.out, Contents::Any)?;
    let (mrac, robot) = collect(scenario, sampling)?;
    let baseline = match (&options.compare, compare_sampling) {
        (Some(c), Some(sampling)) => Some((c, collect(&c.scenario, sampling)?)),
        _ => None,
    };
    let png = dir.join(&format!("{}.png", scenario.slug));
    let svg = dir.join(&format!("{}.svg", scenario.slug));
    mecanum_io::interrupt::check()?;
    write_figure(
        &FigureInput {
            title: &scenario.file.name,
            mrac: &mrac,
            baseline: baseline
                .as_ref()
                .map(|(c, (series, _))| (series, c.label.as_str())),
            extra: options.extra,
        },
        &png,
        &svg,
    )?;
    Ok(FiguresSummary {
        png,
        svg,
        robot,
        compare: baseline.map(|(c, (_, s))| (c.label.clone(), s)),
    })
}

impl mecanum_core::exit::Classify for FigureError {
    fn exit_class(&self) -> mecanum_core::exit::ExitClass {
        match self {
            Self::Output(o) => o.exit_class(),
            _ => mecanum_core::exit::ExitClass::Failure,
        }
    }
}

impl mecanum_core::exit::Classify for FiguresError {
    fn exit_class(&self) -> mecanum_core::exit::ExitClass {
        use mecanum_core::exit::ExitClass;
        match self {
            Self::Usage(_) | Self::Param(_) => ExitClass::Invalid,
            Self::Output(o) => o.exit_class(),
            Self::Figure(f) => f.exit_class(),
            Self::Interrupted(i) => i.exit_class(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The top and bottom rows with ink, and the leftmost and rightmost columns, of `text` drawn by
    /// plotters' bitmap backend at 40 px.
    fn ink(text: &str) -> (u32, u32, u32, u32) {
        register_font().expect("font");
        let (w, h) = (120_u32, 80_u32);
        let mut pixels = vec![255_u8; (w * h * 3) as usize];
        {
            let root = BitMapBackend::with_buffer(&mut pixels, (w, h)).into_drawing_area();
            root.draw(&Text::new(
                text.to_owned(),
                (20, 20),
                (FONT, 40).into_font().color(&BLACK),
            ))
            .expect("draw");
            root.present().expect("present");
        }
        let dark: Vec<(u32, u32)> = (0..h)
            .flat_map(|y| (0..w).map(move |x| (x, y)))
            .filter(|(x, y)| pixels[((y * w + x) * 3) as usize] < 128)
            .collect();
        let (xs, ys): (Vec<u32>, Vec<u32>) = dark.into_iter().unzip();
        let min = |v: &[u32]| v.iter().copied().min().unwrap_or(0);
        let max = |v: &[u32]| v.iter().copied().max().unwrap_or(0);
        (min(&ys), max(&ys), min(&xs), max(&xs))
    }

    #[test]
    fn the_bitmap_draws_the_hat_over_theta_not_beside_it() {
        let set = Glyphs::Bitmap.set("θ\u{302}");
        assert_eq!(set, "\u{E000}");
        let (theta_top, theta_bottom, theta_left, theta_right) = ink("θ");
        let (top, bottom, left, right) = ink(&set);
        assert!(
            top + 6 < theta_top,
            "no hat above θ: top {top} vs θ's {theta_top}"
        );
        assert_eq!(bottom, theta_bottom);
        assert!(
            left >= theta_left.saturating_sub(2) && right <= theta_right + 2,
            "hat beside θ"
        );
        // What plotters does with the two code points: the mark lands beside the letter.
        let (_, _, _, plain_right) = ink("θ\u{302}");
        assert!(
            plain_right > theta_right + 4,
            "plotters now places marks: the substitution may go"
        );
    }
}
