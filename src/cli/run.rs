//! `ridecontrol run SCENARIO.json [--duration-s T] [--seed N] [--no-log] [--out PATH] [--force]
//! [--log-every N] [--json]`: the product's main job. Builds hull → database → plant → waves →
//! actuators → controller, runs the closed loop, prints a summary (or, with `--json`, one flat
//! JSON object), and logs the run to MCAP (default `logs/<scenario>-<seed>-<UTC time>.mcap`).
//!
//! Exit codes: 2 for bad input (nothing written), 1 when the run diverges (the log is closed
//! with the failure recorded).

use super::hydro::{compute, load_scenario};
use super::io::read_json;
use super::{CmdResult, Failure};
use anyhow::anyhow;
use ridecontrol::hull::Hull;
use ridecontrol::log::{
    default_log_path, DemihullSections, LogOptions, McapLogger, RunInfo, SceneGeometry, Station,
    SurfaceGeometry, CRATE_VERSION,
};
use ridecontrol::metrics::{Metrics, MetricsAccumulator, MetricsConfig};
use ridecontrol::scenario::run::{prepare_run, PrepareError, RunSettings};
use ridecontrol::scenario::{Scenario, ScenarioFile};
use ridecontrol::sim::{
    Observer, ObserverError, Sample, SampleDetail, SimError, Simulation, Stepper, Tee,
};
use std::collections::BTreeMap;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Arguments of `run`.
#[derive(Debug, clap::Args)]
pub struct RunArgs {
    /// Scenario file (JSON) with `sea` and `simulation` sections.
    pub scenario: PathBuf,
    /// Override `simulation.duration_s` [s].
    #[arg(long)]
    pub duration_s: Option<f64>,
    /// Override `simulation.seed`.
    #[arg(long)]
    pub seed: Option<u64>,
    /// Do not write a log.
    #[arg(long)]
    pub no_log: bool,
    /// Log path [default: logs/<scenario>-<seed>-<UTC time>.mcap].
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Overwrite the log if it exists.
    #[arg(long)]
    pub force: bool,
    /// Log every N-th step (overrides `simulation.log_every`).
    #[arg(long)]
    pub log_every: Option<u64>,
    /// Print the summary as one flat JSON object.
    #[arg(long)]
    pub json: bool,
}

/// Read the scenario file and validate its time-domain sections (with the CLI overrides).
pub fn load_run(
    path: &Path,
    duration_s: Option<f64>,
    seed: Option<u64>,
    log_every: Option<u64>,
) -> anyhow::Result<(String, ScenarioFile, Scenario, RunSettings)> {
    let text = super::io::read_text(path)?;
    let file: ScenarioFile = read_json(path)?;
    let scenario = load_scenario(path)?;
    let mut run = RunSettings::new(&file, &scenario)
        .map_err(|e| anyhow!("invalid `{}`: {e}", path.display()))?;
    if let Some(d) = duration_s {
        run.duration_s = ridecontrol::scenario::run::check_duration("--duration-s", d, run.dt_s)
            .map_err(|e| anyhow!("{e}"))?;
        run.ramp_s = run.ramp_s.min(d);
    }
    if let Some(s) = seed {
        run.seed = s;
    }
    if let Some(n) = log_every {
        if n == 0 {
            return Err(anyhow!("`--log-every` = 0: expected an integer >= 1"));
        }
        run.log_every = n;
    }
    Ok((text, file, scenario, run))
}

/// Map a preparation error: invalid input or a refused step is bad input, a failed plant fit
/// a runtime failure.
fn prep_failure(e: PrepareError, path: &Path) -> Failure {
    match e {
        PrepareError::Model(m) => Failure::runtime(anyhow!(
            "building the plant of `{}` failed: {m}",
            path.display()
        )),
        other => Failure::Input(anyhow!("invalid `{}`: {other}", path.display())),
    }
}

/// The scene the log draws: hull sections (origin at the LCG) and one plate per actuator.
pub fn scene_geometry(hull: &Hull, lcg_m: f64, run: &RunSettings) -> SceneGeometry {
    let draught = hull.draught_m();
    let deck = draught.max(1e-3);
    let segs = 8;
    let stations: Vec<Station> = hull
        .stations(31, segs)
        .into_iter()
        .filter(|s| s.half.len() == segs + 1)
        .map(|s| {
            let mut pts: Vec<(f64, f64)> = s.half.iter().map(|p| (p[0].max(0.0), p[1])).collect();
            let y_top = pts.last().map_or(0.0, |p| p.0);
            pts.push((y_top, deck));
            Station {
                x_m: s.x_m - lcg_m,
                points_yz_m: pts,
            }
        })
        .collect();
    let demihulls = hull
        .centres_m()
        .into_iter()
        .map(|y| DemihullSections {
            y_m: y,
            stations: stations.clone(),
        })
        .collect();
    let surfaces = run
        .actuators
        .actuators()
        .iter()
        .map(|a| {
            use ridecontrol::actuators::Surface;
            let (z, chord, span, off) = match a.surface() {
                Surface::TFoil(f) => (-f.depth_m.max(draught), f.chord_m(), f.span_m(), 0.0),
                Surface::TrimTab(t) => {
                    let span = (2.0 * t.area_m2).sqrt();
                    let chord = t.area_m2 / span;
                    (-0.8 * draught, chord, span, -0.5 * chord)
                }
            };
            SurfaceGeometry {
                name: a.name().to_string(),
                x_m: a.x_m(),
                y_m: a.y_m(),
                z_m: z,
                chord_m: chord,
                span_m: span,
                thickness_m: 0.05 * chord,
                chord_offset_m: off,
            }
        })
        .collect();
    SceneGeometry {
        demihulls,
        deck_z_m: deck,
        surfaces,
        bow_x_m: run.bow_x_m,
        stern_x_m: run.stern_x_m,
    }
}

fn git_commit() -> Option<String> {
    let out = std::process::Command::new("git")
        .args(["rev-parse", "HEAD"])
        .stderr(std::process::Stdio::null())
        .output()
        .ok()?;
    if !out.status.success() {
        return None;
    }
    let s = String::from_utf8(out.stdout).ok()?.trim().to_string();
    (!s.is_empty()).then_some(s)
}

/// Flat numeric metrics (per-actuator entries as `<name>.<field>`).
pub fn metrics_map(m: &Metrics) -> BTreeMap<String, f64> {
    let mut out = BTreeMap::new();
    if let Ok(serde_json::Value::Object(obj)) = serde_json::to_value(m) {
        for (k, v) in obj {
            match v {
                serde_json::Value::Number(n) => {
                    if let Some(x) = n.as_f64() {
                        out.insert(k, x);
                    }
                }
                serde_json::Value::Array(items) => {
                    for it in items {
                        if let serde_json::Value::Object(a) = it {
                            let name = a
                                .get("name")
                                .and_then(|n| n.as_str())
                                .unwrap_or("actuator")
                                .to_string();
                            for (f, val) in a {
                                if let Some(x) = val.as_f64() {
                                    out.insert(format!("{name}.{f}"), x);
                                }
                            }
                        }
                    }
                }
                _ => {}
            }
        }
    }
    out
}

/// Shows an indicatif bar on stderr once the run has taken more than ~1 s (terminal only).
struct Progress {
    total: u64,
    start: Instant,
    bar: Option<indicatif::ProgressBar>,
    enabled: bool,
    count: u64,
}

impl Observer for Progress {
    fn detail(&self) -> SampleDetail {
        SampleDetail::Step
    }
    fn record(&mut self, s: &Sample) -> Result<(), ObserverError> {
        self.count += 1;
        if !self.enabled || !self.count.is_multiple_of(2048) {
            return Ok(());
        }
        match &self.bar {
            Some(b) => b.set_position(s.step),
            None => {
                if self.start.elapsed().as_secs_f64() > 1.0 {
                    let b = indicatif::ProgressBar::new(self.total);
                    b.set_style(
                        indicatif::ProgressStyle::with_template(
                            "{bar:40} {pos}/{len} steps, {elapsed} (eta {eta})",
                        )
                        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
                    );
                    b.set_position(s.step);
                    self.bar = Some(b);
                }
            }
        }
        Ok(())
    }
    fn finish(&mut self, _failure: Option<&str>) -> Result<(), ObserverError> {
        if let Some(b) = self.bar.take() {
            b.finish_and_clear();
        }
        Ok(())
    }
}

/// Run `run`.
pub fn run(args: RunArgs) -> CmdResult {
    let path = &args.scenario;
    let (text, file, scenario, run) = load_run(path, args.duration_s, args.seed, args.log_every)?;
    let db = compute(&scenario)?;
    let sea = run.sea.realise(run.seed, scenario.speed_mps);
    super::print_database_warnings_in_sea(&db, Some(&sea));
    let log_on = !args.no_log;
    let prepared = prepare_run(&db, &run, None, log_on).map_err(|e| prep_failure(e, path))?;
    let mut hook = prepared.hook;
    let mut sim = Simulation::new(prepared.plant, &prepared.waves, prepared.sim)
        .map_err(|e| anyhow!("invalid `{}`: {e}", path.display()))?;
    if prepared.coverage.variance_fraction_outside > 0.0 {
        eprintln!(
            "warning: {} wave component(s) above and {} below the database's frequency range \
             ({:.2} % of the wave variance); extend `hydro.omega_min_rad_s`/`omega_max_rad_s`",
            prepared.coverage.above,
            prepared.coverage.below,
            100.0 * prepared.coverage.variance_fraction_outside
        );
    }
    let infos = run.actuators.infos();
    let mut mcfg = MetricsConfig::new(run.dt_s, infos.clone());
    mcfg.start_time_s = run.ramp_s;
    mcfg.g = scenario.water.g_m_s2;
    let mut metrics = MetricsAccumulator::new(mcfg);
    let loop_names: Vec<String> = hook
        .controller()
        .loops()
        .iter()
        .map(|l| l.name.clone())
        .collect();
    let mut logger = if log_on {
        let out = args
            .out
            .clone()
            .unwrap_or_else(|| default_log_path(&scenario.name, run.seed));
        let info = RunInfo {
            scenario_name: scenario.name.clone(),
            scenario_text: text.clone(),
            seed: run.seed,
            dt_s: run.dt_s,
            duration_s: run.duration_s,
            speed_kn: scenario.speed_mps / 0.514_444,
            sea: file
                .sea
                .as_ref()
                .and_then(|s| serde_json::to_string(s).ok())
                .unwrap_or_default(),
            controller: serde_json::to_string(&run.controller).unwrap_or_default(),
            crate_version: CRATE_VERSION.into(),
            git_commit: git_commit(),
            actuators: infos.iter().map(|a| a.name.clone()).collect(),
            loops: loop_names,
        };
        let scene = scene_geometry(&scenario.vessel.hull, scenario.vessel.lcg_m, &run);
        let opts = LogOptions {
            log_every: run.log_every,
            ..LogOptions::default()
        };
        Some(
            McapLogger::create(&out, args.force, &info, &scene, opts)
                .map_err(|e| anyhow!("cannot start the log: {e}"))?,
        )
    } else {
        None
    };
    let mut progress = Progress {
        total: sim.n_steps(),
        start: Instant::now(),
        bar: None,
        enabled: std::io::stderr().is_terminal(),
        count: 0,
    };
    let t0 = Instant::now();
    // The observers as concrete types (each `record` inlined into the loop): metrics,
    // the log if any, progress, in that order.
    let result = match logger.as_mut() {
        Some(log) => {
            let mut inner = Tee {
                first: log,
                second: &mut progress,
            };
            let mut tee = Tee {
                first: &mut metrics,
                second: &mut inner,
            };
            sim.run_with(&mut hook, &mut tee)
        }
        None => {
            let mut tee = Tee {
                first: &mut metrics,
                second: &mut progress,
            };
            sim.run_with(&mut hook, &mut tee)
        }
    };
    let wall = t0.elapsed().as_secs_f64();
    let summary = metrics.summary();
    let mut map = metrics_map(&summary);
    let steps = sim.n_steps();
    let mut log_path = None;
    if let Some(mut l) = logger {
        let closed = l
            .close(&map)
            .map_err(|e| Failure::runtime(anyhow!("closing the log failed: {e}")))?;
        log_path = Some(closed.sink.path().to_path_buf());
    }
    if let Err(e) = result {
        let mut msg = format!("run of `{}` failed: {e}", path.display());
        if let SimError::Diverged { .. } | SimError::PitchBeyondModel { .. } = e {
            // the state that diverged (the stepper stops right after the step that broke the
            // limit); pitch reported bow-up positive as everywhere in the CLI
            let mut x = vec![0.0; sim.plant().n_states()];
            sim.stepper().state(&mut x);
            if x.len() >= 4 {
                msg.push_str(&format!(
                    "; state there: heave {:.4e} m, pitch {:.4e} deg (bow up), heave velocity \
                     {:.4e} m/s, pitch rate {:.4e} deg/s ({} states)",
                    x[0],
                    -x[1].to_degrees(),
                    x[2],
                    -x[3].to_degrees(),
                    x.len()
                ));
            }
            msg.push_str(" (check the plant's stability: `ridecontrol model` exports it)");
        }
        if let Some(p) = &log_path {
            msg.push_str(&format!(
                "; log with the failure recorded: `{}`",
                p.display()
            ));
        }
        return Err(Failure::runtime(anyhow!(msg)));
    }
    map.insert("steps".into(), steps as f64);
    if args.json {
        let mut obj = serde_json::Map::new();
        obj.insert("scenario".into(), scenario.name.clone().into());
        obj.insert("seed".into(), run.seed.into());
        for (k, v) in &map {
            if k == "steps" {
                obj.insert(k.clone(), steps.into());
            } else if let Some(n) = serde_json::Number::from_f64(*v) {
                obj.insert(k.clone(), serde_json::Value::Number(n));
            }
        }
        obj.insert(
            "log_path".into(),
            log_path
                .as_ref()
                .map(|p| serde_json::Value::String(p.display().to_string()))
                .unwrap_or(serde_json::Value::Null),
        );
        obj.insert("n_states".into(), sim.plant().n_states().into());
        println!("{}", serde_json::Value::Object(obj));
    } else {
        print_table(
            &scenario,
            &run,
            &summary,
            steps,
            sim.plant().n_states(),
            wall,
        );
        match &log_path {
            Some(p) => println!("  log: {}", p.display()),
            None => println!("  log: none (--no-log)"),
        }
    }
    Ok(())
}

fn print_table(
    scenario: &Scenario,
    run: &RunSettings,
    m: &Metrics,
    steps: u64,
    n_states: usize,
    wall_s: f64,
) {
    println!(
        "{}: Fn {:.3} (U = {:.3} m/s), seed {}, {} s at dt {} s ({} steps, {} states, {:.2} s wall)",
        scenario.name,
        scenario.froude(),
        scenario.speed_mps,
        run.seed,
        run.duration_s,
        run.dt_s,
        steps,
        n_states,
        wall_s
    );
    println!("  {:<28} {:>12}", "metric", "value");
    let rows: [(&str, f64); 11] = [
        ("heave RMS [m]", m.heave_rms_m),
        ("pitch RMS [deg]", m.pitch_rms_deg),
        ("accel bow RMS [m/s2]", m.accel_bow_rms_mps2),
        ("accel CG RMS [m/s2]", m.accel_cg_rms_mps2),
        ("accel stern RMS [m/s2]", m.accel_stern_rms_mps2),
        ("MSI (O'Hanlon) [%]", m.msi_percent),
        ("MSI ISO 2631 [%]", m.msi_iso_percent),
        ("T-foil time at limit [-]", m.tfoil_limit_fraction),
        ("T-foil peak command [deg]", m.tfoil_peak_command_deg),
        ("trim tab time at limit [-]", m.trimtab_limit_fraction),
        ("trim tab peak command [deg]", m.trimtab_peak_command_deg),
    ];
    for (k, v) in rows {
        println!("  {k:<28} {v:>12.5}");
    }
    for a in &m.actuators {
        println!(
            "  {:<28} {:>12.5}",
            format!("{} angle RMS [deg]", a.name),
            a.angle_rms_deg
        );
    }
}
