//! Command-line layer: clap commands, file IO, progress bars, plots and exit codes.
//!
//! Every command returns a [`CmdResult`]. Any error converted with `?` counts as **bad input**
//! (exit code 2); a failure of the computation itself (a diverged simulation) is marked with
//! [`Failure::runtime`] (exit code 1).

mod compare;
mod hydro;
mod inspect;
pub mod io;
mod live;
mod model;
mod nsga2;
mod optimize;
mod rao;
mod run;
mod section;
mod signals;
mod stability;
mod tune;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// Ride-control design for fast catamarans: hydrodynamics, simulation, MCAP logs, NSGA-II.
#[derive(Debug, Parser)]
#[command(name = "ridecontrol", version, about, long_about = None)]
pub struct Cli {
    /// Print every warning of the hydrodynamic database (by frequency and station) instead of
    /// one line per kind (hydro, rao, run, model, stability, tune, optimize, compare).
    #[arg(long, short, global = true)]
    verbose: bool,
    #[command(subcommand)]
    command: Command,
}

/// `--verbose` of this invocation (set once in [`main`]).
static VERBOSE: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// Print the warnings of a hydrodynamic database to stderr: one line per kind with its count
/// and what it means for the result, or every warning with `--verbose`.
pub fn print_database_warnings(db: &ridecontrol::hydro::HydroDatabase) {
    print_database_warnings_in_sea(db, None);
}

/// Print the provider that built a database to stderr, one line:
/// `hydro: <method> (<reason>)` (the reason of an `"auto"` choice, or "given" for a method
/// set explicitly); nothing for a database file written before the method was recorded.
pub fn print_hydro_method(db: &ridecontrol::hydro::HydroDatabase) {
    if let Some(m) = &db.method {
        eprintln!(
            "hydro: {m} ({})",
            db.method_reason.as_deref().unwrap_or("given")
        );
    }
}

/// [`print_database_warnings`] for a run in the sea `field`: each kind about encounter
/// frequencies also says which share of the sea's wave variance lies at the wave frequencies
/// concerned.
pub fn print_database_warnings_in_sea(
    db: &ridecontrol::hydro::HydroDatabase,
    field: Option<&ridecontrol::waves::WaveField>,
) {
    print_hydro_method(db);
    let verbose = VERBOSE.load(std::sync::atomic::Ordering::Relaxed);
    let summarised = !verbose && !db.warning_summary.is_empty();
    for (i, line) in db.warning_lines(verbose).into_iter().enumerate() {
        let share = match (summarised, field) {
            (true, Some(f)) => db.warning_summary[i]
                .wave_omega_rad_s
                .map(|[lo, hi]| {
                    let var =
                        |c: &&ridecontrol::waves::WaveComponent| 0.5 * c.amplitude * c.amplitude;
                    let total: f64 = f.components.iter().map(|c| var(&c)).sum();
                    let inside: f64 = f
                        .components
                        .iter()
                        .filter(|c| c.omega >= lo * (1.0 - 1e-9) && c.omega <= hi * (1.0 + 1e-9))
                        .map(|c| var(&c))
                        .sum();
                    if total > 0.0 {
                        format!(
                            " [this run's waves there: {:.2}% of the sea's variance]",
                            100.0 * inside / total
                        )
                    } else {
                        String::new()
                    }
                })
                .unwrap_or_default(),
            _ => String::new(),
        };
        eprintln!("warning: {line}{share}");
    }
}

/// The commands.
#[derive(Debug, Subcommand)]
enum Command {
    /// Run the closed loop (hull, waves, actuators, controller) in a scenario's sea; log to MCAP.
    Run(run::RunArgs),
    /// Export the linear plant of a scenario (continuous and discrete A, B, C, D).
    Model(model::ModelArgs),
    /// Build the frequency-domain hydrodynamic database of a scenario (strip or 2.5-D theory).
    Hydro(hydro::HydroArgs),
    /// Heave and pitch RAOs of the naked hull.
    Rao(rao::RaoArgs),
    /// Heave coefficients and beam-sea excitation of one 2-D section (Frank close-fit).
    Section(section::SectionArgs),
    /// Closed-loop heave-pitch stability of a T-foil/trim-tab layout (Routh-Hurwitz, periods, damping; sweeps).
    Stability(stability::StabilityArgs),
    /// Tune the feedback gains of a fixed design (Nelder-Mead).
    Tune(tune::TuneArgs),
    /// NSGA-II design optimisation of the T-foil and trim tabs (Pareto set, plots, recommended design).
    Optimize(optimize::OptimizeArgs),
    /// Naked hull vs baseline RCS vs given designs, with reductions in percent (Table 2/3 layout).
    Compare(compare::CompareArgs),
    /// Summarise an MCAP log: channels, counts, time span, metadata, field statistics.
    Inspect(inspect::InspectArgs),
    /// Run NSGA-II on a benchmark problem and write the final front.
    Nsga2(nsga2::Nsga2Args),
}

/// Why a command failed, which decides the exit code.
#[derive(Debug)]
pub enum Failure {
    /// Bad input: unreadable or invalid files, out-of-range values (exit code 2).
    Input(anyhow::Error),
    /// The computation failed on valid input, e.g. a diverged run (exit code 1).
    Runtime(anyhow::Error),
    /// Stopped by SIGINT or SIGTERM after completing what was under way (exit code 130 or
    /// 143); the message says where it stopped and what was kept.
    Interrupted(signals::StopSignal, String),
}

impl Failure {
    /// Mark an error as a runtime failure (exit code 1).
    #[allow(dead_code)]
    pub fn runtime(e: impl Into<anyhow::Error>) -> Self {
        Failure::Runtime(e.into())
    }
}

impl<E: Into<anyhow::Error>> From<E> for Failure {
    fn from(e: E) -> Self {
        Failure::Input(e.into())
    }
}

/// Result of one command.
pub type CmdResult = Result<(), Failure>;

/// Parse the command line, run the command, map the outcome to an exit code.
pub fn main() -> ExitCode {
    let cli = Cli::parse();
    VERBOSE.store(cli.verbose, std::sync::atomic::Ordering::Relaxed);
    match &cli.command {
        Command::Run(_) => signals::install("the current step"),
        Command::Tune(_) => signals::install("the current step"),
        Command::Optimize(_) => signals::install("the current generation"),
        _ => {}
    }
    let result: CmdResult = match cli.command {
        Command::Inspect(args) => inspect::run(&args),
        Command::Hydro(a) => hydro::run(a),
        Command::Rao(a) => rao::run(a),
        Command::Section(a) => section::run(a),
        Command::Stability(args) => stability::run(args),
        Command::Nsga2(args) => nsga2::run(args),
        Command::Optimize(a) => optimize::run(a),
        Command::Tune(a) => tune::run(a),
        Command::Compare(a) => compare::run(a),
        Command::Run(a) => run::run(a),
        Command::Model(a) => model::run(a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure::Input(e)) => {
            eprintln!("error: {e:#}");
            ExitCode::from(2)
        }
        Err(Failure::Runtime(e)) => {
            eprintln!("error: {e:#}");
            ExitCode::from(1)
        }
        Err(Failure::Interrupted(sig, message)) => {
            eprintln!("interrupted ({}): {message}", sig.name());
            ExitCode::from(sig.exit_code())
        }
    }
}
