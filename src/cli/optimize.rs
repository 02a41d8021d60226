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
use ridecontrol::design::setup::{DesignOptions, DesignSetup, SetupError};
use ridecontrol::design::MotionEvaluator;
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
    let setup = DesignSetup::new(loaded).map_err(setup_failure)?;
    super::print_hydro_method(&setup.db);
    Ok(setup)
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
    super::print_database_warnings(&db);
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

/// The design problem of `opts` with the `--evaluator` choice (`time-domain`,
/// `frequency-domain`; default: time-domain when the design sea is irregular and the scenario
/// has its run sections): [`DesignSetup::design_problem`].
pub(super) fn problem_for(
    setup: &Setup,
    opts: &DesignOptions,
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
        .design_problem(&DesignOptions {
            evaluator: choice,
            ..opts.clone()
        })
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
        live: Default::default(),
        full_scale: false,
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
    /// Optimise the four rate gains together with the layout (default: `design.co_design`).
    #[arg(long, conflicts_with = "fixed_gains")]
    pub co_design: bool,
    /// Fly every design with the scenario's `design.controller` gains (no co-design).
    #[arg(long)]
    pub fixed_gains: bool,
    /// Report the objectives of the full-size vessel (Froude scaling by the hull's
    /// `froude_scale`; default `design.full_scale`).
    #[arg(long)]
    pub full_scale: bool,
    /// Objectives as a comma-separated list (overrides `design.objectives`), e.g.
    /// `heave,pitch` for the paper's objectives without the appendage drag.
    #[arg(long, value_name = "NAMES")]
    pub objectives: Option<String>,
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
    let mut setup = load(&args.scenario)?;
    if args.full_scale {
        setup.full_scale = true;
        setup.froude_scale().map_err(setup_failure)?;
    }
    let mut bounds = setup.bounds().map_err(setup_failure)?;
    if let Some(s) = &args.lt_m {
        bounds.l_t_m = pair("--lt-m", s)?;
    }
    if let Some(s) = &args.at_m2 {
        bounds.at_m2 = pair("--at-m2", s)?;
    }
    if let Some(s) = &args.af_m2 {
        bounds.af_m2 = pair("--af-m2", s)?;
    }
    let co_design = if args.co_design {
        true
    } else if args.fixed_gains {
        false
    } else {
        setup.section.co_design
    };
    let objectives = args.objectives.as_ref().map(|s| {
        s.split(',')
            .map(|t| t.trim().to_string())
            .filter(|t| !t.is_empty())
            .collect::<Vec<_>>()
    });
    let problem = problem_for(
        &setup,
        &DesignOptions {
            bounds: Some(bounds),
            co_design: Some(co_design),
            evaluator: None,
            objectives,
        },
        args.evaluator.as_deref(),
    )?;
    let ckpt = args.out_dir.join("checkpoint.json");
    super::signals::clean_stale(&args.out_dir);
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
        if super::signals::requested().is_some() {
            // The checkpoint of this generation is written: stop, resume continues.
            return ObserverAction::Stop;
        }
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
        if let Some(sig) = super::signals::requested() {
            return Err(Failure::Interrupted(
                sig,
                format!(
                    "optimize stopped after generation {} of {}; checkpoint `{}`; continue with \
                     --resume",
                    result.generations,
                    config.generations,
                    ckpt.display()
                ),
            ));
        }
        println!(
            "stopped after generation {} of {}; continue with --resume",
            result.generations, config.generations
        );
        return Ok(());
    }

    let outputs = || {
        study_outputs(
            setup.name(),
            problem.evaluator().choice().name(),
            setup.scale_name(),
            &problem,
            &config,
            &result,
        )
    };
    let out = match args.threads {
        Some(n) => rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .map_err(Failure::runtime)?
            .install(outputs),
        None => outputs(),
    }
    .map_err(|e| Failure::runtime(anyhow!(e)))?;
    let (idx, pick) = (&out.pareto_indices, out.recommended);
    let vars = &out.pareto.variables;
    let objs = &out.pareto.objectives;
    let cons = &out.pareto.constraints;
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
    if let Some(svg) = &out.parallel {
        write_atomic(&d.join("parallel.svg"), svg.as_bytes()).map_err(Failure::runtime)?;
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
    let b = binding_counts(&result.archive, idx, cons.len());
    println!(
        "  angle constraints (commanded beyond the limits > {:.2} % of the time): {} of {} designs of the search rejected by them (T-foil {}, tab {}); {} designs saturate within the tolerance; on the Pareto set {} of {} saturate (T-foil {}, tab {}), {} at the tolerance (g > -0.2)",
        100.0 * problem.evaluator().limits().saturation_tolerance,
        b.rejected, result.archive.len(), b.rejected_tfoil, b.rejected_tab, b.saturating_feasible,
        b.front_saturating, idx.len(), b.front_tfoil, b.front_tab, b.front_binding
    );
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
            "  recommended: l_T {:.4} m, A_T {:.4} m2, A_F {:.4} m2, gains {:?}; {} = {:?}; wrote {}",
            design.l_t_m,
            design.at_m2,
            design.af_m2,
            design.gains.tunable(),
            objs.join(", "),
            rec.f,
            d.join("recommended.json").display()
        );
        let table = summary_table(&setup, &problem, &design)?;
        write_atomic(&d.join("summary.csv"), table.csv.as_bytes()).map_err(Failure::runtime)?;
        println!("{}", table.text);
    } else {
        println!("  no feasible design found");
    }
    Ok(())
}

#[derive(Debug, Default)]
struct Binding {
    rejected: usize,
    rejected_tfoil: usize,
    rejected_tab: usize,
    saturating_feasible: usize,
    front_saturating: usize,
    front_tfoil: usize,
    front_tab: usize,
    front_binding: usize,
}

/// Counts of designs whose angle (saturation) constraints bind: the last two constraints.
fn binding_counts(
    archive: &[ridecontrol::optim::Record],
    front: &[usize],
    n_cons: usize,
) -> Binding {
    let mut b = Binding::default();
    if n_cons < 2 {
        return b;
    }
    let (t, f) = (n_cons - 2, n_cons - 1);
    for r in archive {
        if r.g.len() != n_cons {
            continue;
        }
        let (gt, gf) = (r.g[t], r.g[f]);
        if gt > 0.0 || gf > 0.0 {
            b.rejected += 1;
            b.rejected_tfoil += usize::from(gt > 0.0);
            b.rejected_tab += usize::from(gf > 0.0);
        } else if r.cv <= 0.0 && (gt > -1.0 || gf > -1.0) {
            b.saturating_feasible += 1;
        }
    }
    for &i in front {
        let r = &archive[i];
        if r.g.len() != n_cons {
            continue;
        }
        let (gt, gf) = (r.g[t], r.g[f]);
        b.front_saturating += usize::from(gt > -1.0 || gf > -1.0);
        b.front_tfoil += usize::from(gt > -1.0);
        b.front_tab += usize::from(gf > -1.0);
        b.front_binding += usize::from(gt > -0.2 || gf > -0.2);
    }
    b
}

pub(super) struct SummaryTable {
    pub text: String,
    pub csv: String,
}

/// Per condition: the naked hull, the baseline (the Fig. 10 reference layout l_T 1 m,
/// A_T = A_F = 0.02 m² with the scenario's `design.controller` gains) and `design`: heave
/// and pitch RMS, appendage drag, saturation time; reductions against the naked hull.
pub(super) fn summary_table(
    setup: &Setup,
    problem: &RideControlProblem<AnyEvaluator>,
    design: &Design,
) -> Result<SummaryTable, Failure> {
    let names = setup.condition_names();
    let cases = [
        ("naked hull", Design::naked()),
        (
            "baseline (l_T 1 m, A_T = A_F = 0.02 m2, scenario gains)",
            super::tune::reference_design(setup.section.controller),
        ),
        ("recommended", *design),
    ];
    let mut evals = Vec::new();
    let mut failed = Vec::new();
    for (name, d) in &cases {
        match problem.evaluate_conditions(d) {
            Ok(e) => evals.push(e),
            Err(e) => failed.push(format!("  {name}: evaluation failed ({e})\n")),
        }
    }
    if evals.len() < cases.len() {
        return Ok(SummaryTable {
            text: failed.concat(),
            csv: String::new(),
        });
    }
    let irregular = problem.evaluator().is_irregular();
    let (h, p) = if irregular {
        ("heave RMS m", "pitch RMS deg")
    } else {
        ("heave RAO", "pitch RAO")
    };
    let mut text = format!(
        "  summary per condition ({}): {:<58} {:>12} {:>7} {:>12} {:>7} {:>10} {:>9} {:>9}\n",
        setup.scale_name(),
        "case",
        h,
        "red. %",
        p,
        "red. %",
        "drag N",
        "T-foil %",
        "tab %"
    );
    let mut csv = String::from("condition,weight,case,heave,heave_reduction_percent,pitch,pitch_reduction_percent,appendage_drag_n,tfoil_saturation_percent,tab_saturation_percent\n");
    for (c, name) in names.iter().enumerate() {
        text.push_str(&format!(
            "  condition {name} (weight {}):\n",
            evals[0][c].weight
        ));
        let naked = &evals[0][c].response;
        for ((case, _), e) in cases.iter().zip(&evals) {
            let r = &e[c].response;
            let red = |v: f64, n: f64| if n > 0.0 { 100.0 * (1.0 - v / n) } else { 0.0 };
            text.push_str(&format!(
                "    {:<92} {:>12.5} {:>7.1} {:>12.5} {:>7.1} {:>10.3} {:>9.3} {:>9.3}\n",
                case,
                r.heave,
                red(r.heave, naked.heave),
                r.pitch,
                red(r.pitch, naked.pitch),
                r.appendage_drag_n,
                100.0 * r.tfoil_saturation_fraction,
                100.0 * r.tab_saturation_fraction
            ));
            csv.push_str(&format!(
                "{name},{},{case},{:e},{:e},{:e},{:e},{:e},{:e},{:e}\n",
                e[c].weight,
                r.heave,
                red(r.heave, naked.heave),
                r.pitch,
                red(r.pitch, naked.pitch),
                r.appendage_drag_n,
                100.0 * r.tfoil_saturation_fraction,
                100.0 * r.tab_saturation_fraction
            ));
        }
    }
    Ok(SummaryTable { text, csv })
}
