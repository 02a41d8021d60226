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

use super::io::{read_json, write_atomic, write_json};
use super::{CmdResult, Failure};
use anyhow::{anyhow, Context};
use indicatif::{ProgressBar, ProgressStyle};
use ridecontrol::actuators::ActuatorsConfig;
use ridecontrol::control::ControllerConfig;
use ridecontrol::design::report::{closest_to_utopia, design_space_svg, pareto_set, pareto_svg};
use ridecontrol::design::time_domain::design_sections;
use ridecontrol::design::{
    AnyEvaluator, Design, DesignBounds, DesignSection, FrequencyDomainEvaluator,
    RideControlProblem, SeaSpec, TimeDomainEvaluator,
};
use ridecontrol::hull::HullFile;
use ridecontrol::hydro::HydroDatabase;
use ridecontrol::optim::{GenerationReport, Nsga2, Nsga2Config, ObserverAction, Problem, Record};
use ridecontrol::scenario::{Scenario, ScenarioError, ScenarioFile};
use serde::Serialize;
use std::path::{Path, PathBuf};

/// A scenario with its `design` section and database.
pub(super) struct Setup {
    pub value: serde_json::Value,
    pub name: String,
    pub section: DesignSection,
    pub db: HydroDatabase,
    pub dir: PathBuf,
}

/// Read a scenario with a `design` section (the whole file is validated, as `ridecontrol
/// run` would: one scenario format); build (or read) its database.
pub(super) fn load(path: &Path) -> anyhow::Result<Setup> {
    let (value, file, db) = load_scenario_and_database(path)?;
    let section = file.design.clone().ok_or_else(|| {
        anyhow!(
            "`{}`: missing the `design` section (sea, objectives, bounds)",
            path.display()
        )
    })?;
    let dir = path.parent().unwrap_or(Path::new("."));
    let dir = std::fs::canonicalize(dir).unwrap_or_else(|_| dir.to_path_buf());
    Ok(Setup {
        value,
        name: file.name.clone(),
        section,
        db,
        dir,
    })
}

/// Read and validate a scenario file (every section, the `design` section included) and get
/// its hydrodynamic database: `design.database_file` (relative to the scenario) when given,
/// else built from the hull by strip theory. Returns the raw JSON too (for writing derived
/// scenarios).
pub(super) fn load_scenario_and_database(
    path: &Path,
) -> anyhow::Result<(serde_json::Value, ScenarioFile, HydroDatabase)> {
    let text = super::io::read_text(path)?;
    let value: serde_json::Value = serde_json::from_str(&text)
        .with_context(|| format!("`{}` is not valid JSON", path.display()))?;
    if !value.is_object() {
        return Err(anyhow!("`{}`: expected a JSON object", path.display()));
    }
    let file: ScenarioFile = serde_json::from_value(value.clone())
        .with_context(|| format!("invalid scenario `{}`", path.display()))?;
    let dir = path.parent().unwrap_or(Path::new("."));
    let hull: Option<HullFile> = match file.hull_file() {
        Some(rel) => Some(
            read_json(&dir.join(rel)).with_context(|| format!("`vessel.hull_file` = \"{rel}\""))?,
        ),
        None => None,
    };
    let scenario = Scenario::new(&file, hull.as_ref()).map_err(|e| match e {
        ScenarioError::Scenario(e) => anyhow!("invalid `{}`: {e}", path.display()),
        ScenarioError::HullFile(e) => anyhow!("invalid hull file: {e}"),
    })?;
    if file.sea.is_some() || file.simulation.is_some() || file.actuators.is_some() {
        // The run sections must be valid too (the file is also a `run` scenario).
        if file.sea.is_some() && file.simulation.is_some() {
            ridecontrol::scenario::run::RunSettings::new(&file, &scenario)
                .map_err(|e| anyhow!("invalid `{}`: {e}", path.display()))?;
        } else if let Some(a) = &file.actuators {
            ridecontrol::actuators::ActuatorSet::from_config(a)
                .map_err(|e| anyhow!("invalid `{}`: {}", path.display(), e.within("actuators")))?;
        }
    }
    let db = match file.design.as_ref().and_then(|d| d.database_file.as_ref()) {
        Some(rel) => {
            read_json::<HydroDatabase>(&dir.join(rel)).context("`design.database_file`")?
        }
        None => super::hydro::compute(&scenario).map_err(|e| match e {
            Failure::Input(e) | Failure::Runtime(e) => e,
        })?,
    };
    super::print_database_warnings(&db);
    Ok((value, file, db))
}

/// The design problem of a setup.
pub(super) fn problem(
    setup: &Setup,
    bounds: DesignBounds,
    co_design: bool,
) -> anyhow::Result<RideControlProblem<FrequencyDomainEvaluator>> {
    let s = &setup.section;
    let ev = FrequencyDomainEvaluator::new(setup.db.clone(), s.sea.clone(), s.limits, s.tab_x_m)?
        .with_exposure_s(s.exposure_s.unwrap_or(7200.0))?;
    if ev.variance_covered < 0.95 {
        eprintln!(
            "warning: the database's frequency band holds only {:.1}% of the spectrum's variance",
            100.0 * ev.variance_covered
        );
    }
    Ok(
        RideControlProblem::new(ev, s.objectives()?, bounds, s.controller, co_design)?
            .with_drag_model(s.drag.unwrap_or_default()),
    )
}

/// The design problem with the `--evaluator` choice (`time-domain`, `frequency-domain`; default:
/// time-domain when the design sea is irregular and the scenario has its run sections).
pub(super) fn problem_for(
    setup: &Setup,
    bounds: DesignBounds,
    co_design: bool,
    choice: Option<&str>,
) -> anyhow::Result<RideControlProblem<AnyEvaluator>> {
    let s = &setup.section;
    let runnable = ["sea", "actuators", "controller", "simulation"]
        .iter()
        .all(|k| setup.value.get(k).is_some());
    let td = match choice {
        Some("time-domain") if !runnable => {
            return Err(anyhow!(
                "`--evaluator time-domain` needs the scenario's sea, actuators, controller and simulation sections"
            ))
        }
        Some(c) => c == "time-domain",
        None => runnable && matches!(s.sea, SeaSpec::Irregular { .. }),
    };
    let ev = if td {
        let mut v = setup.value.clone();
        if let Some(o) = v.as_object_mut() {
            o.remove("design");
        }
        let file: ScenarioFile = serde_json::from_value(v).context("scenario run sections")?;
        let hull: Option<HullFile> = match file.hull_file() {
            Some(rel) => Some(read_json(&setup.dir.join(rel))?),
            None => None,
        };
        let scenario = Scenario::new(&file, hull.as_ref()).map_err(|e| anyhow!("{e}"))?;
        let e = TimeDomainEvaluator::new(setup.db.clone(), &file, &scenario, s.tab_x_m, s.limits)?
            .with_objectives(&s.objectives()?);
        AnyEvaluator::TimeDomain(Box::new(e))
    } else {
        let e =
            FrequencyDomainEvaluator::new(setup.db.clone(), s.sea.clone(), s.limits, s.tab_x_m)?;
        AnyEvaluator::FrequencyDomain(Box::new(e))
    };
    Ok(
        RideControlProblem::new(ev, s.objectives()?, bounds, s.controller, co_design)?
            .with_drag_model(s.drag.unwrap_or_default()),
    )
}

/// The scenario JSON with design `d` everywhere: `design.selected` and `design.controller`
/// set to it and, when the scenario has them, the `actuators` geometry (T-foil `lt_m`; the
/// total areas A_T, A_F split evenly over the `demihulls` into `area_per_foil_m2`; a surface
/// of area 0 removed; trim-tab `x_m` = the tab position used by the design problem) and the
/// P gains of the PID loops on `pitch_rate` / `heave_velocity` set to the design's rate
/// gains (both through [`design_sections`], the mapping the time-domain evaluator uses). The
/// result is one scenario file that `tune`/`compare` read and `ridecontrol run` runs
/// (relative paths made absolute).
pub(super) fn scenario_with(
    setup: &Setup,
    d: &Design,
    note: &str,
) -> anyhow::Result<serde_json::Value> {
    let mut v = setup.value.clone();
    let design = v
        .get_mut("design")
        .and_then(|x| x.as_object_mut())
        .ok_or_else(|| anyhow!("no design section"))?;
    design.insert("selected".into(), serde_json::to_value(d)?);
    design.insert("controller".into(), serde_json::to_value(d.gains)?);
    // Relative paths are relative to the input scenario: make them absolute.
    let abs = |x: &mut serde_json::Value| {
        if let Some(rel) = x.as_str() {
            if Path::new(rel).is_relative() {
                *x = serde_json::Value::String(setup.dir.join(rel).to_string_lossy().into_owned());
            }
        }
    };
    if let Some(x) = design.get_mut("database_file") {
        abs(x);
    }
    if let Some(x) = v.pointer_mut("/vessel/hull_file") {
        abs(x);
    }
    let o = v
        .as_object_mut()
        .ok_or_else(|| anyhow!("scenario is not an object"))?;
    if !note.is_empty() {
        let old = o
            .get("notes")
            .and_then(|n| n.as_str())
            .unwrap_or("")
            .to_string();
        o.insert(
            "notes".into(),
            serde_json::Value::String(format!("{old} {note}").trim().to_string()),
        );
    }
    // The actuators and controller gains: the one design-to-sections mapping the time-domain
    // evaluator uses (so `run` on this file reproduces the evaluator's objectives).
    let tab_x = setup.section.tab_x_m.unwrap_or(setup.db.x_transom_m);
    if let Some(act) = o.get("actuators") {
        let actuators: ActuatorsConfig =
            serde_json::from_value(act.clone()).context("scenario `actuators`")?;
        let controller: ControllerConfig = match o.get("controller") {
            Some(c) => serde_json::from_value(c.clone()).context("scenario `controller`")?,
            None => ControllerConfig::Passive {},
        };
        let (a, c) = design_sections(&actuators, &controller, d, tab_x);
        o.insert("actuators".into(), serde_json::to_value(a)?);
        if o.contains_key("controller") {
            o.insert("controller".into(), serde_json::to_value(c)?);
        }
    }
    Ok(v)
}

/// The scenario of [`scenario_with`] when it can be run (it has `sea`, `actuators`,
/// `controller` and `simulation` sections), else `None`.
pub(super) fn run_scenario(setup: &Setup, d: &Design) -> anyhow::Result<Option<serde_json::Value>> {
    let v = scenario_with(setup, d, "")?;
    let runnable = ["sea", "actuators", "controller", "simulation"]
        .iter()
        .all(|k| v.get(k).is_some());
    Ok(runnable.then_some(v))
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

#[derive(Serialize)]
struct ParetoPoint {
    x: Vec<f64>,
    f: Vec<f64>,
    g: Vec<f64>,
    archive_index: usize,
}

#[derive(Serialize)]
struct ParetoFile {
    scenario: String,
    evaluator: &'static str,
    seed: u64,
    pop: usize,
    generations: usize,
    evaluations: usize,
    variables: Vec<String>,
    objectives: Vec<String>,
    constraints: Vec<String>,
    recommended: Option<usize>,
    recommendation_rule: &'static str,
    points: Vec<ParetoPoint>,
}

fn csv_rows(names: (&[String], &[String], &[String]), rows: &[(&Record, usize)]) -> String {
    let mut s = String::from("archive_index,");
    let head: Vec<String> = names
        .0
        .iter()
        .chain(names.1)
        .chain(names.2)
        .cloned()
        .collect();
    s.push_str(&head.join(","));
    s.push_str(",cv,status\n");
    for (r, i) in rows {
        let vals: Vec<String> =
            r.x.iter()
                .chain(&r.f)
                .chain(&r.g)
                .map(|v| format!("{v:e}"))
                .collect();
        let pad = names.2.len().saturating_sub(r.g.len());
        s.push_str(&format!(
            "{i},{}{},{:e},{:?}\n",
            vals.join(","),
            ",".repeat(pad),
            r.cv,
            r.status
        ));
    }
    s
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

    let idx = pareto_set(&result.archive);
    let vars = problem.variable_names();
    let objs: Vec<String> = problem
        .objectives()
        .iter()
        .map(|o| o.name().to_string())
        .collect();
    let cons = problem.constraint_names();
    let front_f: Vec<Vec<f64>> = idx.iter().map(|&i| result.archive[i].f.clone()).collect();
    let pick = closest_to_utopia(&front_f);
    let file = ParetoFile {
        scenario: setup.name.clone(),
        evaluator: problem.evaluator().choice().name(),
        seed: config.seed,
        pop: config.pop_size,
        generations: result.generations,
        evaluations: result.evaluations,
        variables: vars.clone(),
        objectives: objs.clone(),
        constraints: cons.clone(),
        recommended: pick,
        recommendation_rule:
            "closest to the utopia point, objectives normalised to [0,1] over the Pareto set",
        points: idx
            .iter()
            .map(|&i| ParetoPoint {
                x: result.archive[i].x.clone(),
                f: result.archive[i].f.clone(),
                g: result.archive[i].g.clone(),
                archive_index: i,
            })
            .collect(),
    };
    let d = &args.out_dir;
    write_json(&d.join("pareto.json"), &file).map_err(Failure::runtime)?;
    let rows: Vec<(&Record, usize)> = idx.iter().map(|&i| (&result.archive[i], i)).collect();
    write_atomic(
        &d.join("pareto.csv"),
        csv_rows((&vars, &objs, &cons), &rows).as_bytes(),
    )
    .map_err(Failure::runtime)?;
    let all: Vec<(&Record, usize)> = result
        .archive
        .iter()
        .enumerate()
        .map(|(i, r)| (r, i))
        .collect();
    write_atomic(
        &d.join("archive.csv"),
        csv_rows((&vars, &objs, &cons), &all).as_bytes(),
    )
    .map_err(Failure::runtime)?;
    if objs.len() >= 2 {
        let feas: Vec<&Record> = result
            .archive
            .iter()
            .filter(|r| r.cv <= 0.0 && r.f.len() >= 2)
            .collect();
        let cloud: Vec<(f64, f64)> = feas.iter().map(|r| (r.f[0], r.f[1])).collect();
        let fr: Vec<(f64, f64)> = front_f.iter().map(|f| (f[0], f[1])).collect();
        let p = pick.map(|k| fr[k]);
        let svg = pareto_svg((&objs[0], &objs[1]), &cloud, &fr, p)
            .map_err(|e| Failure::runtime(anyhow!(e)))?;
        write_atomic(&d.join("pareto.svg"), svg.as_bytes()).map_err(Failure::runtime)?;
        let c3: Vec<[f64; 3]> = feas.iter().map(|r| [r.x[0], r.x[1], r.x[2]]).collect();
        let f3: Vec<[f64; 3]> = idx
            .iter()
            .map(|&i| {
                let x = &result.archive[i].x;
                [x[0], x[1], x[2]]
            })
            .collect();
        let svg = design_space_svg(&c3, &f3, pick.map(|k| f3[k]))
            .map_err(|e| Failure::runtime(anyhow!(e)))?;
        write_atomic(&d.join("design_space.svg"), svg.as_bytes()).map_err(Failure::runtime)?;
    }
    println!(
        "optimize {}: {} generations x {} = {} evaluations ({} cached), Pareto set {} points, {:.2} s ({:.0} designs/s)",
        setup.name, result.generations, config.pop_size, result.evaluations, result.cache_hits, idx.len(), wall,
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
    let _ = problem.num_constraints();
    Ok(())
}
