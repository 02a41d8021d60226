//! The NSGA-II driver: configuration, population, archive, checkpoint/resume, observer.

use super::operators::{bit_flip, decode, polynomial_mutation, sbx, two_point_crossover, MAX_BITS};
use super::problem::{validate_bounds, Evaluation, Problem};
use super::sort::{crowding_distance, dominance, non_dominated, non_dominated_sort};
use super::{indicators, OptimError};
use crate::error::InvalidInput;
use crate::rng::Rng;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::borrow::Cow;
use std::cmp::Ordering;
use std::collections::HashMap;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Constraint violation given to a failed or non-finite evaluation: worse than any real one.
pub const FAILED_CV: f64 = f64::MAX;

/// Parameters of the real-coded operators (defaults: pymoo 0.6.2's `NSGA2`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RealParams {
    /// SBX distribution index η_c (pymoo 15; the 2002 paper 20).
    pub eta_c: f64,
    /// Probability that a pair of parents is crossed (0.9).
    pub crossover_prob: f64,
    /// Probability that a variable of a crossed pair is crossed (0.5).
    pub crossover_prob_var: f64,
    /// Probability that the two children of a crossed variable are exchanged (0.5).
    pub exchange_prob: f64,
    /// Polynomial-mutation distribution index η_m (20).
    pub eta_m: f64,
    /// Probability that a child is considered for mutation at all (pymoo 0.9; Deb's code 1).
    pub mutation_prob: f64,
    /// Per-variable mutation probability; `None` = `min(0.5, 1/n)` (pymoo; Deb's 1/n).
    pub mutation_prob_var: Option<f64>,
}

impl Default for RealParams {
    fn default() -> Self {
        Self {
            eta_c: 15.0,
            crossover_prob: 0.9,
            crossover_prob_var: 0.5,
            exchange_prob: 0.5,
            eta_m: 20.0,
            mutation_prob: 0.9,
            mutation_prob_var: None,
        }
    }
}

/// Parameters of the binary coding (Deb's C code binary GA; the paper's variant).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BinaryParams {
    /// Bits per variable (1..=52); x = lo + (hi − lo)·int/(2^bits − 1).
    pub bits: u32,
    /// Probability that a pair is crossed; each variable of a crossed pair gets a two-point
    /// crossover (Zhu & Ma 2020: 0.8).
    pub crossover_prob: f64,
    /// Per-bit flip probability; `None` = 1/(total number of bits), the 2002 paper's 1/l.
    pub mutation_prob_bit: Option<f64>,
}

impl Default for BinaryParams {
    fn default() -> Self {
        Self {
            bits: 30,
            crossover_prob: 0.8,
            mutation_prob_bit: None,
        }
    }
}

/// How variables are represented and varied.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Encoding {
    /// Real coding: bounded SBX and bounded polynomial mutation.
    Real(RealParams),
    /// Binary coding: two-point crossover per variable and bit-flip mutation.
    Binary(BinaryParams),
}

/// How constraints enter selection and survival.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ConstraintHandling {
    /// Deb's feasibility rules (constrained domination), as NSGA-II, its C code and pymoo use
    /// them: feasible members are ranked and crowded, infeasible ones follow by CV.
    FeasibilityFirst,
    /// The penalty fitness of Zhu & Ma (2020), Eq. 16-18: `φ = σ(G)·CV` with
    /// `σ(G) = 0.5 + 1.5·1.275·(G+1)/1.35` growing with the generation index G, and fitness
    /// `F = 1/(1+φ)` (1 for a feasible member).
    ///
    /// The paper does not say how F enters NSGA-II's ranking. Here every member with a valid
    /// evaluation is ranked by Pareto dominance on the penalised objectives `f_i + φ` (an
    /// additive penalty of the same size in every objective: it keeps the ordering of
    /// feasible members, for which φ = 0, and works for objectives of either sign), crowded
    /// on those, and the tournament compares them the same way; there is no feasibility-first
    /// rule. Failed evaluations still come last. This is an interpretation, recorded as such:
    /// use it to replicate the paper, not for design work.
    Penalty,
}

/// Penalty coefficient σ(G) of Zhu & Ma (2020) at generation index `g` (0 = initial).
pub fn penalty_sigma(g: usize) -> f64 {
    0.5 + 1.5 * 1.275 * (g as f64 + 1.0) / 1.35
}

/// NSGA-II configuration. [`Nsga2Config::new`] gives pymoo's defaults.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Nsga2Config {
    /// Population size N (even, ≥ 4); also the number of offspring per generation.
    pub pop_size: usize,
    /// Number of generations including the initial one: evaluations = N·generations.
    pub generations: usize,
    /// Seed of the run's single random stream (recorded in checkpoints and outputs).
    pub seed: u64,
    /// Variable representation and operators.
    pub encoding: Encoding,
    /// Constraint handling.
    pub constraints: ConstraintHandling,
    /// Drop offspring that duplicate a population member or an earlier offspring (distance in
    /// normalised x, max-norm, ≤ `duplicate_tolerance`), re-mating up to 100 times.
    pub eliminate_duplicates: bool,
    /// Tolerance of the duplicate test in normalised x (1e-12).
    pub duplicate_tolerance: f64,
    /// Serve exact repeats of an archived `x` from the archive instead of re-evaluating.
    pub cache: bool,
    /// Evaluate each generation with rayon (in the current thread pool).
    pub parallel: bool,
    /// Reference point (raw objective space) for the hypervolume shown to observers.
    pub reference_point: Option<Vec<f64>>,
}

impl Nsga2Config {
    /// pymoo-like defaults: real coding, feasibility first, duplicates eliminated, cache on.
    pub fn new(pop_size: usize, generations: usize, seed: u64) -> Self {
        Self {
            pop_size,
            generations,
            seed,
            encoding: Encoding::Real(RealParams::default()),
            constraints: ConstraintHandling::FeasibilityFirst,
            eliminate_duplicates: true,
            duplicate_tolerance: 1e-12,
            cache: true,
            parallel: true,
            reference_point: None,
        }
    }

    /// The paper's variant (Zhu & Ma 2020): binary coding, two-point crossover with pair
    /// probability 0.8, bit-flip mutation, penalty fitness. The paper's "mutation 0.1" is
    /// read as a per-variable-string probability, i.e. `0.1/bits` per bit (0.1 per bit would
    /// make the search nearly random); population and generations are the caller's
    /// (the paper: 50 and 500).
    pub fn paper_variant(pop_size: usize, generations: usize, seed: u64) -> Self {
        let bits = 30;
        Self {
            encoding: Encoding::Binary(BinaryParams {
                bits,
                crossover_prob: 0.8,
                mutation_prob_bit: Some(0.1 / bits as f64),
            }),
            constraints: ConstraintHandling::Penalty,
            ..Self::new(pop_size, generations, seed)
        }
    }

    /// Check every value; `n_var`, `n_obj` come from the problem.
    pub fn validate(&self, n_obj: usize) -> Result<(), InvalidInput> {
        if self.pop_size < 4 || !self.pop_size.is_multiple_of(2) {
            return Err(InvalidInput::new(
                "pop_size",
                self.pop_size,
                "an even number ≥ 4 (offspring come in pairs)",
            ));
        }
        if self.generations == 0 {
            return Err(InvalidInput::new("generations", 0, "≥ 1"));
        }
        let prob = |field: &str, v: f64| -> Result<(), InvalidInput> {
            crate::error::in_range(field, v, 0.0, 1.0).map(|_| ())
        };
        match &self.encoding {
            Encoding::Real(p) => {
                crate::error::positive("encoding.real.eta_c", p.eta_c)?;
                crate::error::positive("encoding.real.eta_m", p.eta_m)?;
                prob("encoding.real.crossover_prob", p.crossover_prob)?;
                prob("encoding.real.crossover_prob_var", p.crossover_prob_var)?;
                prob("encoding.real.exchange_prob", p.exchange_prob)?;
                prob("encoding.real.mutation_prob", p.mutation_prob)?;
                if let Some(v) = p.mutation_prob_var {
                    prob("encoding.real.mutation_prob_var", v)?;
                }
            }
            Encoding::Binary(p) => {
                if p.bits == 0 || p.bits > MAX_BITS {
                    return Err(InvalidInput::new(
                        "encoding.binary.bits",
                        p.bits,
                        format!("1..={MAX_BITS}"),
                    ));
                }
                prob("encoding.binary.crossover_prob", p.crossover_prob)?;
                if let Some(v) = p.mutation_prob_bit {
                    prob("encoding.binary.mutation_prob_bit", v)?;
                }
            }
        }
        if !(self.duplicate_tolerance.is_finite() && self.duplicate_tolerance >= 0.0) {
            return Err(InvalidInput::new(
                "duplicate_tolerance",
                self.duplicate_tolerance,
                "a finite number ≥ 0",
            ));
        }
        if let Some(r) = &self.reference_point {
            if r.len() != n_obj || r.iter().any(|v| !v.is_finite()) {
                return Err(InvalidInput::new(
                    "reference_point",
                    format!("{r:?}"),
                    format!("{n_obj} finite values (one per objective)"),
                ));
            }
        }
        Ok(())
    }
}

/// Outcome of one evaluation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    /// Finite objectives and constraints of the right lengths.
    Ok,
    /// The problem returned an error or values of the wrong length.
    Error,
    /// An objective or constraint was NaN or infinite.
    NonFinite,
    /// The evaluation panicked.
    Panic,
}

/// One entry of the archive of every evaluation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Record {
    /// Generation index (0 = initial population).
    pub generation: usize,
    /// Index within the generation's batch.
    pub index: usize,
    /// The point.
    pub x: Vec<f64>,
    /// Objectives (all `f64::MAX` if the evaluation failed).
    pub f: Vec<f64>,
    /// Constraint values `g ≤ 0` (empty if the evaluation failed).
    pub g: Vec<f64>,
    /// Constraint violation Σ max(0, g) ([`FAILED_CV`] if the evaluation failed).
    pub cv: f64,
    /// Outcome.
    pub status: Status,
    /// Error text of a failed evaluation.
    pub message: Option<String>,
}

/// A member of the population.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Individual {
    /// Decision variables.
    pub x: Vec<f64>,
    /// Binary genes, one per variable (empty for real coding).
    pub genes: Vec<u64>,
    /// Objectives.
    pub f: Vec<f64>,
    /// Constraint values.
    pub g: Vec<f64>,
    /// Constraint violation (0 = feasible).
    pub cv: f64,
    /// Outcome of its evaluation.
    pub status: Status,
    /// Front index from the last survival (0 = first front; infeasible members follow).
    pub rank: usize,
    /// Crowding distance from the last survival (∞ serialised as `null`).
    #[serde(with = "inf_as_null")]
    pub crowding: f64,
    /// Index of its evaluation in the archive.
    pub record: usize,
}

impl Individual {
    /// Feasible with a valid evaluation.
    pub fn is_feasible(&self) -> bool {
        self.status == Status::Ok && self.cv <= 0.0
    }
}

mod inf_as_null {
    use serde::{Deserialize, Deserializer, Serializer};

    pub fn serialize<S: Serializer>(v: &f64, s: S) -> Result<S::Ok, S::Error> {
        if v.is_finite() {
            s.serialize_some(v)
        } else {
            s.serialize_none()
        }
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
        Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::INFINITY))
    }
}

/// What an observer wants after a generation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ObserverAction {
    /// Go on.
    Continue,
    /// Stop after this generation (the checkpoint is written first; resume continues).
    Stop,
}

/// What an observer sees after each generation.
#[derive(Debug)]
pub struct GenerationReport<'a> {
    /// Generations completed, including the initial one (1 after initialisation).
    pub generation: usize,
    /// Target number of generations.
    pub generations: usize,
    /// Evaluator calls so far.
    pub evaluations: usize,
    /// Evaluations served from the cache so far.
    pub cache_hits: usize,
    /// Number of feasible members of the population.
    pub feasible: usize,
    /// The population after survival.
    pub population: &'a [Individual],
    /// Feasible non-dominated members of the population.
    pub front: Vec<&'a Individual>,
    /// Hypervolume of `front` w.r.t. the configured reference point, if any.
    pub hypervolume: Option<f64>,
    /// Wall time since this process started the run, in seconds (not part of the results).
    pub elapsed_s: f64,
}

/// Receives a [`GenerationReport`] after every generation.
pub trait GenerationObserver {
    /// Called after the generation's survival and checkpoint.
    fn on_generation(&mut self, report: &GenerationReport<'_>) -> ObserverAction;
}

/// An observer that does nothing.
#[derive(Debug, Default, Clone, Copy)]
pub struct NullObserver;

impl GenerationObserver for NullObserver {
    fn on_generation(&mut self, _: &GenerationReport<'_>) -> ObserverAction {
        ObserverAction::Continue
    }
}

impl<F: FnMut(&GenerationReport<'_>) -> ObserverAction> GenerationObserver for F {
    fn on_generation(&mut self, report: &GenerationReport<'_>) -> ObserverAction {
        self(report)
    }
}

/// Result of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct Nsga2Result {
    /// Final population.
    pub population: Vec<Individual>,
    /// Feasible non-dominated members of the final population, without duplicates.
    pub front: Vec<Individual>,
    /// Every evaluation, in order.
    pub archive: Vec<Record>,
    /// Evaluator calls.
    pub evaluations: usize,
    /// Evaluations served from the cache.
    pub cache_hits: usize,
    /// Generations completed, including the initial one.
    pub generations: usize,
}

/// Driver state that is checkpointed (with the archive length).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct State {
    generation: usize,
    evaluations: usize,
    cache_hits: usize,
    rng: Rng,
    population: Vec<Individual>,
}

const CHECKPOINT_FORMAT: &str = "ridecontrol-nsga2-checkpoint";
const CHECKPOINT_VERSION: u32 = 1;

/// What a checkpoint records about the problem, to refuse resuming with another one.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct ProblemSignature {
    id: String,
    n_var: usize,
    n_obj: usize,
    n_con: usize,
    bounds: Vec<(f64, f64)>,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Checkpoint {
    format: String,
    version: u32,
    problem: ProblemSignature,
    config: Nsga2Config,
    archive_len: usize,
    state: State,
}

/// A candidate offspring before evaluation.
struct Candidate {
    x: Vec<f64>,
    genes: Vec<u64>,
}

/// The NSGA-II driver for one problem.
///
/// ```
/// use ridecontrol::optim::{benchmarks::Benchmark, Nsga2, Nsga2Config, NullObserver};
/// let zdt1 = Benchmark::by_name("zdt1").unwrap();
/// let result = Nsga2::new(&zdt1, Nsga2Config::new(20, 10, 1))
///     .unwrap()
///     .run(&mut NullObserver)
///     .unwrap();
/// assert_eq!(result.evaluations + result.cache_hits, 200);
/// ```
pub struct Nsga2<'p, P: Problem> {
    problem: &'p P,
    config: Nsga2Config,
    bounds: Vec<(f64, f64)>,
    n_obj: usize,
    n_con: usize,
    state: Option<State>,
    archive: Vec<Record>,
    cache: KeyMap,
    dup_tol: Vec<f64>,
    checkpoint: Option<PathBuf>,
    archive_written: usize,
    batch: Option<&'p mut (dyn BatchEvaluator<P> + Send)>,
}

fn checkpoint_error(path: &Path, message: impl std::fmt::Display) -> OptimError {
    OptimError::Checkpoint {
        path: path.display().to_string(),
        message: message.to_string(),
    }
}

/// The archive side file of a checkpoint: `<checkpoint>.archive.jsonl`.
pub fn archive_path(checkpoint: &Path) -> PathBuf {
    let mut name = checkpoint
        .file_name()
        .map(|n| n.to_os_string())
        .unwrap_or_default();
    name.push(".archive.jsonl");
    checkpoint.with_file_name(name)
}

fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), OptimError> {
    let mut name = path
        .file_name()
        .map(|n| n.to_os_string())
        .unwrap_or_default();
    name.push(format!(".tmp{}", std::process::id()));
    let tmp = path.with_file_name(name);
    let result = (|| {
        let mut file = std::fs::File::create(&tmp)?;
        file.write_all(bytes)?;
        file.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if let Err(e) = result {
        let _ = std::fs::remove_file(&tmp);
        return Err(checkpoint_error(path, e));
    }
    Ok(())
}

impl<'p, P: Problem> Nsga2<'p, P> {
    /// A new run of `config` on `problem`; checks the problem's bounds and the configuration.
    pub fn new(problem: &'p P, config: Nsga2Config) -> Result<Self, OptimError> {
        let bounds = problem.bounds();
        validate_bounds(&bounds)?;
        let n_obj = problem.num_objectives();
        if n_obj == 0 {
            return Err(InvalidInput::new("num_objectives", 0, "≥ 1").into());
        }
        config.validate(n_obj)?;
        let dup_tol = bounds
            .iter()
            .map(|(lo, hi)| config.duplicate_tolerance * (hi - lo))
            .collect();
        Ok(Self {
            problem,
            config,
            bounds,
            n_obj,
            n_con: problem.num_constraints(),
            state: None,
            archive: Vec::new(),
            cache: KeyMap::default(),
            dup_tol,
            checkpoint: None,
            archive_written: 0,
            batch: None,
        })
    }

    /// Evaluate each generation's new points through `batch` instead of the built-in path
    /// (rayon over the points when `config.parallel`, else in order). The driver keeps the
    /// random numbers, the cache look-ups, the checks of every outcome and the archive, so the
    /// result is the same bits whatever `batch` does, as long as it returns
    /// [`evaluate_point`]'s outcome for each point, in order.
    pub fn with_batch_evaluator(mut self, batch: &'p mut (dyn BatchEvaluator<P> + Send)) -> Self {
        self.batch = Some(batch);
        self
    }

    /// Write a checkpoint to `path` (and the archive to `<path>.archive.jsonl`) after every
    /// generation.
    pub fn with_checkpoint(mut self, path: impl Into<PathBuf>) -> Self {
        self.checkpoint = Some(path.into());
        self
    }

    /// Continue the run saved in the checkpoint at `path`, on the same problem; further
    /// checkpoints go to the same file. The continuation is bit-identical to a run that was
    /// never interrupted.
    pub fn resume(problem: &'p P, path: impl Into<PathBuf>) -> Result<Self, OptimError> {
        let path = path.into();
        let text = std::fs::read_to_string(&path).map_err(|e| checkpoint_error(&path, e))?;
        let cp: Checkpoint = serde_json::from_str(&text).map_err(|e| checkpoint_error(&path, e))?;
        if cp.format != CHECKPOINT_FORMAT || cp.version != CHECKPOINT_VERSION {
            return Err(checkpoint_error(
                &path,
                format!(
                    "not a version-{CHECKPOINT_VERSION} NSGA-II checkpoint (format `{}`, version {})",
                    cp.format, cp.version
                ),
            ));
        }
        let mut run = Self::new(problem, cp.config)?;
        let signature = run.signature();
        if signature != cp.problem {
            return Err(checkpoint_error(
                &path,
                format!(
                    "written for another problem (`{}`: {} variables, {} objectives, {} constraints)",
                    cp.problem.id, cp.problem.n_var, cp.problem.n_obj, cp.problem.n_con
                ),
            ));
        }
        if cp.state.population.len() != run.config.pop_size {
            return Err(checkpoint_error(
                &path,
                format!(
                    "holds a population of {} members, the run's size is {}",
                    cp.state.population.len(),
                    run.config.pop_size
                ),
            ));
        }
        let apath = archive_path(&path);
        let atext = std::fs::read_to_string(&apath).map_err(|e| checkpoint_error(&apath, e))?;
        let mut archive = Vec::with_capacity(cp.archive_len);
        for (i, line) in atext.lines().take(cp.archive_len).enumerate() {
            let r: Record = serde_json::from_str(line)
                .map_err(|e| checkpoint_error(&apath, format!("line {}: {e}", i + 1)))?;
            archive.push(r);
        }
        if archive.len() != cp.archive_len {
            return Err(checkpoint_error(
                &apath,
                format!(
                    "has {} records, the checkpoint needs {}",
                    archive.len(),
                    cp.archive_len
                ),
            ));
        }
        // drop records written after the checkpoint (a kill between the two writes)
        let mut kept = String::new();
        for r in &archive {
            kept.push_str(&serde_json::to_string(r).map_err(|e| checkpoint_error(&apath, e))?);
            kept.push('\n');
        }
        write_atomic(&apath, kept.as_bytes())?;
        if run.config.cache {
            for (i, r) in archive.iter().enumerate() {
                run.cache.entry(x_key(&r.x)).or_insert(i);
            }
        }
        run.archive = archive;
        run.archive_written = cp.archive_len;
        run.state = Some(cp.state);
        run.checkpoint = Some(path);
        Ok(run)
    }

    /// Change the target number of generations (e.g. to extend a resumed run).
    pub fn with_generations(mut self, generations: usize) -> Result<Self, OptimError> {
        if generations == 0 {
            return Err(InvalidInput::new("generations", 0, "≥ 1").into());
        }
        self.config.generations = generations;
        Ok(self)
    }

    /// The configuration.
    pub fn config(&self) -> &Nsga2Config {
        &self.config
    }

    /// Generations completed so far (0 before the run starts).
    pub fn generations_done(&self) -> usize {
        self.state.as_ref().map_or(0, |s| s.generation)
    }

    fn signature(&self) -> ProblemSignature {
        ProblemSignature {
            id: self.problem.id(),
            n_var: self.bounds.len(),
            n_obj: self.n_obj,
            n_con: self.n_con,
            bounds: self.bounds.clone(),
        }
    }

    /// Run until the target number of generations (or until the observer stops it).
    pub fn run(mut self, observer: &mut dyn GenerationObserver) -> Result<Nsga2Result, OptimError> {
        let start = Instant::now();
        if self.config.cache {
            let expected = self.config.pop_size * self.config.generations;
            self.cache
                .reserve(expected.saturating_sub(self.cache.len()));
        }
        if self.state.is_none() {
            if let Some(path) = &self.checkpoint {
                // a fresh run starts a fresh archive file
                write_atomic(&archive_path(path), b"")?;
            }
            self.initialise()?;
            self.save_checkpoint()?;
            if self.notify(observer, start) == ObserverAction::Stop {
                return Ok(self.finish());
            }
        }
        while self.generations_done() < self.config.generations {
            self.step()?;
            self.save_checkpoint()?;
            if self.notify(observer, start) == ObserverAction::Stop {
                break;
            }
        }
        Ok(self.finish())
    }

    fn notify(&self, observer: &mut dyn GenerationObserver, start: Instant) -> ObserverAction {
        let state = self.state.as_ref().expect("state exists after initialise");
        let pop = &state.population;
        let feasible: Vec<&Individual> = pop.iter().filter(|i| i.is_feasible()).collect();
        let objs: Vec<&[f64]> = feasible.iter().map(|i| i.f.as_slice()).collect();
        let front: Vec<&Individual> = non_dominated(&objs)
            .into_iter()
            .map(|k| feasible[k])
            .collect();
        let hypervolume = self.config.reference_point.as_ref().map(|r| {
            let pts: Vec<&[f64]> = front.iter().map(|i| i.f.as_slice()).collect();
            indicators::hypervolume(&pts, r)
        });
        observer.on_generation(&GenerationReport {
            generation: state.generation,
            generations: self.config.generations,
            evaluations: state.evaluations,
            cache_hits: state.cache_hits,
            feasible: feasible.len(),
            population: pop,
            front,
            hypervolume,
            elapsed_s: start.elapsed().as_secs_f64(),
        })
    }

    fn finish(self) -> Nsga2Result {
        let state = self.state.expect("state exists after initialise");
        let feasible: Vec<&Individual> = state
            .population
            .iter()
            .filter(|i| i.is_feasible())
            .collect();
        let objs: Vec<&[f64]> = feasible.iter().map(|i| i.f.as_slice()).collect();
        let mut front: Vec<Individual> = Vec::new();
        for k in non_dominated(&objs) {
            let cand = feasible[k];
            let dup = front
                .iter()
                .any(|m| is_duplicate(&m.x, &cand.x, &self.dup_tol));
            if !dup {
                front.push(cand.clone());
            }
        }
        Nsga2Result {
            population: state.population,
            front,
            archive: self.archive,
            evaluations: state.evaluations,
            cache_hits: state.cache_hits,
            generations: state.generation,
        }
    }

    fn save_checkpoint(&mut self) -> Result<(), OptimError> {
        let Some(path) = self.checkpoint.clone() else {
            return Ok(());
        };
        let apath = archive_path(&path);
        let mut lines = String::new();
        for r in &self.archive[self.archive_written..] {
            lines.push_str(&serde_json::to_string(r).map_err(|e| checkpoint_error(&apath, e))?);
            lines.push('\n');
        }
        let mut file = std::fs::OpenOptions::new()
            .append(true)
            .create(true)
            .open(&apath)
            .map_err(|e| checkpoint_error(&apath, e))?;
        file.write_all(lines.as_bytes())
            .and_then(|_| file.sync_data())
            .map_err(|e| checkpoint_error(&apath, e))?;
        self.archive_written = self.archive.len();
        let cp = Checkpoint {
            format: CHECKPOINT_FORMAT.to_string(),
            version: CHECKPOINT_VERSION,
            problem: self.signature(),
            config: self.config.clone(),
            archive_len: self.archive.len(),
            state: self.state.clone().expect("state exists after initialise"),
        };
        let text = serde_json::to_string(&cp).map_err(|e| checkpoint_error(&path, e))?;
        write_atomic(&path, text.as_bytes())
    }

    fn initialise(&mut self) -> Result<(), OptimError> {
        let mut rng = Rng::new(self.config.seed);
        let n = self.config.pop_size;
        let mut cands: Vec<Candidate> = Vec::with_capacity(n);
        let mut attempts = 0;
        while cands.len() < n && attempts < 100 * n {
            attempts += 1;
            let c = self.random_candidate(&mut rng);
            let dup = self.config.eliminate_duplicates
                && cands
                    .iter()
                    .any(|o| is_duplicate(&o.x, &c.x, &self.dup_tol));
            if !dup {
                cands.push(c);
            }
        }
        let mut state = State {
            generation: 0,
            evaluations: 0,
            cache_hits: 0,
            rng,
            population: Vec::new(),
        };
        let pop = self.evaluate(&mut state, cands, 0)?;
        state.population = self.survive(pop, n, 0, &mut state.rng);
        state.generation = 1;
        self.state = Some(state);
        Ok(())
    }

    fn step(&mut self) -> Result<(), OptimError> {
        let mut state = self.state.take().expect("state exists after initialise");
        let g_index = state.generation;
        let offspring = self.make_offspring(&state.population, g_index, &mut state.rng);
        let off = match self.evaluate(&mut state, offspring, g_index) {
            Ok(off) => off,
            Err(e) => {
                self.state = Some(state);
                return Err(e);
            }
        };
        let mut merged = std::mem::take(&mut state.population);
        merged.extend(off);
        state.population = self.survive(merged, self.config.pop_size, g_index, &mut state.rng);
        state.generation += 1;
        self.state = Some(state);
        Ok(())
    }

    fn random_candidate(&self, rng: &mut Rng) -> Candidate {
        match &self.config.encoding {
            Encoding::Real(_) => Candidate {
                x: self
                    .bounds
                    .iter()
                    .map(|&(lo, hi)| rng.uniform_in(lo, hi))
                    .collect(),
                genes: Vec::new(),
            },
            Encoding::Binary(p) => {
                let mask = (1u64 << p.bits) - 1;
                let genes: Vec<u64> = self.bounds.iter().map(|_| rng.next_u64() & mask).collect();
                self.decode_candidate(genes, p.bits)
            }
        }
    }

    fn decode_candidate(&self, genes: Vec<u64>, bits: u32) -> Candidate {
        let x = genes
            .iter()
            .zip(&self.bounds)
            .map(|(&g, &(lo, hi))| decode(g, bits, lo, hi))
            .collect();
        Candidate { x, genes }
    }

    /// Evaluate candidates (through the batch evaluator, else in parallel if configured),
    /// archive them, return individuals.
    fn evaluate(
        &mut self,
        state: &mut State,
        cands: Vec<Candidate>,
        generation: usize,
    ) -> Result<Vec<Individual>, OptimError> {
        // cache lookups on the driver thread, in order
        let mut keys: Vec<Option<Vec<u64>>> = cands
            .iter()
            .map(|c| self.config.cache.then(|| x_key(&c.x)))
            .collect();
        let lookups: Vec<Option<usize>> = keys
            .iter()
            .map(|k| k.as_ref().and_then(|k| self.cache.get(k).copied()))
            .collect();
        let to_eval: Vec<&[f64]> = cands
            .iter()
            .zip(&lookups)
            .filter(|(_, l)| l.is_none())
            .map(|(c, _)| c.x.as_slice())
            .collect();
        let problem = self.problem;
        let (n_obj, n_con) = (self.n_obj, self.n_con);
        let outcomes: Vec<Outcome> = match self.batch.as_deref_mut() {
            Some(batch) => {
                let points: Vec<PointOutcome> = if to_eval.is_empty() {
                    Vec::new()
                } else {
                    batch
                        .evaluate_batch(problem, &to_eval)
                        .map_err(OptimError::Batch)?
                };
                if points.len() != to_eval.len() {
                    return Err(OptimError::Batch(format!(
                        "the batch evaluator returned {} outcomes for {} points",
                        points.len(),
                        to_eval.len()
                    )));
                }
                points
                    .into_iter()
                    .map(|p| check_outcome(p, n_obj, n_con))
                    .collect()
            }
            None => {
                let eval_one = |x: &&[f64]| check_outcome(evaluate_point(problem, x), n_obj, n_con);
                if self.config.parallel {
                    to_eval.par_iter().map(eval_one).collect()
                } else {
                    to_eval.iter().map(eval_one).collect()
                }
            }
        };
        let mut outcomes = outcomes.into_iter();
        let mut out = Vec::with_capacity(cands.len());
        for (index, (c, lookup)) in cands.into_iter().zip(lookups).enumerate() {
            let record = match lookup {
                Some(r) => {
                    state.cache_hits += 1;
                    r
                }
                None => {
                    let o = outcomes
                        .next()
                        .expect("one outcome per evaluated candidate");
                    state.evaluations += 1;
                    let r = self.archive.len();
                    self.archive.push(Record {
                        generation,
                        index,
                        x: c.x.clone(),
                        f: o.f,
                        g: o.g,
                        cv: o.cv,
                        status: o.status,
                        message: o.message,
                    });
                    if let Some(key) = keys[index].take() {
                        self.cache.insert(key, r);
                    }
                    r
                }
            };
            let rec = &self.archive[record];
            out.push(Individual {
                x: c.x,
                genes: c.genes,
                f: rec.f.clone(),
                g: rec.g.clone(),
                cv: rec.cv,
                status: rec.status,
                rank: 0,
                crowding: 0.0,
                record,
            });
        }
        Ok(out)
    }

    /// Tournament winner of `a` and `b` (indices into `pop`).
    fn tournament(
        &self,
        pop: &[Individual],
        a: usize,
        b: usize,
        g_index: usize,
        rng: &mut Rng,
    ) -> usize {
        let (ia, ib) = (&pop[a], &pop[b]);
        let coin = |rng: &mut Rng| if rng.uniform() < 0.5 { a } else { b };
        let by_crowding = |rng: &mut Rng| match ia.crowding.partial_cmp(&ib.crowding) {
            Some(Ordering::Greater) => a,
            Some(Ordering::Less) => b,
            _ => coin(rng),
        };
        match self.config.constraints {
            ConstraintHandling::FeasibilityFirst => {
                if ia.cv > 0.0 || ib.cv > 0.0 {
                    match ia.cv.partial_cmp(&ib.cv) {
                        Some(Ordering::Less) => a,
                        Some(Ordering::Greater) => b,
                        _ => coin(rng),
                    }
                } else {
                    match dominance(&ia.f, &ib.f) {
                        Ordering::Less => a,
                        Ordering::Greater => b,
                        Ordering::Equal => by_crowding(rng),
                    }
                }
            }
            ConstraintHandling::Penalty => {
                let (fa, fb) = (ia.status != Status::Ok, ib.status != Status::Ok);
                if fa || fb {
                    return match (fa, fb) {
                        (true, false) => b,
                        (false, true) => a,
                        _ => coin(rng),
                    };
                }
                let sigma = penalty_sigma(g_index);
                let ka = penalised(&ia.f, ia.cv, sigma);
                let kb = penalised(&ib.f, ib.cv, sigma);
                match dominance(&ka, &kb) {
                    Ordering::Less => a,
                    Ordering::Greater => b,
                    Ordering::Equal => by_crowding(rng),
                }
            }
        }
    }

    /// Mating: tournaments, crossover, mutation, duplicate elimination (pymoo's loop).
    fn make_offspring(&self, pop: &[Individual], g_index: usize, rng: &mut Rng) -> Vec<Candidate> {
        let n = self.config.pop_size;
        let mut off: Vec<Candidate> = Vec::with_capacity(n);
        // Prefilter of the duplicate test: if every |a_i − b_i| ≤ tol·range_i, the sums of
        // the normalised coordinates differ by at most n·tol (plus rounding, far below the
        // 1e-12·n slack), so pairs whose sums differ more need no coordinate-wise test.
        let norm_sum = |x: &[f64]| -> f64 {
            x.iter()
                .zip(&self.bounds)
                .map(|(v, (lo, hi))| (v - lo) / (hi - lo))
                .sum()
        };
        let margin = self.bounds.len() as f64 * (self.config.duplicate_tolerance + 1e-12);
        let pop_sums: Vec<f64> = if self.config.eliminate_duplicates {
            pop.iter().map(|m| norm_sum(&m.x)).collect()
        } else {
            Vec::new()
        };
        let mut off_sums: Vec<f64> = Vec::with_capacity(n);
        for _ in 0..100 {
            let need = n - off.len();
            if need == 0 {
                break;
            }
            let n_matings = need.div_ceil(2);
            // each member enters tournaments through whole random permutations
            let n_random = 4 * n_matings;
            let mut picks: Vec<usize> = Vec::with_capacity(n_random + pop.len());
            while picks.len() < n_random {
                let mut perm: Vec<usize> = (0..pop.len()).collect();
                rng.shuffle(&mut perm);
                picks.extend(perm);
            }
            picks.truncate(n_random);
            let winners: Vec<usize> = picks
                .chunks_exact(2)
                .map(|p| self.tournament(pop, p[0], p[1], g_index, rng))
                .collect();
            let mut batch: Vec<Candidate> = Vec::with_capacity(2 * n_matings);
            for pair in winners.chunks_exact(2) {
                let (pa, pb) = (&pop[pair[0]], &pop[pair[1]]);
                let (c1, c2) = self.crossover_and_mutate(pa, pb, rng);
                batch.push(c1);
                batch.push(c2);
            }
            let mut kept: Vec<(Candidate, f64)> = Vec::with_capacity(batch.len());
            for c in batch {
                let cs = if self.config.eliminate_duplicates {
                    norm_sum(&c.x)
                } else {
                    0.0
                };
                let dup = self.config.eliminate_duplicates
                    && (pop.iter().zip(&pop_sums).any(|(m, s)| {
                        (s - cs).abs() <= margin && is_duplicate(&m.x, &c.x, &self.dup_tol)
                    }) || off.iter().zip(&off_sums).any(|(o, s)| {
                        (s - cs).abs() <= margin && is_duplicate(&o.x, &c.x, &self.dup_tol)
                    }) || kept.iter().any(|(o, s)| {
                        (s - cs).abs() <= margin && is_duplicate(&o.x, &c.x, &self.dup_tol)
                    }));
                if !dup {
                    kept.push((c, cs));
                }
            }
            if kept.len() > need {
                rng.shuffle(&mut kept);
                kept.truncate(need);
            }
            for (c, cs) in kept {
                off.push(c);
                off_sums.push(cs);
            }
        }
        off
    }

    fn crossover_and_mutate(
        &self,
        pa: &Individual,
        pb: &Individual,
        rng: &mut Rng,
    ) -> (Candidate, Candidate) {
        match &self.config.encoding {
            Encoding::Real(p) => {
                let (mut a, mut b) = (pa.x.clone(), pb.x.clone());
                if rng.uniform() < p.crossover_prob {
                    sbx(
                        &mut a,
                        &mut b,
                        &self.bounds,
                        p.eta_c,
                        p.crossover_prob_var,
                        p.exchange_prob,
                        rng,
                    );
                }
                let pm_var = p
                    .mutation_prob_var
                    .unwrap_or_else(|| (1.0 / self.bounds.len() as f64).min(0.5));
                for child in [&mut a, &mut b] {
                    if rng.uniform() < p.mutation_prob {
                        polynomial_mutation(child, &self.bounds, p.eta_m, pm_var, rng);
                    }
                }
                (
                    Candidate {
                        x: a,
                        genes: Vec::new(),
                    },
                    Candidate {
                        x: b,
                        genes: Vec::new(),
                    },
                )
            }
            Encoding::Binary(p) => {
                let (mut a, mut b) = (pa.genes.clone(), pb.genes.clone());
                if rng.uniform() < p.crossover_prob {
                    for (ga, gb) in a.iter_mut().zip(b.iter_mut()) {
                        let (c, d) = two_point_crossover(*ga, *gb, p.bits, rng);
                        *ga = c;
                        *gb = d;
                    }
                }
                let pm = p
                    .mutation_prob_bit
                    .unwrap_or(1.0 / (p.bits as f64 * self.bounds.len() as f64));
                for genes in [&mut a, &mut b] {
                    for gene in genes.iter_mut() {
                        *gene = bit_flip(*gene, p.bits, pm, rng);
                    }
                }
                (
                    self.decode_candidate(a, p.bits),
                    self.decode_candidate(b, p.bits),
                )
            }
        }
    }

    /// Environmental selection of `n` members out of `merged`.
    fn survive(
        &self,
        merged: Vec<Individual>,
        n: usize,
        g_index: usize,
        rng: &mut Rng,
    ) -> Vec<Individual> {
        let (ranked, rest): (Vec<usize>, Vec<usize>) = match self.config.constraints {
            ConstraintHandling::FeasibilityFirst => {
                (0..merged.len()).partition(|&i| merged[i].is_feasible())
            }
            ConstraintHandling::Penalty => {
                (0..merged.len()).partition(|&i| merged[i].status == Status::Ok)
            }
        };
        let keys: Vec<Cow<'_, [f64]>> = match self.config.constraints {
            ConstraintHandling::FeasibilityFirst => ranked
                .iter()
                .map(|&i| Cow::Borrowed(merged[i].f.as_slice()))
                .collect(),
            ConstraintHandling::Penalty => {
                let sigma = penalty_sigma(g_index);
                ranked
                    .iter()
                    .map(|&i| Cow::Owned(penalised(&merged[i].f, merged[i].cv, sigma)))
                    .collect()
            }
        };
        let mut chosen: Vec<(usize, usize, f64)> = Vec::with_capacity(n);
        let fronts = non_dominated_sort(&keys);
        let n_fronts = fronts.len();
        for (r, front) in fronts.into_iter().enumerate() {
            if chosen.len() >= n {
                break;
            }
            let cd = crowding_distance(&keys, &front);
            let room = n - chosen.len();
            if front.len() <= room {
                chosen.extend(front.iter().zip(&cd).map(|(&k, &d)| (ranked[k], r, d)));
            } else {
                let mut order: Vec<usize> = (0..front.len()).collect();
                rng.shuffle(&mut order);
                order.sort_by(|&a, &b| cd[b].partial_cmp(&cd[a]).unwrap_or(Ordering::Equal));
                chosen.extend(order[..room].iter().map(|&j| (ranked[front[j]], r, cd[j])));
            }
        }
        if chosen.len() < n {
            let mut rest = rest;
            rest.sort_by(|&a, &b| {
                merged[a]
                    .cv
                    .partial_cmp(&merged[b].cv)
                    .unwrap_or(Ordering::Equal)
            });
            let room = n - chosen.len();
            chosen.extend(rest.into_iter().take(room).map(|i| (i, n_fronts, 0.0)));
        }
        let mut slots: Vec<Option<Individual>> = merged.into_iter().map(Some).collect();
        chosen
            .into_iter()
            .map(|(i, rank, crowding)| {
                let mut ind = slots[i].take().expect("each member is chosen once");
                ind.rank = rank;
                ind.crowding = crowding;
                ind
            })
            .collect()
    }
}

/// Penalised objectives `f_i + φ` with `φ = σ·CV` (see [`ConstraintHandling::Penalty`]).
fn penalised(f: &[f64], cv: f64, sigma: f64) -> Vec<f64> {
    let phi = sigma * cv;
    f.iter().map(|v| v + phi).collect()
}

/// A fast, non-cryptographic hasher for the cache keys (bit patterns of x; not adversarial).
#[derive(Default, Clone, Copy)]
struct KeyHasher(u64);

impl std::hash::Hasher for KeyHasher {
    fn finish(&self) -> u64 {
        crate::rng::splitmix64_of(self.0)
    }
    fn write(&mut self, bytes: &[u8]) {
        let mut chunks = bytes.chunks_exact(8);
        for c in &mut chunks {
            let mut b = [0u8; 8];
            b.copy_from_slice(c);
            self.write_u64(u64::from_le_bytes(b));
        }
        for &byte in chunks.remainder() {
            self.write_u64(byte as u64);
        }
    }
    fn write_u64(&mut self, v: u64) {
        self.0 = (self.0.rotate_left(5) ^ v).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95);
    }
    fn write_usize(&mut self, v: usize) {
        self.write_u64(v as u64);
    }
}

type KeyMap = HashMap<Vec<u64>, usize, std::hash::BuildHasherDefault<KeyHasher>>;

/// Exact key of a point for the evaluation cache.
fn x_key(x: &[f64]) -> Vec<u64> {
    x.iter().map(|v| v.to_bits()).collect()
}

/// Duplicate test in normalised coordinates, `|a_i − b_i| ≤ tol·(hi_i − lo_i)` for every i
/// (`tol_abs` holds the right-hand sides), exiting at the first coordinate that differs.
fn is_duplicate(a: &[f64], b: &[f64], tol_abs: &[f64]) -> bool {
    a.iter()
        .zip(b)
        .zip(tol_abs)
        .all(|((u, v), t)| (u - v).abs() <= *t)
}

struct Outcome {
    f: Vec<f64>,
    g: Vec<f64>,
    cv: f64,
    status: Status,
    message: Option<String>,
}

impl Outcome {
    fn failed(n_obj: usize, status: Status, message: String) -> Self {
        Self {
            f: vec![f64::MAX; n_obj],
            g: Vec::new(),
            cv: FAILED_CV,
            status,
            message: Some(message),
        }
    }
}

/// What one evaluation of a point gave, before the driver checks it: the problem's
/// [`Evaluation`], its error, or a panic's message.
#[derive(Debug, Clone, PartialEq)]
pub enum PointOutcome {
    /// The problem evaluated the point.
    Evaluated(Evaluation),
    /// The problem returned an error (its text).
    Error(String),
    /// The evaluation panicked (the panic's message).
    Panic(String),
}

/// Evaluate `problem` at `x` as the driver does: a panic is caught and returned as
/// [`PointOutcome::Panic`]. A [`BatchEvaluator`] that returns this for every point, in order,
/// gives the built-in path's result bit for bit.
pub fn evaluate_point<P: Problem + ?Sized>(problem: &P, x: &[f64]) -> PointOutcome {
    let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| problem.evaluate(x)));
    match result {
        Err(panic) => PointOutcome::Panic(
            panic
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| panic.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "evaluation panicked".to_string()),
        ),
        Ok(Err(e)) => PointOutcome::Error(e.to_string()),
        Ok(Ok(ev)) => PointOutcome::Evaluated(ev),
    }
}

/// Carries out a generation's evaluations for [`Nsga2`] (e.g. over a process pool or a
/// cluster). It gets the points in order and returns one outcome per point in the same
/// order; an `Err` (the pool failed, not a point) aborts the run with
/// [`OptimError::Batch`], after the last checkpoint.
pub trait BatchEvaluator<P: Problem> {
    /// The outcomes of `points`, in order ([`evaluate_point`] of each, wherever it runs).
    fn evaluate_batch(
        &mut self,
        problem: &P,
        points: &[&[f64]],
    ) -> Result<Vec<PointOutcome>, String>;
}

/// The archive record the driver makes of `outcome` at point `x` (generation `generation`,
/// index `index` in its batch) for a problem of `n_obj` objectives and `n_con` constraints:
/// the same checks (sizes, finite values), constraint violation and failure values as a run.
pub fn outcome_record(
    outcome: PointOutcome,
    x: &[f64],
    n_obj: usize,
    n_con: usize,
    generation: usize,
    index: usize,
) -> Record {
    let o = check_outcome(outcome, n_obj, n_con);
    Record {
        generation,
        index,
        x: x.to_vec(),
        f: o.f,
        g: o.g,
        cv: o.cv,
        status: o.status,
        message: o.message,
    }
}

/// The driver's checks of one outcome: sizes, finite values, the constraint violation.
fn check_outcome(outcome: PointOutcome, n_obj: usize, n_con: usize) -> Outcome {
    match outcome {
        PointOutcome::Panic(text) => Outcome::failed(n_obj, Status::Panic, text),
        PointOutcome::Error(text) => Outcome::failed(n_obj, Status::Error, text),
        PointOutcome::Evaluated(ev) => {
            if ev.objectives.len() != n_obj || ev.constraints.len() != n_con {
                return Outcome::failed(
                    n_obj,
                    Status::Error,
                    format!(
                        "expected {n_obj} objectives and {n_con} constraints, got {} and {}",
                        ev.objectives.len(),
                        ev.constraints.len()
                    ),
                );
            }
            if ev
                .objectives
                .iter()
                .chain(&ev.constraints)
                .any(|v| !v.is_finite())
            {
                return Outcome::failed(
                    n_obj,
                    Status::NonFinite,
                    format!(
                        "non-finite value: f = {:?}, g = {:?}",
                        ev.objectives, ev.constraints
                    ),
                );
            }
            let cv = ev.constraints.iter().map(|g| g.max(0.0)).sum();
            Outcome {
                f: ev.objectives,
                g: ev.constraints,
                cv,
                status: Status::Ok,
                message: None,
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::optim::problem::Evaluation;
    use std::convert::Infallible;

    struct Dummy;

    impl Problem for Dummy {
        type Error = Infallible;
        fn bounds(&self) -> Vec<(f64, f64)> {
            vec![(0.0, 1.0); 2]
        }
        fn num_objectives(&self) -> usize {
            2
        }
        fn num_constraints(&self) -> usize {
            1
        }
        fn evaluate(&self, x: &[f64]) -> Result<Evaluation, Infallible> {
            Ok(Evaluation {
                objectives: x.to_vec(),
                constraints: vec![0.0],
            })
        }
    }

    fn ind(f: [f64; 2], cv: f64) -> Individual {
        Individual {
            x: f.to_vec(),
            genes: Vec::new(),
            f: f.to_vec(),
            g: vec![cv],
            cv,
            status: Status::Ok,
            rank: 0,
            crowding: 0.0,
            record: 0,
        }
    }

    #[test]
    fn survival_keeps_n_of_2n_and_cuts_the_first_front_by_crowding() {
        let driver = Nsga2::new(&Dummy, Nsga2Config::new(10, 1, 1)).unwrap();
        let mut rng = Rng::new(1);
        // 20 mutually non-dominated points on f2 = 1 − f1, unevenly spaced
        let merged: Vec<Individual> = (0..20)
            .map(|i| {
                let t = (i as f64 / 19.0).powi(2);
                ind([t, 1.0 - t], 0.0)
            })
            .collect();
        let keys: Vec<Vec<f64>> = merged.iter().map(|i| i.f.clone()).collect();
        let all: Vec<usize> = (0..20).collect();
        let cd = crowding_distance(&keys, &all);
        let out = driver.survive(merged.clone(), 10, 0, &mut rng);
        assert_eq!(out.len(), 10);
        assert!(out.iter().all(|i| i.rank == 0));
        // the boundary points survive, and no dropped point is more crowded-distant
        // than a kept one
        let kept: Vec<usize> = out
            .iter()
            .map(|i| merged.iter().position(|m| m.x == i.x).unwrap())
            .collect();
        assert!(kept.contains(&0) && kept.contains(&19));
        let min_kept = kept.iter().map(|&k| cd[k]).fold(f64::INFINITY, f64::min);
        for k in (0..20).filter(|k| !kept.contains(k)) {
            assert!(cd[k] <= min_kept);
        }
    }

    #[test]
    fn survival_never_lets_infeasible_displace_feasible() {
        let driver = Nsga2::new(&Dummy, Nsga2Config::new(10, 1, 1)).unwrap();
        let mut rng = Rng::new(2);
        // 12 feasible (several fronts) and 8 infeasible with excellent objectives
        let mut merged: Vec<Individual> = (0..12)
            .map(|i| ind([0.5 + 0.04 * i as f64, 0.5 + 0.01 * (i % 3) as f64], 0.0))
            .collect();
        merged.extend((0..8).map(|i| ind([0.0, 0.0 + 0.001 * i as f64], 1e-9 * (i + 1) as f64)));
        let out = driver.survive(merged, 10, 0, &mut rng);
        assert_eq!(out.len(), 10);
        assert!(out.iter().all(|i| i.is_feasible()));
        // with fewer than N feasible, all feasible survive and the smallest CVs fill up
        let mut merged: Vec<Individual> = (0..6)
            .map(|i| ind([0.1 * i as f64, 1.0 - 0.1 * i as f64], 0.0))
            .collect();
        merged.extend((0..14).map(|i| ind([0.0, 0.0], 0.5 - 0.01 * i as f64)));
        let out = driver.survive(merged, 10, 0, &mut rng);
        assert_eq!(out.iter().filter(|i| i.is_feasible()).count(), 6);
        let mut cvs: Vec<f64> = out
            .iter()
            .filter(|i| !i.is_feasible())
            .map(|i| i.cv)
            .collect();
        cvs.sort_by(|a, b| a.partial_cmp(b).unwrap());
        let expected: Vec<f64> = (10..14).rev().map(|i| 0.5 - 0.01 * i as f64).collect();
        for (a, b) in cvs.iter().zip(&expected) {
            approx::assert_relative_eq!(*a, *b);
        }
    }

    #[test]
    fn penalty_sigma_follows_the_paper() {
        approx::assert_relative_eq!(penalty_sigma(0), 0.5 + 1.5 * 1.275 / 1.35);
        assert!(penalty_sigma(10) > penalty_sigma(9));
    }

    #[test]
    fn config_round_trips_through_json() {
        let c = Nsga2Config::paper_variant(50, 500, 9);
        let text = serde_json::to_string(&c).unwrap();
        let back: Nsga2Config = serde_json::from_str(&text).unwrap();
        assert_eq!(c, back);
        assert!(serde_json::from_str::<Nsga2Config>(&text.replace("\"seed\"", "\"sed\"")).is_err());
    }
}
