//! # Multi-objective optimisation (ship-agnostic)
//!
//! A generic, elitist NSGA-II \[1\] for box-bounded problems with inequality constraints, run
//! the way Deb's reference C code and pymoo 0.6 run it, plus the indicators and benchmark
//! problems used to validate it. Nothing here knows about ships: the design stage implements
//! [`Problem`] for a ride-control design and hands it to [`Nsga2`].
//!
//! Every objective is minimised; a constraint value `g_j ≤ 0` is satisfied, and the constraint
//! violation of a member is `CV = Σ_j max(0, g_j)` (pymoo's convention; scale each constraint
//! to order one, e.g. `alpha/alpha_max − 1`, so no single constraint dominates CV).
//!
//! ## Algorithm
//!
//! One generation: binary tournaments on the population P (each member enters exactly two,
//! drawn from two random permutations), bounded SBX \[2\] on each pair of winners, bounded
//! polynomial mutation \[3\], duplicate elimination against P and the offspring already kept,
//! evaluation of the offspring Q (in parallel, see below), then survival of P ∪ Q: feasible
//! members are sorted into non-dominated fronts (fast non-dominated sort, Sec. III-A of \[1\])
//! and kept front by front; the front that does not fit is cut by descending crowding
//! distance (Sec. III-B of \[1\], averaged over the objectives as in the C code and pymoo) with
//! random tie-breaking; remaining places go to infeasible members in order of increasing CV
//! (the feasibility-first rules of Deb 2000 \[4\], in pymoo's form). The tournament compares
//! CV if either member is infeasible, else Pareto dominance, else crowding, else a coin flip.
//!
//! The paper's variant (Zhu & Ma 2020 \[7\]) is available through [`Encoding::Binary`] (binary
//! genes, two-point crossover, bit-flip mutation, as in the C code's binary GA) and
//! [`ConstraintHandling::Penalty`] (penalty fitness `F = 1/(1+φ)`, Eq. 16-18 of \[7\]); see
//! [`ConstraintHandling::Penalty`] for how the penalty enters the ranking, which the paper does
//! not spell out.
//!
//! ## Design for expensive evaluations
//!
//! * [`Problem::evaluate`] takes `&self` and the trait is `Sync`: a generation's offspring are
//!   produced first and then evaluated with rayon, results stored by index. Every random draw
//!   happens on the driver thread in a fixed order, so a run is bit-identical for any thread
//!   count.
//! * Every evaluation is recorded in an archive ([`Record`]); exact repeats of an archived `x`
//!   are served from a cache and counted as cache hits.
//! * An evaluation that returns an error, panics, or returns a non-finite value is archived
//!   with its [`Status`] and treated as maximally infeasible; it never aborts the run and never
//!   reaches the sort or the crowding distance as a NaN.
//! * With a checkpoint path the driver writes, after every generation, the full driver state
//!   (configuration, population, counters, RNG state) atomically (temporary file + rename) and
//!   appends the generation's evaluations to an archive side file (`<checkpoint>.archive.jsonl`);
//!   [`Nsga2::resume`] continues bit-identically to an uninterrupted run.
//! * A [`GenerationObserver`] sees every generation (evaluations, feasible count, front size,
//!   hypervolume against a fixed reference point) and may stop the run.
//!
//! ## Design choices
//!
//! * **Defaults follow pymoo 0.6.2** (`NSGA2` with SBX η_c = 15, pair probability 0.9,
//!   per-variable 0.5, exchange 0.5; polynomial mutation η_m = 20, per-variable `min(0.5, 1/n)`
//!   applied to a child with probability 0.9; duplicate elimination on), because the
//!   acceptance thresholds (nsga.md §6.2) come from pymoo runs. The 2002 paper's η = 20 and
//!   Deb's code's mutation of every child are one [`RealParams`] away.
//! * **Infeasible members are ordered by CV only** (pymoo's survival), not crowded as in the
//!   C code: failed evaluations carry `CV = `[`FAILED_CV`] and objectives `f64::MAX`, so they
//!   never reach a crowding distance, where they would make NaN.
//! * **Duplicates** are detected in normalised x (max-norm ≤ 1e-12) against the population
//!   and the offspring already kept, as pymoo does in raw x (≤ 1e-16); the evaluation cache
//!   uses the exact bits of x.
//! * **Generations count the initial population**, as in pymoo's `('n_gen', 250)`: 250
//!   generations of 100 are exactly 25,000 evaluations.
//! * **Exact checkpoints**: floats are written by serde_json with its `float_roundtrip`
//!   feature, so a resumed state is bit-identical; ∞ crowding distances are written as `null`.
//! * **Parallelism** only in evaluation: the offspring of a generation are evaluated with
//!   `par_iter` in the caller's rayon pool and collected by index; nothing random happens on
//!   worker threads. A problem that needs randomness must derive it from `x` (or use common
//!   random numbers, as the ride-control design does).
//!
//! ## References
//!
//! 1. K. Deb, A. Pratap, S. Agarwal, T. Meyarivan, "A fast and elitist multiobjective genetic
//!    algorithm: NSGA-II", *IEEE Trans. Evol. Comput.* 6 (2002) 182-197,
//!    doi:10.1109/4235.996017.
//! 2. K. Deb, R. B. Agrawal, "Simulated binary crossover for continuous search space",
//!    *Complex Systems* 9 (1995) 115-148 (bounded form as in Deb's NSGA-II code v1.1.6).
//! 3. K. Deb, D. Deb, "Analysing mutation schemes for real-parameter genetic algorithms",
//!    *Int. J. Artif. Intell. Soft Comput.* 4 (2014) 1-28, doi:10.1504/IJAISC.2014.059280.
//! 4. K. Deb, "An efficient constraint handling method for genetic algorithms",
//!    *Comput. Methods Appl. Mech. Eng.* 186 (2000) 311-338,
//!    doi:10.1016/S0045-7825(99)00389-8.
//! 5. E. Zitzler, K. Deb, L. Thiele, "Comparison of multiobjective evolutionary algorithms:
//!    empirical results", *Evol. Comput.* 8 (2000) 173-195, doi:10.1162/106365600568202
//!    (ZDT problems).
//! 6. K. Deb, L. Thiele, M. Laumanns, E. Zitzler, "Scalable test problems for evolutionary
//!    multiobjective optimization", in *Evolutionary Multiobjective Optimization*, Springer
//!    (2005) 105-145, doi:10.1007/1-84628-137-7_6 (DTLZ).
//! 7. Q. Zhu, Y. Ma, "A design of T-foil and trim tab for fast catamaran based on NSGA-II",
//!    *J. Hydrodynamics* 32 (2020).
//! 8. C. M. Fonseca, L. Paquete, M. López-Ibáñez, "An improved dimension-sweep algorithm for
//!    the hypervolume indicator", *IEEE CEC* (2006) 1157-1163, doi:10.1109/CEC.2006.1688440;
//!    L. While, P. Hingston, L. Barone, S. Huband, "A faster algorithm for calculating
//!    hypervolume", *IEEE Trans. Evol. Comput.* 10 (2006) 29-38, doi:10.1109/TEVC.2005.851275
//!    (hypervolume by slicing objectives).
//! 9. K. Deb, *Multi-Objective Optimization using Evolutionary Algorithms*, Wiley (2001)
//!    (BNH, SRN, TNK, OSY, CONSTR test problems).
//! 10. J. Blank, K. Deb, "pymoo: Multi-objective optimization in Python", *IEEE Access* 8
//!     (2020) 89497-89509, doi:10.1109/ACCESS.2020.2990567 (reference behaviour, anchors).

pub mod benchmarks;
pub mod indicators;
mod nsga2;
pub mod operators;
mod problem;
pub mod sort;

pub use nsga2::{
    archive_path, evaluate_point, outcome_record, penalty_sigma, BatchEvaluator, BinaryParams,
    ConstraintHandling, Encoding, GenerationObserver, GenerationReport, Individual, Nsga2,
    Nsga2Config, Nsga2Result, NullObserver, ObserverAction, PointOutcome, RealParams, Record,
    Status, FAILED_CV,
};
pub use problem::{validate_bounds, Evaluation, Problem};

/// Errors of the optimiser: invalid configuration or problem definition, checkpoint IO, a
/// failed batch evaluator.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum OptimError {
    /// A configuration value or problem definition is out of range.
    #[error("invalid optimiser input")]
    Invalid(#[from] crate::error::InvalidInput),
    /// The checkpoint or archive file could not be read or written.
    #[error("checkpoint `{path}`: {message}")]
    Checkpoint {
        /// The file concerned.
        path: String,
        /// What went wrong.
        message: String,
    },
    /// The batch evaluator failed (not a point: the pool or cluster behind it).
    #[error("batch evaluation failed: {0}")]
    Batch(String),
}
