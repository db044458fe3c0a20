//! The command line: one file per command, each with its arguments (`Args`) and a thin `exec` that calls the
//! library; here, the commands' list and what several share (the scenario and second-robot arguments, sizes,
//! progress bars).

pub mod figures;
pub mod inspect;
pub mod render;
pub mod scenarios;
pub mod simulate;
pub mod sweep;
pub mod sweep_merge;
pub mod view;

use clap::{Args, Parser, Subcommand};
use mecanum_mrac::exit::UsageError;
use mecanum_mrac::scenario::compare::Comparison;
use mecanum_mrac::scenario::{Scenario, ScenarioError, Setting};

/// What every command returns: an error with the class it arose with (`mecanum_mrac::exit`).
pub use mecanum_mrac::exit::Outcome;

#[derive(Parser, Debug)]
#[command(
    name = "mecanum-mrac",
    version,
    about = "A four-Mecanum-wheel robot on a slope under Model Reference Adaptive Control: simulate, plot, render.",
    long_about = None,
    after_help = concat!(
        "Scenarios are TOML files or built-in names (see `mecanum-mrac scenarios`).\n\n",
        "Exit status: 0 ok; 1 a file-system operation failed while working (disk full, permission denied, ",
        "read-only file system); 2 invalid input: an option, a scenario field, or an output path that cannot be ",
        "used (a directory for a file, a file for a directory, a directory another run holds), found before any ",
        "work, the message naming it and what is allowed; 3 a simulation diverged (either robot's; what was ",
        "computed up to then is written); 130, 143, 129 interrupted by Ctrl-C, SIGTERM, SIGHUP (temporary files ",
        "removed). Every output appears whole or not at all."
    )
)]
/// The command line.
pub struct Cli {
    /// The command; none opens the viewer.
    #[command(subcommand)]
    pub command: Option<Command>,
}

/// The commands.
#[derive(Subcommand, Debug)]
pub enum Command {
    /// Run a scenario and write its time series (CSV) and metrics (JSON).
    Simulate(simulate::SimulateArgs),
    /// Draw the paper's six panels for a scenario as PNG and SVG.
    Figures(figures::FiguresArgs),
    /// List the built-in scenarios, or print one as TOML.
    Scenarios(scenarios::ScenariosArgs),
    /// Render the 3D scene as a PNG frame sequence without a window (software adapters work).
    Render(render::RenderArgs),
    /// Open the interactive viewer (the default when no subcommand is given).
    View(view::ViewArgs),
    /// Run the scenario over a grid (or random samples) of values: one row of metrics per point, a heat map.
    Sweep(sweep::SweepArgs),
    /// Merge the shards of one sweep in DIR into sweep.csv and the heat map.
    SweepMerge(sweep_merge::SweepMergeArgs),
    /// Say what a recording (run.mcap) or a run.csv + run.json pair holds, checking that it reads back.
    Inspect(inspect::InspectArgs),
}

impl Command {
    /// Whether it draws (and so may load Mesa's drivers, which want `XDG_RUNTIME_DIR`).
    pub fn draws(&self) -> bool {
        matches!(self, Self::Render(_) | Self::View(_))
    }

    /// Runs it.
    ///
    /// # Errors
    /// The command's failure.
    pub fn exec(self) -> Outcome {
        match self {
            Self::Simulate(args) => simulate::exec(&args),
            Self::Figures(args) => figures::exec(&args),
            Self::Scenarios(args) => scenarios::exec(&args),
            Self::Render(args) => render::exec(&args),
            Self::View(args) => view::exec(&args),
            Self::Sweep(args) => sweep::exec(&args),
            Self::SweepMerge(args) => sweep_merge::exec(&args),
            Self::Inspect(args) => inspect::exec(&args),
        }
    }
}

/// `-s` and `--set`.
#[derive(Args, Debug)]
pub struct ScenarioArgs {
    /// A built-in scenario name (see `scenarios`) or a path to a TOML file.
    #[arg(long, short = 's', default_value = "paper-slope")]
    pub scenario: String,
    /// Override a field by its dotted path with a TOML value, e.g. `--set terrain.slope=0.2`
    /// or `--set controller.k=[100,100,100]`; repeatable, applied in order.
    #[arg(long = "set", value_name = "KEY=VALUE", allow_hyphen_values = true)]
    pub overrides: Vec<String>,
}

impl ScenarioArgs {
    /// The scenario, its warnings logged.
    ///
    /// # Errors
    /// The scenario's refusal.
    pub fn load(&self) -> Result<Scenario, ScenarioError> {
        let scenario = Scenario::load(&self.scenario, &self.overrides)?;
        for warning in scenario.warnings() {
            log::warn!("{warning}");
        }
        Ok(scenario)
    }
}

/// `--compare` and `--compare-set`.
#[derive(Args, Debug, Clone, Default)]
pub struct CompareArgs {
    /// Also run a second robot: the scenario's `[compare]`, or adaptation off when it has none.
    #[arg(long)]
    pub compare: bool,
    /// Override a field of the second robot (KEY=VALUE, like --set); repeatable; implies --compare.
    #[arg(
        long = "compare-set",
        value_name = "KEY=VALUE",
        allow_hyphen_values = true
    )]
    pub compare_set: Vec<String>,
}

impl CompareArgs {
    /// The second robot asked for, if any.
    ///
    /// # Errors
    /// Its settings' refusal.
    pub fn resolve(&self, scenario: &Scenario) -> Result<Option<Comparison>, ScenarioError> {
        if !self.compare && self.compare_set.is_empty() {
            return Ok(None);
        }
        scenario.comparison(&self.settings()?).map(Some)
    }

    /// `--compare-set`'s arguments as settings.
    ///
    /// # Errors
    /// One that is not `KEY=VALUE` with a field path for a key.
    pub fn settings(&self) -> Result<Vec<Setting>, ScenarioError> {
        self.compare_set
            .iter()
            .map(|a| Setting::parse("--compare-set", a))
            .collect()
    }
}

/// `WIDTHxHEIGHT` of `--size`.
///
/// # Errors
/// [`UsageError`] naming the flag and the form.
pub fn parse_size(text: &str) -> Result<(u32, u32), UsageError> {
    let parsed = text
        .split_once(['x', 'X'])
        .and_then(|(w, h)| Some((w.trim().parse::<u32>().ok()?, h.trim().parse::<u32>().ok()?)));
    parsed.ok_or_else(|| {
        UsageError(format!(
            "--size {text}: expected WIDTHxHEIGHT in pixels, e.g. 1280x720"
        ))
    })
}

/// `--msaa`: 1 or 4, or (`auto_allowed`) `auto` for `None`.
///
/// # Errors
/// [`UsageError`] naming the flag and the valid values.
pub fn parse_msaa(text: &str, auto_allowed: bool) -> Result<Option<u32>, UsageError> {
    if auto_allowed && text == "auto" {
        return Ok(None);
    }
    match text.parse::<u32>() {
        Ok(count) if mecanum_mrac::render::limits::MSAA_COUNTS.contains(&count) => Ok(Some(count)),
        _ if auto_allowed => Err(UsageError(format!("--msaa {text}: must be 1, 4 or auto"))),
        _ => Err(UsageError(format!("--msaa = {text}: must be 1 or 4"))),
    }
}

/// A progress bar of `what` (frames, points) on standard error, drawn only on a terminal.
pub fn progress_bar(what: &str, width: usize) -> Option<indicatif::ProgressBar> {
    if !std::io::IsTerminal::is_terminal(&std::io::stderr()) {
        return None;
    }
    let bar = indicatif::ProgressBar::new(0);
    bar.set_style(
        indicatif::ProgressStyle::with_template(&format!(
            "{{bar:{width}}} {{pos}}/{{len}} {what}  {{per_sec}}  eta {{eta}}"
        ))
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    Some(bar)
}

/// `path` as messages show it.
pub fn display(path: &std::path::Path) -> String {
    path.display().to_string()
}
