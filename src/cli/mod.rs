//! The `scree` command line: one file per subcommand, and the placement
//! with its progress bar (`placing`) that `run` and `check` share.

pub mod analyze;
pub mod bench;
pub mod check;
mod placing;
pub mod reproduce;
pub mod run;

use clap::{Args, Parser, Subcommand};
use std::path::PathBuf;

/// scree: soft-sphere DEM for granular flow (Holmes et al. contact model:
/// spring-dashpot with RD/NRD damping, sliding, rolling and twisting friction).
#[derive(Parser, Debug)]
#[command(name = "scree", version, about, long_about = None)]
pub struct Cli {
    /// The subcommand to run.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands of `scree`.
#[derive(Subcommand, Debug)]
pub enum Command {
    /// Run a scenario and write its results (series.csv, ParaView frames, summary.json) into DIR.
    Run(RunArgs),
    /// Continue a run from its newest checkpoint (bit-identical to an uninterrupted run).
    Resume(ResumeArgs),
    /// Validate a scenario and print derived quantities (particles, contact duration, dt margin, drum speeds).
    Check(CheckArgs),
    /// Print a finished run's metrics (drum: bed position, spin, kinetic energy, torque; ledge: angles of repose).
    Analyze(AnalyzeArgs),
    /// Run the paper's model matrix for one case (drum-60, drum-100, ledge) and write a report, plots and pictures.
    Reproduce(ReproduceArgs),
    /// Time fixed benchmark cases (bench/*.toml) for 1 and N threads: particle-steps/s and more.
    Bench(BenchArgs),
}

/// `scree bench`'s options.
#[derive(Args, Debug)]
pub struct BenchArgs {
    /// Case to run (repeatable): drum, drum-mesh, long-drum, drum-feed, long-drum-feed, ledge, box-2m. Default: drum, drum-mesh, long-drum, ledge.
    #[arg(long)]
    pub case: Vec<String>,
    /// Thread counts to time, comma-separated, each 1 to 4 per core.
    #[arg(long, value_delimiter = ',', default_value = "1,2")]
    pub threads: Vec<usize>,
    /// Timed steps per case (default: the case's own).
    #[arg(long)]
    pub steps: Option<u64>,
    /// Print a JSON list of rows instead of the table.
    #[arg(long)]
    pub json: bool,
    /// Override a key of the case's scenario, e.g. `--set neighbor.skin=0.001`.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Time the scalar pair kernel instead of the packed one (same results), for comparison.
    #[arg(long)]
    pub scalar_kernel: bool,
    /// Keep the force pass on one thread whatever `--threads` says (same
    /// results; only integration runs in parallel), for comparison.
    #[arg(long)]
    pub serial_forces: bool,
    /// A fixed near skin, as a fraction of the Verlet skin (by default it
    /// starts at 0.1 and is tuned at every near-list build; 0 tests every
    /// listed pair every step; same results either way), for comparison.
    #[arg(long, value_name = "F")]
    pub near_fraction: Option<f64>,
    /// Build the neighbour lists anew whenever an inflow adds particles
    /// between builds, instead of appending them (same results), for
    /// comparison.
    #[arg(long)]
    pub rebuild_on_insert: bool,
    /// Instruction set of the force pass's sweeps and kicks: baseline,
    /// avx2, or native (the best this CPU runs: the default, unless the
    /// SCREE_ISA variable names one); same results on each, for comparison.
    #[arg(long, value_name = "SET")]
    pub isa: Option<crate::isa::Isa>,
    /// Write each case's prepared starting state as a LAMMPS data file
    /// `DIR/CASE.data` (atom_style sphere, SI) instead of timing, for a
    /// side-by-side run with bench/lammps/drum.in. Existing files are kept.
    #[arg(long, value_name = "DIR")]
    pub lammps_data: Option<PathBuf>,
}

/// Options shared by the commands that read a scenario.
#[derive(Args, Debug, Clone)]
pub struct ScenarioArgs {
    /// Scenario file (TOML); see docs/scenario.md.
    pub scenario: PathBuf,
    /// Override a scenario key, checked like the file: `--set run.duration=0.5 --set contact.damping=rd`.
    /// List elements by index or name: `--set walls.drum.rotation.rpm=100`.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
}

/// `scree run`'s options.
#[derive(Args, Debug)]
pub struct RunArgs {
    /// The scenario and its overrides.
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// Output directory; must not exist or be empty unless --force.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Replace scree's own files in a non-empty output directory (other files are kept).
    #[arg(long)]
    pub force: bool,
    /// Run even if the estimated memory exceeds what this machine has
    /// available, or the outputs the free space where they go.
    #[arg(long)]
    pub allow_large: bool,
    /// Worker threads, 1 to 4 per core (default: one per core). Results do not depend on it.
    #[arg(long, value_name = "N")]
    pub threads: Option<usize>,
    /// No progress bar or report, only errors.
    #[arg(long, short)]
    pub quiet: bool,
}

/// `scree resume`'s options.
#[derive(Args, Debug)]
pub struct ResumeArgs {
    /// Run directory written by `scree run` (holds scenario.toml and checkpoints/).
    pub dir: PathBuf,
    /// Run to this simulated time (s) instead of the scenario's run.duration.
    #[arg(long, value_name = "SECONDS")]
    pub until: Option<f64>,
    /// Resume from this checkpoint (a file name in DIR/checkpoints or a path) instead of the newest.
    #[arg(long, value_name = "CHECKPOINT")]
    pub from: Option<PathBuf>,
    /// A mesh file that has moved since the run started (repeatable): the
    /// wall's name and the file's new path, which must hold the same mesh.
    #[arg(long = "mesh", value_name = "WALL=PATH")]
    pub mesh: Vec<String>,
    /// Resume even if the rest of the run is estimated to need more memory
    /// than this machine has available, or more disk than DIR has free.
    #[arg(long)]
    pub allow_large: bool,
    /// Worker threads, 1 to 4 per core (default: one per core). Results do not depend on it.
    #[arg(long, value_name = "N")]
    pub threads: Option<usize>,
    /// No progress bar or report, only errors.
    #[arg(long, short)]
    pub quiet: bool,
}

/// `scree check`'s options.
#[derive(Args, Debug)]
pub struct CheckArgs {
    /// The scenario and its overrides.
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// Print the derived quantities as JSON.
    #[arg(long)]
    pub json: bool,
    /// Place the particles even if the estimated memory exceeds what this
    /// machine has available.
    #[arg(long)]
    pub allow_large: bool,
}

/// `scree analyze`'s options.
#[derive(Args, Debug)]
pub struct AnalyzeArgs {
    /// A run directory written by `scree run` (summary.json, series.csv, particles.pvd, frames/).
    pub dir: PathBuf,
    /// Print the metrics as one JSON object (with `case`).
    #[arg(long)]
    pub json: bool,
    /// Furnace: width of the radial bins (m; default twice the mean particle diameter of the first batch's burden).
    #[arg(long, value_name = "M")]
    pub bin_width: Option<f64>,
    /// Furnace: number of equal circumferential sectors (1 to 360; default 8).
    #[arg(long, value_name = "N")]
    pub sectors: Option<usize>,
    /// Furnace: a material counted as coke in the ore/coke ratio (repeatable; default: those whose name holds `coke`).
    #[arg(long, value_name = "MATERIAL")]
    pub coke: Vec<String>,
}

/// `scree reproduce`'s options.
#[derive(Args, Debug)]
pub struct ReproduceArgs {
    /// The case: drum-60, drum-100, ledge or furnace.
    #[arg(value_parser = ["drum-60", "drum-100", "ledge", "furnace"])]
    pub case: String,
    /// Output directory: one run directory per combination, report.md, report.json, plots/, pictures/.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Total simulated time per combination (s); default: the scenario's (Table 1).
    #[arg(long, value_name = "S")]
    pub duration: Option<f64>,
    /// Combinations run at once, each on one thread: 1 to 4 per core (default 1). Results do not depend on it.
    #[arg(long, value_name = "N")]
    pub jobs: Option<usize>,
    /// Override a scenario key for every combination (as for `scree run`).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Use this scenario file instead of the built-in scenarios/CASE.toml.
    #[arg(long, value_name = "FILE")]
    pub scenario: Option<PathBuf>,
    /// Also draw pictures at these times (s), comma separated (the nearest frames).
    #[arg(long, value_name = "T,...", value_delimiter = ',')]
    pub times: Vec<f64>,
    /// Do not run: redo the report, plots and pictures from the run directories in DIR.
    #[arg(long)]
    pub report_only: bool,
    /// Replace scree's own files in existing run directories.
    #[arg(long)]
    pub force: bool,
    /// Only errors, no progress.
    #[arg(long, short)]
    pub quiet: bool,
}

/// Runs the parsed command line; returns the process exit code. The one
/// place where a command's [`crate::error::Error`] becomes a message on stderr.
pub fn main_with(cli: Cli) -> i32 {
    let result = match cli.command {
        Command::Run(a) => run::run(&a),
        Command::Resume(a) => run::resume(&a),
        Command::Check(a) => check::check(&a),
        Command::Analyze(a) => analyze::analyze(&a),
        Command::Reproduce(a) => reproduce::reproduce(&a),
        Command::Bench(a) => bench::bench(&a),
    };
    match result {
        Ok(()) => 0,
        Err(e) => {
            eprintln!("{}", printed(&e));
            e.exit_code()
        }
    }
}

/// What the command line prints for `e`: its [`Error::report`], and how to
/// go on where a command does that (a stopped run: `scree resume DIR`).
///
/// [`Error::report`]: crate::error::Error::report
pub fn printed(e: &crate::error::Error) -> String {
    let mut text = e.report();
    if let crate::error::Error::Interrupted { dir, .. } = e {
        text.push_str(&format!("; continue with: scree resume {}", dir.display()));
    }
    text
}
