//! Running a loaded scenario the way `ridecontrol run` does, and exporting its plant the way
//! `ridecontrol model` does: one path for every front end (the CLI, the Python binding), with
//! no printing, no exit codes and no file IO of its own (the MCAP log is opened by the caller
//! through [`ScenarioRun::create_logger`]).
//!
//! [`ScenarioRun::new`] assembles a run (database → plant → waves → actuators → controller →
//! [`Simulation`]); the caller composes its observers, with [`ScenarioRun::metrics`] first (the
//! `run` summary), and runs `run.sim.run_with(&mut run.hook, observers)`. [`metrics_map`] and
//! [`summary_json`] give the summary `ridecontrol run --json` prints; [`failure_message`]
//! describes a run that diverged. [`model_export`] is the document `ridecontrol model
//! --export` writes.
//!
//! ```no_run
//! use ridecontrol::scenario::load::{LoadedScenario, RunOverrides};
//! use ridecontrol::scenario::session::{metrics_map, ScenarioRun};
//! let loaded = LoadedScenario::from_path("scenarios/wpc_sea_state5_rcs.json".as_ref())?;
//! let overrides = RunOverrides { duration_s: Some(60.0), ..Default::default() };
//! let mut run = ScenarioRun::new(loaded, &overrides, false)?;
//! let mut metrics = run.metrics();
//! run.sim.run_with(&mut run.hook, &mut metrics)?;
//! println!("{:?}", metrics_map(&metrics.summary()));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use super::load::{LoadError, LoadedScenario, RunOverrides};
use super::run::{build_plants, prepare_run, PrepareError, RunSettings};
use crate::hull::Hull;
use crate::hydro::HydroDatabase;
use crate::log::{
    DemihullSections, LogError, LogFile, LogOptions, McapLogger, RunInfo, SceneGeometry, Station,
    SurfaceGeometry, CRATE_VERSION,
};
use crate::metrics::{Metrics, MetricsAccumulator, MetricsConfig};
use crate::model::{FitReport, ModelError, PlantExport};
use crate::sim::{ClosedLoop, ExcitationCoverage, SimError, Simulation, Stepper};
use serde::Serialize;
use std::collections::BTreeMap;
use std::path::Path;

/// Why a scenario could not be set up for a run.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SessionError {
    /// The scenario could not be loaded, or its run sections are invalid.
    #[error(transparent)]
    Load(#[from] LoadError),
    /// Invalid input found only while assembling the run (the step against a servo or the
    /// plant, a refused step).
    #[error("invalid `{origin}`: {message}")]
    Input {
        /// The scenario.
        origin: String,
        /// The reason, naming the field.
        message: String,
    },
    /// The plant could not be built from valid input (a failed fit, an unstable plant).
    #[error("building the plant of `{origin}` failed: {error}")]
    Model {
        /// The scenario.
        origin: String,
        /// The reason.
        error: ModelError,
    },
}

impl SessionError {
    /// True for bad input (the CLI's exit code 2); false for a failure on valid input.
    pub fn is_input(&self) -> bool {
        match self {
            SessionError::Load(e) => e.is_input(),
            SessionError::Input { .. } => true,
            SessionError::Model { .. } => false,
        }
    }

    fn prepare(origin: &str, e: PrepareError) -> Self {
        match e {
            PrepareError::Model(error) => SessionError::Model {
                origin: origin.to_string(),
                error,
            },
            other => SessionError::Input {
                origin: origin.to_string(),
                message: other.to_string(),
            },
        }
    }
}

/// A scenario assembled for a run, as `ridecontrol run` assembles it.
pub struct ScenarioRun {
    /// The scenario as read.
    pub loaded: LoadedScenario,
    /// Its validated run sections (with the overrides).
    pub settings: RunSettings,
    /// The hydrodynamic database (built from the hull).
    pub db: HydroDatabase,
    /// The simulation, ready to run.
    pub sim: Simulation,
    /// The controller/actuator hook.
    pub hook: ClosedLoop,
    /// Wave components outside the database's frequency range.
    pub coverage: ExcitationCoverage,
}

impl ScenarioRun {
    /// Validate the run sections with `overrides`, build the database from the hull and
    /// assemble the run; `sample_waves` asks for wave elevations in the samples (logging).
    pub fn new(
        loaded: LoadedScenario,
        overrides: &RunOverrides,
        sample_waves: bool,
    ) -> Result<Self, SessionError> {
        let settings = loaded.run_settings(overrides)?;
        let db = loaded.build_database()?;
        Self::assemble(loaded, settings, db, sample_waves)
    }

    /// As [`Self::new`], with the database given (it must be the scenario's).
    pub fn with_database(
        loaded: LoadedScenario,
        overrides: &RunOverrides,
        db: HydroDatabase,
        sample_waves: bool,
    ) -> Result<Self, SessionError> {
        let settings = loaded.run_settings(overrides)?;
        Self::assemble(loaded, settings, db, sample_waves)
    }

    fn assemble(
        loaded: LoadedScenario,
        settings: RunSettings,
        db: HydroDatabase,
        sample_waves: bool,
    ) -> Result<Self, SessionError> {
        let origin = loaded.origin.clone();
        let prepared = prepare_run(&db, &settings, None, sample_waves)
            .map_err(|e| SessionError::prepare(&origin, e))?;
        let sim = Simulation::new(prepared.plant, &prepared.waves, prepared.sim).map_err(|e| {
            SessionError::Input {
                origin: origin.clone(),
                message: e.to_string(),
            }
        })?;
        Ok(Self {
            loaded,
            settings,
            db,
            sim,
            hook: prepared.hook,
            coverage: prepared.coverage,
        })
    }

    /// The warning `ridecontrol run` prints when wave components fall outside the
    /// database's frequency range, if any do.
    pub fn coverage_warning(&self) -> Option<String> {
        let c = &self.coverage;
        (c.variance_fraction_outside > 0.0).then(|| {
            format!(
                "{} wave component(s) above and {} below the database's frequency range \
                 ({:.2} % of the wave variance); extend `hydro.omega_min_rad_s`/`omega_max_rad_s`",
                c.above,
                c.below,
                100.0 * c.variance_fraction_outside
            )
        })
    }

    /// The metrics settings of the run summary (after the ramp, the scenario's gravity).
    pub fn metrics_config(&self) -> MetricsConfig {
        let mut cfg = MetricsConfig::new(self.settings.dt_s, self.settings.actuators.infos());
        cfg.start_time_s = self.settings.ramp_s;
        cfg.g = self.loaded.scenario.water.g_m_s2;
        cfg
    }

    /// The metrics accumulator of the run summary ([`Self::metrics_config`]).
    pub fn metrics(&self) -> MetricsAccumulator {
        MetricsAccumulator::new(self.metrics_config())
    }

    /// The identity of the run for the log's metadata; `git_commit` is the front end's.
    pub fn run_info(&self, git_commit: Option<String>) -> RunInfo {
        let (scenario, run) = (&self.loaded.scenario, &self.settings);
        RunInfo {
            scenario_name: scenario.name.clone(),
            scenario_text: self.loaded.text.clone(),
            seed: run.seed,
            dt_s: run.dt_s,
            duration_s: run.duration_s,
            speed_kn: scenario.speed_mps / 0.514_444,
            sea: self
                .loaded
                .file
                .sea
                .as_ref()
                .and_then(|s| serde_json::to_string(s).ok())
                .unwrap_or_default(),
            controller: serde_json::to_string(&run.controller).unwrap_or_default(),
            crate_version: CRATE_VERSION.into(),
            git_commit,
            actuators: run
                .actuators
                .infos()
                .iter()
                .map(|a| a.name.clone())
                .collect(),
            loops: self
                .hook
                .controller()
                .loops()
                .iter()
                .map(|l| l.name.clone())
                .collect(),
        }
    }

    /// The scene the log draws.
    pub fn scene(&self) -> SceneGeometry {
        let v = &self.loaded.scenario.vessel;
        scene_geometry(&v.hull, v.lcg_m, &self.settings)
    }

    /// The log options of the run (`simulation.log_every` or its override).
    pub fn log_options(&self) -> LogOptions {
        LogOptions {
            log_every: self.settings.log_every,
            ..LogOptions::default()
        }
    }

    /// Open the run's MCAP log at `out` (no overwrite unless `force`): the logger
    /// `ridecontrol run` writes, observed after the metrics.
    pub fn create_logger(
        &self,
        out: &Path,
        force: bool,
        git_commit: Option<String>,
    ) -> Result<McapLogger<LogFile>, LogError> {
        McapLogger::create(
            out,
            force,
            &self.run_info(git_commit),
            &self.scene(),
            self.log_options(),
        )
    }

    /// What went wrong in a failed run: the error and, for a divergence, the state where the
    /// stepper stopped (pitch bow-up positive).
    pub fn failure_message(&self, e: &SimError) -> String {
        failure_message(&self.loaded.origin, &self.sim, e)
    }
}

/// The message of a failed run of scenario `origin`: the error and, for a divergence, the
/// state there (the stepper stops right after the step that broke the limit; pitch bow-up
/// positive as everywhere at the edges).
pub fn failure_message(origin: &str, sim: &Simulation, e: &SimError) -> String {
    let mut msg = format!("run of `{origin}` failed: {e}");
    if let SimError::Diverged { .. } | SimError::PitchBeyondModel { .. } = e {
        let mut x = vec![0.0_f64; sim.plant().n_states()];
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
    msg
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
            use crate::actuators::Surface;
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

/// The one flat JSON object `ridecontrol run --json` prints: `scenario`, `seed`, every
/// metric of `map` (non-finite values left out), `steps` (an integer), `log_path` (`null`
/// without a log) and `n_states`.
pub fn summary_json(
    scenario: &str,
    seed: u64,
    map: &BTreeMap<String, f64>,
    steps: u64,
    log_path: Option<&Path>,
    n_states: usize,
) -> serde_json::Value {
    let mut obj = serde_json::Map::new();
    obj.insert("scenario".into(), scenario.into());
    obj.insert("seed".into(), seed.into());
    for (k, v) in map {
        if k == "steps" {
            continue;
        }
        if let Some(n) = serde_json::Number::from_f64(*v) {
            obj.insert(k.clone(), serde_json::Value::Number(n));
        }
    }
    obj.insert("steps".into(), steps.into());
    obj.insert(
        "log_path".into(),
        log_path
            .map(|p| serde_json::Value::String(p.display().to_string()))
            .unwrap_or(serde_json::Value::Null),
    );
    obj.insert("n_states".into(), n_states.into());
    serde_json::Value::Object(obj)
}

/// Control input of one actuator: force and moment per radian of its angle.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ControlColumn {
    /// The actuator.
    pub name: String,
    /// Heave force per radian \[N/rad\], up positive.
    pub heave_force_n_per_rad: f64,
    /// Pitch moment per radian [N·m/rad], bow-down positive.
    pub pitch_moment_nm_per_rad: f64,
}

/// The linear plant of a scenario, as `ridecontrol model --export` writes it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModelExport {
    /// Scenario name.
    pub scenario: String,
    /// `FluidMemory` or `ConstantCoefficient`.
    pub plant_choice: String,
    /// What the matrices mean (inputs, signs, discretisation).
    pub description: String,
    /// The matrices and names.
    pub plant: PlantExport,
    /// Per actuator, the force and moment per radian of its angle.
    pub actuator_inputs: Vec<ControlColumn>,
    /// The fit report of a fluid-memory plant.
    pub fit_report: Option<FitReport>,
}

/// The linear plant of `loaded` (hull plus the fixed surfaces' linear terms), continuous and
/// ZOH-discrete at `simulation.dt_s`, with the control derivatives of every actuator.
pub fn model_export(loaded: &LoadedScenario) -> Result<ModelExport, SessionError> {
    let db = loaded.build_database()?;
    model_export_with(loaded, &db)
}

/// [`model_export`] with the scenario's database given (built once by a caller that also
/// reports its warnings).
pub fn model_export_with(
    loaded: &LoadedScenario,
    db: &HydroDatabase,
) -> Result<ModelExport, SessionError> {
    let run = loaded.run_settings(&RunOverrides::default())?;
    let origin = loaded.origin.as_str();
    let field = run.sea.realise(run.seed, db.speed_mps);
    let (plant, _hull, report) =
        build_plants(db, &run, &field).map_err(|e| SessionError::prepare(origin, e))?;
    let export = plant
        .export(run.dt_s)
        .map_err(|error| SessionError::Model {
            origin: origin.to_string(),
            error,
        })?;
    let actuator_inputs = run
        .actuators
        .actuators()
        .iter()
        .map(|a| {
            let t = a.linear_terms(db.rho_kg_m3, db.speed_mps);
            ControlColumn {
                name: a.name().to_string(),
                heave_force_n_per_rad: t.f3_per_rad,
                pitch_moment_nm_per_rad: t.f5_per_rad,
            }
        })
        .collect();
    Ok(ModelExport {
        scenario: loaded.scenario.name.clone(),
        plant_choice: format!("{:?}", run.plant),
        description: "x' = A x + B u, y = C x + D u; u = [heave force N (up), pitch moment N m \
                      (bow down)]; states and outputs named; pitch bow-down positive; the fixed \
                      T-foils' added mass, damping and stiffness are included; an actuator's \
                      input column is B times its actuator_inputs entry; discrete = ZOH at dt_s"
            .into(),
        plant: export,
        actuator_inputs,
        fit_report: report,
    })
}
