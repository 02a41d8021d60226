//! `ridecontrol optimize SCENARIO.json`: NSGA-II over the T-foil position and area and the
//! trim-tab area (optionally the controller gains, `--co-design`) in the scenario's `design`
//! sea, with a progress bar and a checkpoint after every generation (`--resume` continues).
//!
//! Writes into `--out-dir`: `pareto.json`, `pareto.csv` (feasible non-dominated evaluations of
//! the whole archive: variables, objectives, constraint values), `archive.csv` (every
//! evaluation; the driver's `checkpoint.json.archive.jsonl` holds it too), `pareto.svg`
//! (objective space), `design_space.svg`, and `recommended.json`: the input scenario with
//! the design set everywhere (`design.selected`, the `actuators` and the controller gains, so
//! `ridecontrol run recommended.json` runs it; `recommended.mcap` is that run's log when the
//! scenario has the run sections) to the Pareto point closest to the utopia point in objectives
//! normalised over the front (the paper's "highest fitness" is not defined for a Pareto
//! ranking, so we take the balanced compromise). Bad input exits with 2 before anything is
//! written.

use super::io::{write_atomic, write_json};
use super::{CmdResult, Failure};
use anyhow::{anyhow, Context};
use indicatif::{ProgressBar, ProgressStyle};
use ridecontrol::design::report::study_outputs;
use ridecontrol::design::setup::{DesignSetup, SetupError};
use ridecontrol::design::{
    AnyEvaluator, Design, DesignBounds, EvaluatorChoice, FrequencyDomainEvaluator,
    RideControlProblem,
};
use ridecontrol::hydro::HydroDatabase;
use ridecontrol::optim::{GenerationReport, Nsga2, Nsga2Config, ObserverAction};
use ridecontrol::scenario::ScenarioFile;
use std::path::{Path, PathBuf};

/// A scenario with its `design` section and database.
pub(super) type Setup = DesignSetup;

/// A set-up error as the command's failure: bad input (exit 2) or a failed computation (1).
pub(super) fn setup_failure(e: SetupError) -> Failure {
    if e.is_input() {
        Failure::Input(e.into())
    } else {
        Failure::Runtime(e.into())
    }
}

/// Read a scenario with a `design` section (the whole file is validated, as `ridecontrol
/// run` would: one scenario format); build (or read) its database.
pub(super) fn load(path: &Path) -> Result<Setup, Failure> {
    let loaded = super::hydro::load(path)?;
    DesignSetup::new(loaded).map_err(setup_failure)
}

/// Read and validate a scenario file (every section, the `design` section included) and get
/// its hydrodynamic database: `design.database_file` (relative to the scenario) when given,
/// else built from the hull. Returns the raw JSON too (for writing derived scenarios).
pub(super) fn load_scenario_and_database(
    path: &Path,
) -> anyhow::Result<(serde_json::Value, ScenarioFile, HydroDatabase)> {
    let loaded = super::hydro::load(path)?;
    loaded.validate_sections()?;
    let db = loaded.database()?;
    Ok((loaded.value, loaded.file, db))
}

/// The design problem of a setup with the frequency-domain evaluator (warns when the
/// database's band misses part of the design sea's variance).
pub(super) fn problem(
    setup: &Setup,
    bounds: DesignBounds,
    co_design: bool,
) -> Result<RideControlProblem<FrequencyDomainEvaluator>, Failure> {
    let p = setup
        .frequency_domain_problem(bounds, co_design)
        .map_err(setup_failure)?;
    let covered = p.evaluator().variance_covered;
    if covered < 0.95 {
        eprintln!(
            "warning: the database's frequency band holds only {:.1}% of the spectrum's variance",
            100.0 * covered
        );
    }
    Ok(p)
}

/// The design problem with the `--evaluator` choice (`time-domain`, `frequency-domain`; default:
/// time-domain when the design sea is irregular and the scenario has its run sections).
pub(super) fn problem_for(
    setup: &Setup,
    bounds: DesignBounds,
    co_design: bool,
    choice: Option<&str>,
) -> Result<RideControlProblem<AnyEvaluator>, Failure> {
    let choice = match choice {
        None => None,
        Some("time-domain") => Some(EvaluatorChoice::TimeDomain),
        Some("frequency-domain") => Some(EvaluatorChoice::FrequencyDomain),
        Some(other) => {
            return Err(Failure::Input(anyhow!(
                "`--evaluator` = {other}: expected time-domain or frequency-domain"
            )))
        }
    };
    setup
        .problem(bounds, co_design, choice)
        .map_err(setup_failure)
}

/// The scenario JSON with design `d` everywhere ([`DesignSetup::scenario_with`]).
pub(super) fn scenario_with(
    setup: &Setup,
    d: &Design,
    note: &str,
) -> Result<serde_json::Value, Failure> {
    setup.scenario_with(d, note).map_err(setup_failure)
}

/// The scenario of [`scenario_with`] when it can be run, else `None`.
pub(super) fn run_scenario(
    setup: &Setup,
    d: &Design,
) -> Result<Option<serde_json::Value>, Failure> {
    setup.run_scenario(d).map_err(setup_failure)
}

/// Write the scenario of design `d` ([`scenario_with`], with `note`) to `scenario_path` and,
/// when it has the run sections, run it with an MCAP log at `mcap`; returns whether it ran.
pub(super) fn log_run(
    setup: &Setup,
    d: &Design,
    note: &str,
    scenario_path: &Path,
    mcap: &Path,
) -> Result<bool, Failure> {
    let v = scenario_with(setup, d, note)?;
    write_json(scenario_path, &v).map_err(Failure::runtime)?;
    if run_scenario(setup, d)?.is_none() {
        return Ok(false);
    }
    super::run::run(super::run::RunArgs {
        scenario: scenario_path.to_path_buf(),
        duration_s: None,
        seed: None,
        no_log: false,
        out: Some(mcap.to_path_buf()),
        force: true,
        log_every: None,
        json: false,
    })?;
    Ok(true)
}

/// Arguments of `ridecontrol optimize`.
#[derive(Debug, clap::Args)]
pub struct OptimizeArgs {
    /// Scenario file with a `design` section.
    pub scenario: PathBuf,
    /// Population size (even, ≥ 4).
    #[arg(long, default_value_t = 50)]
    pub pop: usize,
    /// Generations including the initial one [default: 500, or the checkpoint's on --resume].
    #[arg(long)]
    pub generations: Option<usize>,
    /// Seed.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Worker threads (results do not depend on it).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Output directory.
    #[arg(long, default_value = "optimize_out")]
    pub out_dir: PathBuf,
    /// Continue the run checkpointed in --out-dir.
    #[arg(long)]
    pub resume: bool,
    /// The paper's binary coding and penalty fitness.
    #[arg(long)]
    pub binary: bool,
    /// Optimise the four rate gains together with the layout.
    #[arg(long)]
    pub co_design: bool,
    /// Design evaluator [default: time-domain for an irregular design sea when the scenario
    /// has run sections, else frequency-domain].
    #[arg(long, value_parser = ["time-domain", "frequency-domain"])]
    pub evaluator: Option<String>,
    /// Bounds of l_T [m] as LO,HI (overrides the scenario).
    #[arg(long, value_name = "LO,HI", allow_hyphen_values = true)]
    pub lt_m: Option<String>,
    /// Bounds of A_T [m²] as LO,HI.
    #[arg(long, value_name = "LO,HI", allow_hyphen_values = true)]
    pub at_m2: Option<String>,
    /// Bounds of A_F [m²] as LO,HI.
    #[arg(long, value_name = "LO,HI", allow_hyphen_values = true)]
    pub af_m2: Option<String>,
    /// Stop after this many generations of this invocation (the checkpoint stays; for tests
    /// of --resume).
    #[arg(long, hide = true)]
    pub stop_after: Option<usize>,
}

fn pair(flag: &str, s: &str) -> anyhow::Result<(f64, f64)> {
    let v: Vec<f64> = s
        .split(',')
        .map(|t| t.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|_| anyhow!("`{flag}` = \"{s}\": expected LO,HI (two numbers)"))?;
    match v[..] {
        [a, b] => Ok((a, b)),
        _ => Err(anyhow!("`{flag}` = \"{s}\": expected LO,HI (two numbers)")),
    }
}

/// Run the command.
pub fn run(args: OptimizeArgs) -> CmdResult {
    if args.threads == Some(0) {
        return Err(anyhow!("`--threads` = 0: expected ≥ 1").into());
    }
    let setup = load(&args.scenario)?;
    let mut bounds = setup.section.bounds;
    if let Some(s) = &args.lt_m {
        bounds.l_t_m = pair("--lt-m", s)?;
    }
    if let Some(s) = &args.at_m2 {
        bounds.at_m2 = pair("--at-m2", s)?;
    }
    if let Some(s) = &args.af_m2 {
        bounds.af_m2 = pair("--af-m2", s)?;
    }
    let problem = problem_for(&setup, bounds, args.co_design, args.evaluator.as_deref())?;
    let ckpt = args.out_dir.join("checkpoint.json");
    let driver = if args.resume {
        if !ckpt.exists() {
            return Err(anyhow!("--resume: no checkpoint `{}`", ckpt.display()).into());
        }
        let d = Nsga2::resume(&problem, &ckpt).with_context(|| {
            format!(
                "--resume from `{}` (another scenario or settings?)",
                args.out_dir.display()
            )
        })?;
        match args.generations {
            Some(g) => d.with_generations(g)?,
            None => d,
        }
    } else {
        if ckpt.exists() {
            return Err(anyhow!(
                "`{}` already holds a run (checkpoint.json): use --resume or another --out-dir",
                args.out_dir.display()
            )
            .into());
        }
        let g = args.generations.unwrap_or(500);
        let config = if args.binary {
            Nsga2Config::paper_variant(args.pop, g, args.seed)
        } else {
            Nsga2Config::new(args.pop, g, args.seed)
        };
        let d = Nsga2::new(&problem, config)?;
        std::fs::create_dir_all(&args.out_dir)
            .with_context(|| format!("cannot create `{}`", args.out_dir.display()))?;
        d.with_checkpoint(&ckpt)
    };
    let config = driver.config().clone();
    let bar = ProgressBar::new(config.generations as u64);
    bar.set_style(
        ProgressStyle::with_template(
            "{bar:30} gen {pos}/{len} {msg} [{elapsed_precise}, ETA {eta}]",
        )
        .map_err(Failure::runtime)?,
    );
    bar.set_position(driver.generations_done() as u64);
    let start_gen = driver.generations_done();
    let start = std::time::Instant::now();
    let stop_after = args.stop_after;
    let mut observer = |r: &GenerationReport<'_>| {
        bar.set_position(r.generation as u64);
        bar.set_message(format!(
            "evals {} feasible {}/{} front {}",
            r.evaluations,
            r.feasible,
            r.population.len(),
            r.front.len()
        ));
        match stop_after {
            Some(n) if r.generation - start_gen >= n => ObserverAction::Stop,
            _ => ObserverAction::Continue,
        }
    };
    let result = match args.threads {
        Some(n) => rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .map_err(Failure::runtime)?
            .install(|| driver.run(&mut observer)),
        None => driver.run(&mut observer),
    }
    .map_err(Failure::runtime)?;
    bar.finish_and_clear();
    let wall = start.elapsed().as_secs_f64();
    if result.generations < config.generations {
        println!(
            "stopped after generation {} of {}; continue with --resume",
            result.generations, config.generations
        );
        return Ok(());
    }

    let out = study_outputs(
        setup.name(),
        problem.evaluator().choice().name(),
        &problem,
        &config,
        &result,
    )
    .map_err(|e| Failure::runtime(anyhow!(e)))?;
    let (idx, pick) = (&out.pareto_indices, out.recommended);
    let vars = &out.pareto.variables;
    let objs = &out.pareto.objectives;
    let d = &args.out_dir;
    write_json(&d.join("pareto.json"), &out.pareto).map_err(Failure::runtime)?;
    write_atomic(&d.join("pareto.csv"), out.pareto_csv.as_bytes()).map_err(Failure::runtime)?;
    write_atomic(&d.join("archive.csv"), out.archive_csv.as_bytes()).map_err(Failure::runtime)?;
    if let Some((objective_space, design_space)) = &out.figures {
        write_atomic(&d.join("pareto.svg"), objective_space.as_bytes())
            .map_err(Failure::runtime)?;
        write_atomic(&d.join("design_space.svg"), design_space.as_bytes())
            .map_err(Failure::runtime)?;
    }
    println!(
        "optimize {}: {} generations x {} = {} evaluations ({} cached), Pareto set {} points, {:.2} s ({:.0} designs/s)",
        setup.name(), result.generations, config.pop_size, result.evaluations, result.cache_hits, idx.len(), wall,
        (result.evaluations as f64) / wall.max(1e-9)
    );
    let ranges: Vec<String> = vars
        .iter()
        .enumerate()
        .map(|(k, n)| {
            let v = idx.iter().map(|&i| result.archive[i].x[k]);
            format!(
                "{n} {:.4}..{:.4}",
                v.clone().fold(f64::INFINITY, f64::min),
                v.fold(f64::NEG_INFINITY, f64::max)
            )
        })
        .collect();
    println!("  Pareto ranges: {}", ranges.join(", "));
    if let Some(k) = pick {
        let rec = &result.archive[idx[k]];
        let design = problem.design(&rec.x);
        if log_run(
            &setup,
            &design,
            "Recommended design of `ridecontrol optimize` (closest to the utopia point).",
            &d.join("recommended.json"),
            &d.join("recommended.mcap"),
        )? {
            println!("  time-domain run of the recommended design (`ridecontrol run recommended.json`): recommended.mcap");
        } else {
            println!("  (no sea/actuators/controller/simulation sections in the scenario: no time-domain run logged)");
        }
        println!(
            "  recommended: l_T {:.4} m, A_T {:.4} m2, A_F {:.4} m2; {} = {:?}; wrote {}",
            design.l_t_m,
            design.at_m2,
            design.af_m2,
            objs.join(", "),
            rec.f,
            d.join("recommended.json").display()
        );
    } else {
        println!("  no feasible design found");
    }
    Ok(())
}
