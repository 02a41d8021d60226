//! Design studies: the design problem `ridecontrol optimize` solves, as a picklable callable
//! ([`Study`]) that evaluates batches of designs wherever it is called (this process, a
//! process pool, a Dask worker), and NSGA-II driven from here with each generation's
//! evaluations sent through any `map`.
//!
//! A study travels as its spec (the portable scenario, hull inlined, and the problem options)
//! and the scenario's hydrodynamic database, both JSON text (exact: floats round-trip), under
//! a key, the SHA-256 of both. A process builds the problem of a key once and keeps it
//! ([`prepared`]); later batches, and later copies of the same study, reuse it.

use crate::scenario::PyScenario;
use crate::{detached, guarded, unwind, Error, Result};
use pyo3::prelude::*;
use pyo3::types::{PyList, PyTuple};
use rayon::prelude::*;
use ridecontrol::design::report::study_outputs;
use ridecontrol::design::setup::{DesignSetup, SetupError};
use ridecontrol::design::{AnyEvaluator, DesignError, EvaluatorChoice, RideControlProblem};
use ridecontrol::hydro::HydroDatabase;
use ridecontrol::optim::{
    evaluate_point, outcome_record, BatchEvaluator, Evaluation, GenerationReport, Nsga2,
    Nsga2Config, ObserverAction, OptimError, PointOutcome, Problem,
};
use ridecontrol::scenario::load::LoadedScenario;
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Instant;

impl From<SetupError> for Error {
    fn from(e: SetupError) -> Self {
        let field = match &e {
            SetupError::Design {
                error: DesignError::Input(i),
                ..
            } => Some(i.field.clone()),
            _ => None,
        };
        match e {
            SetupError::Load(l) => l.into(),
            e if e.is_input() => Error::input(e.to_string(), field.as_deref()),
            e => Error::Run(e.to_string()),
        }
    }
}

impl From<OptimError> for Error {
    fn from(e: OptimError) -> Self {
        match e {
            OptimError::Invalid(i) => Error::input(
                format!("invalid optimiser input: {i}"),
                Some(i.field.as_str()),
            ),
            other => Error::Run(other.to_string()),
        }
    }
}

/// What defines a study's problem, besides the database.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Spec {
    /// The portable scenario (hull inlined, paths absolute).
    scenario: serde_json::Value,
    /// Its origin, for messages.
    origin: String,
    /// Bounds overrides (the CLI's `--lt-m`, `--at-m2`, `--af-m2`).
    lt_m: Option<(f64, f64)>,
    at_m2: Option<(f64, f64)>,
    af_m2: Option<(f64, f64)>,
    /// Optimise the rate gains too (`None`: the scenario's `design.co_design`).
    co_design: Option<bool>,
    /// `time-domain`, `frequency-domain` or the scenario's default.
    evaluator: Option<String>,
}

/// A built problem, shared by every copy of its study in this process.
pub(crate) struct Prepared {
    key: String,
    setup: DesignSetup,
    problem: RideControlProblem<AnyEvaluator>,
    setup_s: f64,
}

/// Problems built in this process, newest last (a few scenarios at once at most).
static CACHE: Mutex<Vec<Arc<Prepared>>> = Mutex::new(Vec::new());
/// How many problems this process has built.
static BUILDS: AtomicUsize = AtomicUsize::new(0);
const CACHE_SIZE: usize = 4;

fn choice(name: Option<&str>) -> Result<Option<EvaluatorChoice>> {
    match name {
        None => Ok(None),
        Some("time-domain") => Ok(Some(EvaluatorChoice::TimeDomain)),
        Some("frequency-domain") => Ok(Some(EvaluatorChoice::FrequencyDomain)),
        Some(other) => Err(Error::input(
            format!("`evaluator` = {other}: expected time-domain or frequency-domain"),
            Some("evaluator"),
        )),
    }
}

fn build(key: &str, spec: &Spec, db: HydroDatabase) -> Result<Prepared> {
    let t0 = Instant::now();
    let text = serde_json::to_string(&spec.scenario).map_err(|e| Error::Run(e.to_string()))?;
    let loaded = LoadedScenario::from_text(&text, &spec.origin, Path::new("."))?;
    let setup = DesignSetup::with_database(loaded, db)?;
    // the bounds of `optimize`: the scenario's, with its gain-bound rule applied
    let mut bounds = setup.bounds()?;
    if let Some(b) = spec.lt_m {
        bounds.l_t_m = b;
    }
    if let Some(b) = spec.at_m2 {
        bounds.at_m2 = b;
    }
    if let Some(b) = spec.af_m2 {
        bounds.af_m2 = b;
    }
    let co_design = spec.co_design.unwrap_or(setup.section.co_design);
    let problem = setup.problem(bounds, co_design, choice(spec.evaluator.as_deref())?)?;
    BUILDS.fetch_add(1, Ordering::Relaxed);
    Ok(Prepared {
        key: key.to_string(),
        setup,
        problem,
        setup_s: t0.elapsed().as_secs_f64(),
    })
}

/// The problem of `key`, from this process's cache or built from `spec` and `db` (JSON).
fn prepared(key: &str, spec: &str, db: &str) -> Result<(Arc<Prepared>, bool)> {
    {
        let cache = CACHE.lock().unwrap_or_else(|p| p.into_inner());
        if let Some(p) = cache.iter().find(|p| p.key == key) {
            return Ok((p.clone(), false));
        }
    }
    let spec: Spec = serde_json::from_str(spec)
        .map_err(|e| Error::Run(format!("not a study specification: {e}")))?;
    let db: HydroDatabase = serde_json::from_str(db)
        .map_err(|e| Error::Run(format!("not a hydrodynamic database: {e}")))?;
    let p = Arc::new(build(key, &spec, db)?);
    let mut cache = CACHE.lock().unwrap_or_else(|p| p.into_inner());
    if let Some(q) = cache.iter().find(|q| q.key == key) {
        return Ok((q.clone(), false));
    }
    if cache.len() >= CACHE_SIZE {
        cache.remove(0);
    }
    cache.push(p.clone());
    Ok((p, true))
}

fn key_of(spec: &str, db: &str) -> String {
    let mut h = Sha256::new();
    h.update(spec.as_bytes());
    h.update([0u8]);
    h.update(db.as_bytes());
    h.finalize().iter().map(|b| format!("{b:02x}")).collect()
}

/// The design problem of a scenario as a picklable callable: `study(points)` evaluates a
/// batch of decision vectors and returns one outcome per point, in order: `("ok", f, g)`,
/// `("error", message)` or `("panic", message)`, exactly what `ridecontrol optimize`'s
/// driver gets for those points.
#[pyclass(frozen, module = "ridecontrol._ridecontrol", name = "Study")]
pub struct Study {
    key: String,
    spec: String,
    db: String,
}

impl Study {
    fn problem(&self) -> Result<Arc<Prepared>> {
        Ok(prepared(&self.key, &self.spec, &self.db)?.0)
    }
}

fn outcome_to_py<'py>(py: Python<'py>, o: PointOutcome) -> PyResult<Bound<'py, PyTuple>> {
    match o {
        PointOutcome::Evaluated(e) => (
            "ok",
            PyList::new(py, e.objectives)?,
            PyList::new(py, e.constraints)?,
        )
            .into_pyobject(py),
        PointOutcome::Error(m) => ("error", m, py.None()).into_pyobject(py),
        PointOutcome::Panic(m) => ("panic", m, py.None()).into_pyobject(py),
    }
}

fn outcome_from_py(o: &Bound<'_, PyAny>) -> PyResult<PointOutcome> {
    let (tag, a, b): (String, Bound<'_, PyAny>, Bound<'_, PyAny>) = o.extract()?;
    Ok(match tag.as_str() {
        "ok" => PointOutcome::Evaluated(Evaluation {
            objectives: a.extract()?,
            constraints: b.extract()?,
        }),
        "error" => PointOutcome::Error(a.extract()?),
        "panic" => PointOutcome::Panic(a.extract()?),
        other => {
            return Err(pyo3::exceptions::PyValueError::new_err(format!(
                "not a study outcome: tag {other:?}"
            )))
        }
    })
}

#[pymethods]
impl Study {
    /// A study from its spec and database (JSON text), as pickled; `key` is their hash
    /// (computed when not given).
    #[new]
    #[pyo3(signature = (spec, db, key=None))]
    fn new(spec: String, db: String, key: Option<String>) -> Self {
        let key = key.unwrap_or_else(|| key_of(&spec, &db));
        Self { key, spec, db }
    }

    /// The study of scenario `scn` with the options of `ridecontrol optimize` (bounds
    /// overrides, co-design, evaluator); the problem is built here once, which validates it.
    #[staticmethod]
    #[pyo3(signature = (scn, lt_m=None, at_m2=None, af_m2=None, co_design=None, evaluator=None))]
    fn create(
        py: Python<'_>,
        scn: &PyScenario,
        lt_m: Option<(f64, f64)>,
        at_m2: Option<(f64, f64)>,
        af_m2: Option<(f64, f64)>,
        co_design: Option<bool>,
        evaluator: Option<String>,
    ) -> PyResult<Self> {
        guarded(py, || {
            detached(py, || {
                choice(evaluator.as_deref())?;
                // the checks and messages of `optimize`, before the database is built
                DesignSetup::design_section(&scn.loaded)?;
                let db = scn.design_database()?;
                let spec = Spec {
                    scenario: scn.loaded.portable(),
                    origin: scn.loaded.origin.clone(),
                    lt_m,
                    at_m2,
                    af_m2,
                    co_design,
                    evaluator,
                };
                let spec = serde_json::to_string(&spec).map_err(|e| Error::Run(e.to_string()))?;
                let db = serde_json::to_string(&*db).map_err(|e| Error::Run(e.to_string()))?;
                let study = Self::new(spec, db, None);
                study.problem()?;
                Ok(study)
            })
        })
    }

    /// Evaluate a batch of decision vectors (GIL released): one outcome tuple per point.
    fn __call__<'py>(
        &self,
        py: Python<'py>,
        points: Vec<Vec<f64>>,
    ) -> PyResult<Vec<Bound<'py, PyTuple>>> {
        let outcomes = guarded(py, || {
            detached(py, || {
                let p = self.problem()?;
                let names = p.problem.variable_names();
                for (i, x) in points.iter().enumerate() {
                    if x.len() != names.len() {
                        return Err(Error::input(
                            format!(
                                "`points[{i}]` has {} values: expected {} ({})",
                                x.len(),
                                names.len(),
                                names.join(", ")
                            ),
                            Some(&format!("points[{i}]")),
                        ));
                    }
                }
                Ok(points
                    .iter()
                    .map(|x| evaluate_point(&p.problem, x))
                    .collect::<Vec<_>>())
            })
        })?;
        outcomes.into_iter().map(|o| outcome_to_py(py, o)).collect()
    }

    /// Build (or find) the problem in this process; returns `(set-up seconds, built now)`.
    fn prepare(&self, py: Python<'_>) -> PyResult<(f64, bool)> {
        guarded(py, || {
            detached(py, || {
                let (p, built) = prepared(&self.key, &self.spec, &self.db)?;
                Ok((p.setup_s, built))
            })
        })
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let me = slf.get();
        let args = (me.spec.clone(), me.db.clone(), me.key.clone()).into_pyobject(py)?;
        PyTuple::new(py, [py.get_type::<Study>().into_any(), args.into_any()])
    }

    /// SHA-256 of the spec and database: the key the workers cache the problem under.
    #[getter]
    fn key(&self) -> String {
        self.key.clone()
    }

    /// Size of what is sent to a worker (spec and database JSON) \[bytes\].
    #[getter]
    fn nbytes(&self) -> usize {
        self.spec.len() + self.db.len()
    }

    /// Names of the decision variables.
    #[getter]
    fn variables(&self, py: Python<'_>) -> PyResult<Vec<String>> {
        guarded(py, || Ok(self.problem()?.problem.variable_names()))
    }

    /// Names of the objectives.
    #[getter]
    fn objectives(&self, py: Python<'_>) -> PyResult<Vec<String>> {
        guarded(py, || {
            Ok(self
                .problem()?
                .problem
                .objectives()
                .iter()
                .map(|o| o.name().to_string())
                .collect())
        })
    }

    /// Names of the constraints (`g <= 0` satisfied).
    #[getter]
    fn constraints(&self, py: Python<'_>) -> PyResult<Vec<String>> {
        guarded(py, || Ok(self.problem()?.problem.constraint_names()))
    }

    /// Bounds `(lo, hi)` of each decision variable.
    #[getter]
    fn bounds(&self, py: Python<'_>) -> PyResult<Vec<(f64, f64)>> {
        guarded(py, || Ok(self.problem()?.problem.bounds()))
    }

    /// `time-domain` or `frequency-domain`.
    #[getter]
    fn evaluator(&self, py: Python<'_>) -> PyResult<&'static str> {
        guarded(py, || {
            Ok(self.problem()?.problem.evaluator().choice().name())
        })
    }

    fn __repr__(&self) -> String {
        format!("Study(key={:?}, nbytes={})", &self.key[..12], self.nbytes())
    }
}

/// The problems built in this process: `(number built, keys cached)`.
#[pyfunction]
fn cache_info() -> (usize, Vec<String>) {
    let cache = CACHE.lock().unwrap_or_else(|p| p.into_inner());
    (
        BUILDS.load(Ordering::Relaxed),
        cache.iter().map(|p| p.key.clone()).collect(),
    )
}

/// Split `n` items into `ceil(n / size)` consecutive runs whose lengths differ by one at
/// most: `[start, end)` of each.
fn split_even(n: usize, size: usize) -> Vec<(usize, usize)> {
    if n == 0 {
        return Vec::new();
    }
    let tasks = n.div_ceil(size.max(1));
    let (q, r) = (n / tasks, n % tasks);
    let mut out = Vec::with_capacity(tasks);
    let mut start = 0;
    for t in 0..tasks {
        let len = q + usize::from(t < r);
        out.push((start, start + len));
        start += len;
    }
    out
}

/// Sends a generation's points through a Python `map(study, batches)` and reads back the
/// outcomes in order; keeps the Python exception of a failure to raise it after the run.
struct MapBatch {
    map: Py<PyAny>,
    study: Py<Study>,
    batch_size: usize,
    error: Option<PyErr>,
    calls: usize,
    tasks: usize,
}

impl MapBatch {
    fn evaluate(&mut self, points: &[&[f64]]) -> std::result::Result<Vec<PointOutcome>, String> {
        let runs = split_even(points.len(), self.batch_size);
        self.calls += 1;
        self.tasks += runs.len();
        let r = Python::attach(|py| -> PyResult<Vec<PointOutcome>> {
            let batches = PyList::empty(py);
            for &(a, b) in &runs {
                let batch = PyList::empty(py);
                for x in &points[a..b] {
                    batch.append(PyList::new(py, x.iter())?)?;
                }
                batches.append(batch)?;
            }
            let result = self.map.bind(py).call1((self.study.bind(py), batches))?;
            let mut out = Vec::with_capacity(points.len());
            for (k, item) in result.try_iter()?.enumerate() {
                let item = item?;
                let want = runs.get(k).map_or(0, |(a, b)| b - a);
                let mut got = 0;
                for o in item.try_iter()? {
                    out.push(outcome_from_py(&o?)?);
                    got += 1;
                }
                if got != want {
                    return Err(pyo3::exceptions::PyRuntimeError::new_err(format!(
                        "map returned {got} outcomes for batch {k} of {want} points"
                    )));
                }
            }
            Ok(out)
        });
        r.map_err(|e| {
            let m = Python::attach(|py| {
                let text = e.to_string();
                self.error = Some(e.clone_ref(py));
                text
            });
            format!("map failed: {m}")
        })
    }
}

impl<P: Problem> BatchEvaluator<P> for MapBatch {
    fn evaluate_batch(
        &mut self,
        _problem: &P,
        points: &[&[f64]],
    ) -> std::result::Result<Vec<PointOutcome>, String> {
        self.evaluate(points)
    }
}

fn in_pool<T: Send>(threads: Option<usize>, f: impl FnOnce() -> T + Send) -> Result<T> {
    match threads {
        Some(0) => Err(Error::input(
            "`threads` = 0: expected >= 1",
            Some("threads"),
        )),
        Some(n) => Ok(rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .map_err(|e| Error::Run(e.to_string()))?
            .install(f)),
        None => Ok(f()),
    }
}

fn check_designs(p: &RideControlProblem<AnyEvaluator>, designs: &[Vec<f64>]) -> Result<()> {
    let names = p.variable_names();
    let bounds = p.bounds();
    for (i, x) in designs.iter().enumerate() {
        if x.len() != names.len() {
            return Err(Error::input(
                format!(
                    "`designs[{i}]` has {} values: expected {} ({})",
                    x.len(),
                    names.len(),
                    names.join(", ")
                ),
                Some(&format!("designs[{i}]")),
            ));
        }
        for (k, (&v, &(lo, hi))) in x.iter().zip(&bounds).enumerate() {
            if !(v.is_finite() && lo <= v && v <= hi) {
                return Err(Error::input(
                    format!(
                        "`designs[{i}][{k}]` ({}) = {v}: expected a number in the design bounds [{lo}, {hi}]",
                        names[k]
                    ),
                    Some(&format!("designs[{i}][{k}]")),
                ));
            }
        }
    }
    Ok(())
}

/// Objectives and constraints of `designs` (decision vectors) as the archive records of
/// `ridecontrol optimize` (JSON text), evaluated here (rayon, `threads`) or through `map`
/// in batches of `batch_size`.
#[pyfunction]
#[pyo3(signature = (study, designs, map=None, batch_size=1, threads=None))]
fn evaluate(
    py: Python<'_>,
    study: Py<Study>,
    designs: Vec<Vec<f64>>,
    map: Option<Py<PyAny>>,
    batch_size: usize,
    threads: Option<usize>,
) -> PyResult<String> {
    let s = study.get();
    let p = guarded(py, || s.problem())?;
    guarded(py, || check_designs(&p.problem, &designs))?;
    let outcomes: Vec<PointOutcome> = match map {
        Some(map) => {
            let mut mb = MapBatch {
                map,
                study: study.clone_ref(py),
                batch_size,
                error: None,
                calls: 0,
                tasks: 0,
            };
            let refs: Vec<&[f64]> = designs.iter().map(|x| x.as_slice()).collect();
            match mb.evaluate(&refs) {
                Ok(o) => o,
                Err(m) => return Err(mb.error.take().unwrap_or_else(|| Error::Run(m).into_py(py))),
            }
        }
        None => guarded(py, || {
            detached(py, || {
                in_pool(threads, || {
                    designs
                        .par_iter()
                        .map(|x| evaluate_point(&p.problem, x))
                        .collect()
                })
            })
        })?,
    };
    let (n_obj, n_con) = (p.problem.num_objectives(), p.problem.num_constraints());
    let records: Vec<_> = outcomes
        .into_iter()
        .zip(&designs)
        .enumerate()
        .map(|(i, (o, x))| outcome_record(o, x, n_obj, n_con, 0, i))
        .collect();
    guarded(py, || {
        serde_json::to_string(&records).map_err(|e| Error::Run(e.to_string()))
    })
}

fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let mut name = path
        .file_name()
        .map(|n| n.to_os_string())
        .unwrap_or_default();
    name.push(format!(".part{}", std::process::id()));
    let tmp = path.with_file_name(name);
    let r = std::fs::write(&tmp, bytes).and_then(|_| std::fs::rename(&tmp, path));
    if let Err(e) = r {
        let _ = std::fs::remove_file(&tmp);
        return Err(Error::Run(format!(
            "cannot write `{}`: {e}",
            path.display()
        )));
    }
    Ok(())
}

fn write_json<T: Serialize>(path: &Path, v: &T) -> Result<()> {
    let mut text = serde_json::to_string_pretty(v).map_err(|e| Error::Run(e.to_string()))?;
    text.push('\n');
    write_atomic(path, text.as_bytes())
}

/// Everything a finished (or stopped) optimisation hands back, as JSON text.
#[derive(Serialize)]
struct OptimizeOutput<'a> {
    pareto: &'a ridecontrol::design::report::ParetoFile,
    archive: &'a [ridecontrol::optim::Record],
    population: &'a [ridecontrol::optim::Individual],
    evaluations: usize,
    cache_hits: usize,
    generations: usize,
    completed: bool,
    recommended_scenario: Option<serde_json::Value>,
    wall_s: f64,
    map_calls: usize,
    map_tasks: usize,
    batch_size: Option<usize>,
}

/// NSGA-II on the study's problem, configured as `ridecontrol optimize` configures it (same
/// seed, population, generations, coding, checkpoint after every generation in
/// `out_dir/checkpoint.json`), evaluating each generation here (rayon, `threads`) or
/// through `map(study, batches)`; writes the CLI's outputs into `out_dir` when given.
#[pyfunction]
#[pyo3(signature = (scn, study, pop, generations, seed, map=None, batch_size=1, binary=false, out_dir=None, resume=false, threads=None, progress=None))]
#[allow(clippy::too_many_arguments)]
fn optimize(
    py: Python<'_>,
    scn: &PyScenario,
    study: Py<Study>,
    pop: usize,
    generations: Option<usize>,
    seed: u64,
    map: Option<Py<PyAny>>,
    batch_size: usize,
    binary: bool,
    out_dir: Option<PathBuf>,
    resume: bool,
    threads: Option<usize>,
    progress: Option<Py<PyAny>>,
) -> PyResult<String> {
    let s = study.get();
    let p = guarded(py, || s.problem())?;
    let problem = &p.problem;
    let mut batch = map.map(|map| MapBatch {
        map,
        study: study.clone_ref(py),
        batch_size,
        error: None,
        calls: 0,
        tasks: 0,
    });
    let with_map = batch.is_some();
    let mut callback_error: Option<PyErr> = None;
    let ckpt = out_dir.as_ref().map(|d| d.join("checkpoint.json"));
    let driver = guarded(py, || {
        if threads == Some(0) {
            return Err(Error::input(
                "`threads` = 0: expected >= 1",
                Some("threads"),
            ));
        }
        if resume {
            let ckpt = ckpt.as_ref().ok_or_else(|| {
                Error::input(
                    "`resume`: expected an `out_dir` with a checkpoint",
                    Some("out_dir"),
                )
            })?;
            if !ckpt.exists() {
                return Err(Error::input(
                    format!("`resume`: no checkpoint `{}`", ckpt.display()),
                    Some("out_dir"),
                ));
            }
            let d = Nsga2::resume(problem, ckpt).map_err(|e| {
                Error::input(
                    format!(
                        "`resume` from `{}` (another scenario or settings?): {e}",
                        ckpt.display()
                    ),
                    Some("out_dir"),
                )
            })?;
            Ok(match generations {
                Some(g) => d.with_generations(g)?,
                None => d,
            })
        } else {
            if let Some(c) = &ckpt {
                if c.exists() {
                    return Err(Error::input(
                        format!(
                            "`{}` already holds a run (checkpoint.json): use resume=True or another out_dir",
                            c.parent().unwrap_or(Path::new(".")).display()
                        ),
                        Some("out_dir"),
                    ));
                }
            }
            let g = generations.unwrap_or(500);
            let config = if binary {
                Nsga2Config::paper_variant(pop, g, seed)
            } else {
                Nsga2Config::new(pop, g, seed)
            };
            let d = Nsga2::new(problem, config)?;
            Ok(match (&out_dir, &ckpt) {
                (Some(dir), Some(c)) => {
                    std::fs::create_dir_all(dir).map_err(|e| {
                        Error::input(
                            format!("cannot create `{}`: {e}", dir.display()),
                            Some("out_dir"),
                        )
                    })?;
                    d.with_checkpoint(c)
                }
                _ => d,
            })
        }
    })?;
    let config = driver.config().clone();
    let start_gen = driver.generations_done();
    let driver = match batch.as_mut() {
        Some(b) => driver.with_batch_evaluator(b),
        None => driver,
    };
    let start = Instant::now();
    let result = {
        let progress = progress.as_ref();
        let callback_error = &mut callback_error;
        let mut observer = |r: &GenerationReport<'_>| -> ObserverAction {
            Python::attach(|py| {
                let step = || -> PyResult<bool> {
                    py.check_signals()?;
                    if let Some(cb) = progress {
                        let info = pyo3::types::PyDict::new(py);
                        info.set_item("generation", r.generation)?;
                        info.set_item("generations", r.generations)?;
                        info.set_item("evaluations", r.evaluations)?;
                        info.set_item("cache_hits", r.cache_hits)?;
                        info.set_item("feasible", r.feasible)?;
                        info.set_item("front", r.front.len())?;
                        info.set_item("elapsed_s", r.elapsed_s)?;
                        let go = cb.bind(py).call1((info,))?;
                        if !go.is_none() && !go.is_truthy()? {
                            return Ok(false);
                        }
                    }
                    Ok(true)
                };
                match step() {
                    Ok(true) => ObserverAction::Continue,
                    Ok(false) => ObserverAction::Stop,
                    Err(e) => {
                        *callback_error = Some(e);
                        ObserverAction::Stop
                    }
                }
            })
        };
        py.detach(|| unwind(|| in_pool(threads, || driver.run(&mut observer))))
    };
    let wall_s = start.elapsed().as_secs_f64();
    if let Some(e) = callback_error {
        return Err(e);
    }
    let result = match result {
        Ok(Ok(r)) => r,
        Ok(Err(OptimError::Batch(m))) => {
            return Err(batch
                .as_mut()
                .and_then(|b| b.error.take())
                .unwrap_or_else(|| {
                    Error::Run(format!("batch evaluation failed: {m}")).into_py(py)
                }))
        }
        Ok(Err(e)) => return Err(Error::from(e).into_py(py)),
        Err(e) => return Err(e.into_py(py)),
    };
    let _ = start_gen;
    let completed = result.generations >= config.generations;
    guarded(py, || {
        let out = study_outputs(
            p.setup.name(),
            problem.evaluator().choice().name(),
            p.setup.scale_name(),
            problem,
            &config,
            &result,
        )
        .map_err(Error::Run)?;
        // the recommended scenario from the scenario as read (as the CLI writes it)
        let recommended_scenario = match out.recommended {
            Some(k) if completed => {
                let d = problem.design(&result.archive[out.pareto_indices[k]].x);
                let setup = DesignSetup::with_database((*scn.loaded).clone(), p.setup.db.clone())?;
                Some(setup.scenario_with(
                    &d,
                    "Recommended design of `ridecontrol optimize` (closest to the utopia point).",
                )?)
            }
            _ => None,
        };
        if let (Some(d), true) = (&out_dir, completed) {
            write_json(&d.join("pareto.json"), &out.pareto)?;
            write_atomic(&d.join("pareto.csv"), out.pareto_csv.as_bytes())?;
            write_atomic(&d.join("archive.csv"), out.archive_csv.as_bytes())?;
            if let Some((a, b)) = &out.figures {
                write_atomic(&d.join("pareto.svg"), a.as_bytes())?;
                write_atomic(&d.join("design_space.svg"), b.as_bytes())?;
            }
            if let Some(v) = &out.parallel {
                write_atomic(&d.join("parallel.svg"), v.as_bytes())?;
            }
            if let Some(v) = &recommended_scenario {
                write_json(&d.join("recommended.json"), v)?;
            }
        }
        let o = OptimizeOutput {
            pareto: &out.pareto,
            archive: &result.archive,
            population: &result.population,
            evaluations: result.evaluations,
            cache_hits: result.cache_hits,
            generations: result.generations,
            completed,
            recommended_scenario,
            wall_s,
            map_calls: batch.as_ref().map_or(0, |b| b.calls),
            map_tasks: batch.as_ref().map_or(0, |b| b.tasks),
            batch_size: with_map.then_some(batch_size),
        };
        serde_json::to_string(&o).map_err(|e| Error::Run(e.to_string()))
    })
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Study>()?;
    m.add_function(wrap_pyfunction!(cache_info, m)?)?;
    m.add_function(wrap_pyfunction!(evaluate, m)?)?;
    m.add_function(wrap_pyfunction!(optimize, m)?)?;
    Ok(())
}
