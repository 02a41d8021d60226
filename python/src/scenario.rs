//! Scenarios and the single-run entry points: loading (with the CLI's validation and
//! messages), the hydrodynamic database, RAOs, the plant export and a closed-loop run with its
//! summary (the `ridecontrol run --json` object), time series and optional MCAP log.

use crate::{detached, guarded, Error, Result};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use ridecontrol::hydro::{
    database_at, default_rao_omegas, omega_from_encounter, omega_from_wavelength_ratio, raos,
    HydroDatabase,
};
use ridecontrol::log::LogFile;
use ridecontrol::log::McapLogger;
use ridecontrol::scenario::load::{LoadError, LoadedScenario, RunOverrides};
use ridecontrol::scenario::session::{
    metrics_map, model_export, summary_json, ScenarioRun, SessionError,
};
use ridecontrol::sim::{Observer, ObserverError, Sample, SampleDetail, Tee};
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

impl From<LoadError> for Error {
    fn from(e: LoadError) -> Self {
        if e.is_input() {
            Error::input(e.to_string(), e.field())
        } else {
            Error::Run(e.to_string())
        }
    }
}

impl From<SessionError> for Error {
    fn from(e: SessionError) -> Self {
        match e {
            SessionError::Load(l) => l.into(),
            e if e.is_input() => Error::input(e.to_string(), None),
            e => Error::Run(e.to_string()),
        }
    }
}

/// A read and validated scenario (`ridecontrol.load_scenario`). Pickles as its portable
/// text (hull inlined, paths absolute), so it can travel to another process or machine.
#[pyclass(frozen, module = "ridecontrol._ridecontrol", name = "Scenario")]
pub struct PyScenario {
    pub(crate) loaded: Arc<LoadedScenario>,
    built_db: Mutex<Option<Arc<HydroDatabase>>>,
    design_db: Mutex<Option<Arc<HydroDatabase>>>,
}

impl PyScenario {
    fn new(loaded: LoadedScenario) -> Self {
        Self {
            loaded: Arc::new(loaded),
            built_db: Mutex::new(None),
            design_db: Mutex::new(None),
        }
    }

    /// The database built from the hull (what `run`, `hydro` and `model` use), built once.
    pub(crate) fn built_database(&self) -> Result<Arc<HydroDatabase>> {
        let mut slot = self.built_db.lock().unwrap_or_else(|p| p.into_inner());
        if let Some(db) = slot.as_ref() {
            return Ok(db.clone());
        }
        let db = Arc::new(self.loaded.build_database()?);
        *slot = Some(db.clone());
        Ok(db)
    }

    /// The design database: `design.database_file` when given, else the built one.
    pub(crate) fn design_database(&self) -> Result<Arc<HydroDatabase>> {
        let has_file = self
            .loaded
            .file
            .design
            .as_ref()
            .is_some_and(|d| d.database_file.is_some());
        if !has_file {
            return self.built_database();
        }
        let mut slot = self.design_db.lock().unwrap_or_else(|p| p.into_inner());
        if let Some(db) = slot.as_ref() {
            return Ok(db.clone());
        }
        let db = Arc::new(self.loaded.database()?);
        *slot = Some(db.clone());
        Ok(db)
    }

    /// The portable scenario as JSON text.
    pub(crate) fn portable_text(&self) -> String {
        serde_json::to_string(&self.loaded.portable()).expect("a scenario serialises")
    }
}

#[pymethods]
impl PyScenario {
    /// Read the scenario file at `path` and validate every section present (as
    /// `ridecontrol run` and `optimize` do: one scenario format).
    #[staticmethod]
    fn from_path(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        guarded(py, || {
            detached(py, || {
                let loaded = LoadedScenario::from_path(&path)?;
                loaded.validate_sections()?;
                Ok(Self::new(loaded))
            })
        })
    }

    /// Read and validate a scenario from JSON `text`; `origin` names it in messages and
    /// `base_dir` resolves its relative paths.
    #[staticmethod]
    fn from_text(
        py: Python<'_>,
        text: String,
        origin: String,
        base_dir: PathBuf,
    ) -> PyResult<Self> {
        guarded(py, || {
            detached(py, || {
                let loaded = LoadedScenario::from_text(&text, &origin, &base_dir)?;
                loaded.validate_sections()?;
                Ok(Self::new(loaded))
            })
        })
    }

    /// Scenario name.
    #[getter]
    fn name(&self) -> String {
        self.loaded.scenario.name.clone()
    }

    /// Where it was read from (a path, or the origin given with the text).
    #[getter]
    fn origin(&self) -> String {
        self.loaded.origin.clone()
    }

    /// The folder its relative paths are relative to.
    #[getter]
    fn base_dir(&self) -> PathBuf {
        self.loaded.base_dir.clone()
    }

    /// The text as read.
    #[getter]
    fn text(&self) -> String {
        self.loaded.text.clone()
    }

    /// The scenario as one self-contained JSON text (hull inlined, paths absolute).
    #[getter]
    fn portable(&self) -> String {
        self.portable_text()
    }

    /// True when it has the sections `run` needs (sea, actuators, controller, simulation).
    #[getter]
    fn runnable(&self) -> bool {
        self.loaded.is_runnable()
    }

    /// True when it has a `design` section (`evaluate`, `optimize`).
    #[getter]
    fn has_design(&self) -> bool {
        self.loaded.file.design.is_some()
    }

    fn __repr__(&self) -> String {
        format!(
            "Scenario(name={:?}, origin={:?})",
            self.loaded.scenario.name, self.loaded.origin
        )
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let me = slf.get();
        let ctor = py.get_type::<PyScenario>().getattr("from_text")?;
        let args = (
            me.portable_text(),
            me.loaded.origin.clone(),
            me.loaded.base_dir.clone(),
        );
        PyTuple::new(py, [ctor.into_any(), args.into_pyobject(py)?.into_any()])
    }
}

/// The hydrodynamic database built from the hull, as its JSON text (what `ridecontrol hydro`
/// writes).
#[pyfunction]
fn hydro_json(py: Python<'_>, scn: &PyScenario) -> PyResult<String> {
    guarded(py, || {
        detached(py, || {
            let db = scn.built_database()?;
            serde_json::to_string(&*db).map_err(|e| Error::Run(e.to_string()))
        })
    })
}

/// RAOs of the naked hull on a grid: `axis` is `wavelength_over_length`, `omega_rad_s` or
/// `omega_e_rad_s`, `values` its points (finite, > 0, 1 to 2000 of them).
#[pyfunction]
fn rao<'py>(
    py: Python<'py>,
    scn: &PyScenario,
    axis: String,
    values: Vec<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let pts = guarded(py, || {
        let field = axis.as_str();
        if ![
            "default",
            "wavelength_over_length",
            "omega_rad_s",
            "omega_e_rad_s",
        ]
        .contains(&field)
        {
            return Err(Error::input(
                format!("`axis` = {axis:?}: expected default, wavelength_over_length, omega_rad_s or omega_e_rad_s"),
                Some("axis"),
            ));
        }
        if field != "default" && values.is_empty()
            || values.len() > 2000
            || values.iter().any(|v| !(v.is_finite() && *v > 0.0))
        {
            return Err(Error::input(
                format!("`{field}`: expected 1 to 2000 values, each finite and > 0"),
                Some(field),
            ));
        }
        let s = &scn.loaded.scenario;
        let g = s.water.g_m_s2;
        let omegas: Vec<f64> = match field {
            "default" => default_rao_omegas(s.vessel.hull.length_m(), g),
            "omega_rad_s" => values.clone(),
            "omega_e_rad_s" => {
                let mut om = Vec::with_capacity(values.len());
                for &w in &values {
                    match omega_from_encounter(w, s.speed_mps, s.heading_rad, g) {
                        Some(o) => om.push(o),
                        None => {
                            return Err(Error::input(
                                format!(
                                    "`omega_e_rad_s`: {w} rad/s is not reached by any wave at U = {:.3} m/s, heading {:.1} deg (following seas: expected <= g/(4 U cos beta))",
                                    s.speed_mps,
                                    s.heading_rad.to_degrees()
                                ),
                                Some(field),
                            ))
                        }
                    }
                }
                om
            }
            _ => {
                let l = s.vessel.hull.length_m();
                values
                    .iter()
                    .map(|&r| omega_from_wavelength_ratio(r, l, g))
                    .collect()
            }
        };
        let loaded = scn.loaded.clone();
        detached(py, move || {
            // as `ridecontrol rao`: the scenario's method, no zero-speed radiation grid
            let mut input = loaded.scenario.hydro_input();
            input.settings.radiation_frequencies = 0;
            let db = database_at(&input, &omegas)
                .map_err(|e| Error::Run(format!("RAOs of `{}`: {e}", loaded.origin)))?;
            Ok((raos(&db), db.warnings))
        })
    })?;
    let (pts, warnings) = pts;
    let d = PyDict::new(py);
    let col = |f: &dyn Fn(&ridecontrol::hydro::RaoPoint) -> f64| -> Vec<f64> {
        pts.iter().map(f).collect()
    };
    d.set_item(
        "wavelength_over_length",
        PyArray1::from_vec(py, col(&|p| p.wavelength_over_length)),
    )?;
    d.set_item(
        "omega_rad_s",
        PyArray1::from_vec(py, col(&|p| p.omega_rad_s)),
    )?;
    d.set_item(
        "omega_e_rad_s",
        PyArray1::from_vec(py, col(&|p| p.omega_e_rad_s)),
    )?;
    d.set_item(
        "heave_rao_m_per_m",
        PyArray1::from_vec(py, col(&|p| p.heave_amplitude)),
    )?;
    d.set_item(
        "heave_phase_deg",
        PyArray1::from_vec(py, col(&|p| p.heave.arg().to_degrees())),
    )?;
    d.set_item(
        "pitch_rao_per_k",
        PyArray1::from_vec(py, col(&|p| p.pitch_amplitude)),
    )?;
    d.set_item(
        "pitch_phase_bow_up_deg",
        PyArray1::from_vec(py, col(&|p| (-p.pitch).arg().to_degrees())),
    )?;
    let heave: Vec<numpy::Complex64> = pts
        .iter()
        .map(|p| numpy::Complex64::new(p.heave.re, p.heave.im))
        .collect();
    let pitch: Vec<numpy::Complex64> = pts
        .iter()
        .map(|p| numpy::Complex64::new(-p.pitch.re, -p.pitch.im))
        .collect();
    d.set_item("heave_m_per_m", PyArray1::from_vec(py, heave))?;
    d.set_item("pitch_bow_up_rad_per_m", PyArray1::from_vec(py, pitch))?;
    d.set_item("warnings", warnings)?;
    Ok(d)
}

/// The linear plant as the JSON text `ridecontrol model --export` writes.
#[pyfunction]
fn model_json(py: Python<'_>, scn: &PyScenario) -> PyResult<String> {
    guarded(py, || {
        detached(py, || {
            scn.loaded.run_settings(&RunOverrides::default())?;
            let m = model_export(&scn.loaded)?;
            serde_json::to_string(&m).map_err(|e| Error::Run(e.to_string()))
        })
    })
}

/// The time series of a run: every `every`-th step (the log's decimation), pitch and
/// moments bow-up positive as in the log, angles in degrees.
struct Series {
    every: u64,
    names: Vec<String>,
    columns: Vec<Vec<f64>>,
}

const MOTION: [&str; 15] = [
    "t_s",
    "heave_m",
    "heave_vel_mps",
    "heave_acc_mps2",
    "pitch_deg",
    "pitch_rate_dps",
    "pitch_acc_dps2",
    "accel_bow_mps2",
    "accel_cg_mps2",
    "accel_stern_mps2",
    "elevation_bow_m",
    "elevation_cg_m",
    "elevation_stern_m",
    "wave_force_n",
    "wave_pitch_moment_nm",
];
const ACTUATOR: [&str; 5] = [
    "command_deg",
    "actual_deg",
    "rate_dps",
    "alpha_eff_deg",
    "force_n",
];

impl Series {
    fn new(every: u64, actuators: &[String], capacity: usize) -> Self {
        let mut names: Vec<String> = MOTION.iter().map(|s| s.to_string()).collect();
        for a in actuators {
            names.extend(ACTUATOR.iter().map(|f| format!("{a}_{f}")));
        }
        let columns = names.iter().map(|_| Vec::with_capacity(capacity)).collect();
        Self {
            every,
            names,
            columns,
        }
    }
}

impl Observer for Series {
    fn detail(&self) -> SampleDetail {
        SampleDetail::Full
    }
    fn record(&mut self, s: &Sample) -> std::result::Result<(), ObserverError> {
        if !s.step.is_multiple_of(self.every) {
            return Ok(());
        }
        let d = f64::to_degrees;
        let motion = [
            s.t_s,
            s.heave_m,
            s.heave_vel_mps,
            s.heave_acc_mps2,
            -d(s.pitch_rad),
            -d(s.pitch_rate_rad_s),
            -d(s.pitch_acc_rad_s2),
            s.accel_bow_mps2,
            s.accel_cg_mps2,
            s.accel_stern_mps2,
            s.wave_bow_m,
            s.wave_cg_m,
            s.wave_stern_m,
            s.wave_force_n,
            -s.wave_moment_nm,
        ];
        let mut k = 0;
        for v in motion {
            self.columns[k].push(v);
            k += 1;
        }
        for a in &s.actuators {
            for v in [
                d(a.command_rad),
                d(a.actual_rad),
                d(a.rate_rad_s),
                d(a.alpha_eff_rad),
                a.force_n,
            ] {
                if let Some(c) = self.columns.get_mut(k) {
                    c.push(v);
                }
                k += 1;
            }
        }
        Ok(())
    }
}

/// What a run gives back.
struct RunOutcome {
    summary: String,
    series: Series,
}

/// Run the closed loop of `scn` as `ridecontrol run` does (same set-up, observers and
/// summary), with an MCAP log at `log` when given. Returns the `--json` summary text and the
/// time series.
#[pyfunction]
#[pyo3(signature = (scn, duration_s=None, seed=None, log_every=None, log=None, force=false))]
fn run<'py>(
    py: Python<'py>,
    scn: &PyScenario,
    duration_s: Option<f64>,
    seed: Option<u64>,
    log_every: Option<u64>,
    log: Option<PathBuf>,
    force: bool,
) -> PyResult<(String, Bound<'py, PyDict>)> {
    let out = guarded(py, || {
        detached(py, || {
            let overrides = RunOverrides {
                duration_s,
                seed,
                log_every,
            };
            scn.loaded.run_settings(&overrides)?;
            let db = (*scn.built_database()?).clone();
            let prepared = ScenarioRun::with_database((*scn.loaded).clone(), &overrides, db, true)?;
            run_prepared(prepared, log.as_deref(), force)
        })
    })?;
    let d = PyDict::new(py);
    for (name, col) in out.series.names.into_iter().zip(out.series.columns) {
        d.set_item(name, PyArray1::from_vec(py, col))?;
    }
    Ok((out.summary, d))
}

fn run_prepared(prepared: ScenarioRun, log: Option<&Path>, force: bool) -> Result<RunOutcome> {
    let mut metrics = prepared.metrics();
    let mut logger: Option<McapLogger<LogFile>> = match log {
        Some(out) => Some(
            prepared
                .create_logger(out, force, Some(crate::BUILD_COMMIT.to_string()))
                .map_err(|e| Error::input(format!("cannot start the log: {e}"), Some("log")))?,
        ),
        None => None,
    };
    let names: Vec<String> = prepared
        .settings
        .actuators
        .infos()
        .iter()
        .map(|a| a.name.clone())
        .collect();
    let every = prepared.settings.log_every;
    let cap = (prepared.sim.n_steps() / every + 1) as usize;
    let mut series = Series::new(every, &names, cap);
    let ScenarioRun {
        loaded,
        settings,
        mut sim,
        mut hook,
        ..
    } = prepared;
    // metrics first, then the log, then the series (the CLI's order: metrics, log, progress)
    let result = match logger.as_mut() {
        Some(l) => {
            let mut inner = Tee {
                first: l,
                second: &mut series,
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
                second: &mut series,
            };
            sim.run_with(&mut hook, &mut tee)
        }
    };
    let summary = metrics.summary();
    let mut map = metrics_map(&summary);
    let steps = sim.n_steps();
    let mut log_path = None;
    if let Some(mut l) = logger {
        let closed = l
            .close(&map)
            .map_err(|e| Error::Run(format!("closing the log failed: {e}")))?;
        log_path = Some(closed.sink.path().to_path_buf());
    }
    if let Err(e) = result {
        let mut msg = ridecontrol::scenario::session::failure_message(&loaded.origin, &sim, &e);
        if let Some(p) = &log_path {
            msg.push_str(&format!(
                "; log with the failure recorded: `{}`",
                p.display()
            ));
        }
        return Err(Error::Run(msg));
    }
    map.insert("steps".into(), steps as f64);
    let obj = summary_json(
        &loaded.scenario.name,
        settings.seed,
        &map,
        steps,
        log_path.as_deref(),
        sim.plant().n_states(),
    );
    Ok(RunOutcome {
        summary: obj.to_string(),
        series,
    })
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyScenario>()?;
    m.add_function(wrap_pyfunction!(hydro_json, m)?)?;
    m.add_function(wrap_pyfunction!(rao, m)?)?;
    m.add_function(wrap_pyfunction!(model_json, m)?)?;
    m.add_function(wrap_pyfunction!(run, m)?)?;
    Ok(())
}
