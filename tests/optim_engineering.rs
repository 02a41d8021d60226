//! Engineering tests of the NSGA-II driver (nsga.md §6.3): exact evaluation accounting,
//! thread-count determinism, bit-identical resume, failure injection, bad input, feasible and
//! unique fronts, and the paper's binary/penalty variant.

use ridecontrol::optim::benchmarks::Benchmark;
use ridecontrol::optim::{
    Encoding, Evaluation, GenerationReport, Nsga2, Nsga2Config, Nsga2Result, NullObserver,
    ObserverAction, OptimError, Problem, Status,
};
use std::convert::Infallible;
use std::sync::atomic::{AtomicUsize, Ordering};

/// Everything a run produces that must be reproducible, as exact JSON (shortest round-trip
/// representation of every float, so equal strings mean equal bits).
fn fingerprint(r: &Nsga2Result) -> String {
    serde_json::to_string(&(&r.population, &r.archive, r.evaluations, r.cache_hits))
        .expect("serialisable")
}

fn run(problem: &impl Problem, config: Nsga2Config) -> Nsga2Result {
    Nsga2::new(problem, config)
        .expect("valid input")
        .run(&mut NullObserver)
        .expect("run completes")
}

fn in_pool<T: Send>(threads: usize, f: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("thread pool")
        .install(f)
}

struct Counting {
    inner: Benchmark,
    calls: AtomicUsize,
}

impl Problem for Counting {
    type Error = Infallible;
    fn bounds(&self) -> Vec<(f64, f64)> {
        self.inner.bounds()
    }
    fn num_objectives(&self) -> usize {
        self.inner.num_objectives()
    }
    fn num_constraints(&self) -> usize {
        self.inner.num_constraints()
    }
    fn evaluate(&self, x: &[f64]) -> Result<Evaluation, Infallible> {
        self.calls.fetch_add(1, Ordering::Relaxed);
        self.inner.evaluate(x)
    }
}

#[test]
fn evaluation_count_is_exactly_pop_times_generations() {
    for cache in [false, true] {
        let p = Counting {
            inner: Benchmark::by_name("zdt1").unwrap(),
            calls: AtomicUsize::new(0),
        };
        let mut config = Nsga2Config::new(100, 250, 7);
        config.cache = cache;
        let r = run(&p, config);
        let calls = p.calls.load(Ordering::Relaxed);
        assert_eq!(calls, r.evaluations);
        assert_eq!(r.archive.len(), r.evaluations);
        assert_eq!(r.evaluations + r.cache_hits, 100 + 249 * 100);
        if !cache {
            assert_eq!(calls, 25_000);
        }
        assert_eq!(r.generations, 250);
    }
    // binary coding repeats points often: calls + cache hits still add up
    let p = Counting {
        inner: Benchmark::by_name("bnh").unwrap(),
        calls: AtomicUsize::new(0),
    };
    let r = run(&p, Nsga2Config::paper_variant(50, 200, 3));
    assert_eq!(p.calls.load(Ordering::Relaxed), r.evaluations);
    assert_eq!(r.evaluations + r.cache_hits, 50 * 200);
}

#[test]
fn same_seed_is_bit_identical_with_1_2_and_4_threads() {
    for name in ["zdt1", "osy"] {
        let p = Benchmark::by_name(name).unwrap();
        let prints: Vec<String> = [1, 2, 4]
            .iter()
            .map(|&t| in_pool(t, || fingerprint(&run(&p, Nsga2Config::new(40, 60, 11)))))
            .collect();
        assert_eq!(prints[0], prints[1], "{name}: 1 vs 2 threads");
        assert_eq!(prints[0], prints[2], "{name}: 1 vs 4 threads");
        // serial evaluation gives the same result too
        let mut serial = Nsga2Config::new(40, 60, 11);
        serial.parallel = false;
        assert_eq!(prints[0], fingerprint(&run(&p, serial)));
        let other = in_pool(2, || fingerprint(&run(&p, Nsga2Config::new(40, 60, 12))));
        assert_ne!(prints[0], other, "{name}: different seeds must differ");
    }
}

#[test]
fn resume_after_generation_100_is_bit_identical() {
    let dir = tempfile::tempdir().unwrap();
    let ckpt = dir.path().join("run.json");
    let p = Benchmark::by_name("osy").unwrap();
    let config = Nsga2Config::new(100, 250, 5);
    let full = run(&p, config.clone());

    let mut stop_at_100 = |r: &GenerationReport<'_>| {
        if r.generation == 100 {
            ObserverAction::Stop
        } else {
            ObserverAction::Continue
        }
    };
    let partial = Nsga2::new(&p, config)
        .unwrap()
        .with_checkpoint(&ckpt)
        .run(&mut stop_at_100)
        .unwrap();
    assert_eq!(partial.generations, 100);
    assert_eq!(partial.archive.len(), 10_000);

    // debris of a kill during the next generation's writes: a half-written temporary
    // checkpoint and a torn line appended to the archive side file
    std::fs::write(
        dir.path().join("run.json.tmp4242"),
        b"{\"format\": \"ridecontr",
    )
    .unwrap();
    let apath = dir.path().join("run.json.archive.jsonl");
    let mut f = std::fs::OpenOptions::new()
        .append(true)
        .open(&apath)
        .unwrap();
    std::io::Write::write_all(&mut f, b"{\"generation\":100,\"index\":0,\"x\":[0.1").unwrap();
    drop(f);

    let resumed = Nsga2::resume(&p, &ckpt).unwrap();
    assert_eq!(resumed.generations_done(), 100);
    let resumed = resumed.run(&mut NullObserver).unwrap();
    assert_eq!(fingerprint(&full), fingerprint(&resumed));

    // the side file now holds exactly the archive
    let text = std::fs::read_to_string(&apath).unwrap();
    assert_eq!(text.lines().count(), 25_000);
    let last: ridecontrol::optim::Record =
        serde_json::from_str(text.lines().last().unwrap()).unwrap();
    assert_eq!(&last, full.archive.last().unwrap());

    // a checkpoint cannot be resumed on another problem
    let zdt1 = Benchmark::by_name("zdt1").unwrap();
    match Nsga2::resume(&zdt1, &ckpt) {
        Err(OptimError::Checkpoint { message, .. }) => {
            assert!(message.contains("another problem"), "{message}")
        }
        other => panic!("expected a checkpoint error, got {:?}", other.err()),
    }
    // a missing checkpoint is a clear error
    assert!(matches!(
        Nsga2::resume(&p, dir.path().join("none.json")),
        Err(OptimError::Checkpoint { .. })
    ));
}

/// ZDT1 with 2.5 % of points returning an error and 2.5 % returning NaN (chosen by a hash of
/// x, so the run stays deterministic).
struct Flaky {
    inner: Benchmark,
}

#[derive(Debug)]
struct Injected;

impl std::fmt::Display for Injected {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "injected failure")
    }
}

fn hash_x(x: &[f64]) -> u64 {
    let mut h = 0u64;
    for v in x {
        h = ridecontrol::rng::splitmix64_of(h ^ v.to_bits());
    }
    h
}

impl Problem for Flaky {
    type Error = Injected;
    fn bounds(&self) -> Vec<(f64, f64)> {
        self.inner.bounds()
    }
    fn num_objectives(&self) -> usize {
        2
    }
    fn num_constraints(&self) -> usize {
        self.inner.num_constraints()
    }
    fn evaluate(&self, x: &[f64]) -> Result<Evaluation, Injected> {
        let h = hash_x(x) % 1000;
        if h < 25 {
            return Err(Injected);
        }
        let mut e = self.inner.evaluate(x).unwrap();
        if h < 50 {
            e.objectives[1] = f64::NAN;
        }
        Ok(e)
    }
}

#[test]
fn failed_and_nan_evaluations_are_archived_as_infeasible() {
    for name in ["zdt1", "tnk"] {
        let p = Flaky {
            inner: Benchmark::by_name(name).unwrap(),
        };
        let r = run(&p, Nsga2Config::new(100, 100, 9));
        let errors = r
            .archive
            .iter()
            .filter(|a| a.status == Status::Error)
            .count();
        let nans = r
            .archive
            .iter()
            .filter(|a| a.status == Status::NonFinite)
            .count();
        let n = r.archive.len() as f64;
        assert!(errors > 0 && nans > 0);
        assert!(
            (errors as f64 / n - 0.025).abs() < 0.01,
            "{name}: {errors} errors"
        );
        assert!(
            (nans as f64 / n - 0.025).abs() < 0.01,
            "{name}: {nans} NaNs"
        );
        for a in r.archive.iter().filter(|a| a.status != Status::Ok) {
            assert!(a.f.iter().all(|v| v.is_finite()));
            assert!(a.cv > 1e300);
            assert!(a.message.is_some());
        }
        for ind in &r.population {
            assert!(!ind.crowding.is_nan() && ind.f.iter().all(|v| !v.is_nan()));
        }
        assert!(!r.front.is_empty());
        assert!(r
            .front
            .iter()
            .all(|i| i.is_feasible() && i.status == Status::Ok));
        // the run still converges
        let hv = ridecontrol::optim::indicators::hypervolume(
            &r.front
                .iter()
                .map(|i| Benchmark::by_name(name).unwrap().indicator_space(&i.f))
                .collect::<Vec<_>>(),
            &[1.1, 1.1],
        );
        assert!(hv > 0.5, "{name}: HV {hv}");
    }
}

struct Panicky;

impl Problem for Panicky {
    type Error = Infallible;
    fn bounds(&self) -> Vec<(f64, f64)> {
        vec![(0.0, 1.0); 3]
    }
    fn num_objectives(&self) -> usize {
        2
    }
    fn evaluate(&self, x: &[f64]) -> Result<Evaluation, Infallible> {
        assert!(x[0] > 0.02, "injected panic");
        Ok(Evaluation::unconstrained(vec![
            x[0],
            1.0 - x[0] + x[1] + x[2],
        ]))
    }
}

#[test]
fn a_panicking_evaluation_is_archived_and_the_run_goes_on() {
    let r = run(&Panicky, Nsga2Config::new(20, 10, 1));
    assert!(r.archive.iter().any(|a| a.status == Status::Panic));
    assert!(r.front.iter().all(|i| i.is_feasible()));
    assert_eq!(r.evaluations + r.cache_hits, 200);
}

struct BadBounds(Vec<(f64, f64)>);

impl Problem for BadBounds {
    type Error = Infallible;
    fn bounds(&self) -> Vec<(f64, f64)> {
        self.0.clone()
    }
    fn num_objectives(&self) -> usize {
        2
    }
    fn evaluate(&self, x: &[f64]) -> Result<Evaluation, Infallible> {
        Ok(Evaluation::unconstrained(vec![x[0], -x[0]]))
    }
}

fn invalid_field(r: Result<Nsga2<'_, impl Problem>, OptimError>) -> String {
    match r {
        Err(OptimError::Invalid(e)) => e.field,
        Err(e) => panic!("expected invalid input, got {e}"),
        Ok(_) => panic!("expected invalid input, got Ok"),
    }
}

#[test]
fn bad_input_gives_clear_errors_not_panics() {
    let zdt1 = Benchmark::by_name("zdt1").unwrap();
    for pop in [0, 2, 7, 101] {
        let f = invalid_field(Nsga2::new(&zdt1, Nsga2Config::new(pop, 10, 1)));
        assert_eq!(f, "pop_size");
    }
    assert_eq!(
        invalid_field(Nsga2::new(&zdt1, Nsga2Config::new(10, 0, 1))),
        "generations"
    );
    for bounds in [
        vec![(0.0, 1.0), (1.0, 1.0)],
        vec![(2.0, 1.0)],
        vec![(f64::NAN, 1.0)],
        vec![(0.0, f64::INFINITY)],
        vec![],
    ] {
        let p = BadBounds(bounds);
        let f = invalid_field(Nsga2::new(&p, Nsga2Config::new(10, 10, 1)));
        assert!(f.starts_with("bounds"), "{f}");
    }
    let mut c = Nsga2Config::new(10, 10, 1);
    if let Encoding::Real(r) = &mut c.encoding {
        r.eta_c = -1.0;
    }
    assert_eq!(invalid_field(Nsga2::new(&zdt1, c)), "encoding.real.eta_c");
    let mut c = Nsga2Config::new(10, 10, 1);
    if let Encoding::Real(r) = &mut c.encoding {
        r.crossover_prob = 1.5;
    }
    assert_eq!(
        invalid_field(Nsga2::new(&zdt1, c)),
        "encoding.real.crossover_prob"
    );
    let mut c = Nsga2Config::paper_variant(10, 10, 1);
    if let Encoding::Binary(b) = &mut c.encoding {
        b.bits = 0;
    }
    assert_eq!(invalid_field(Nsga2::new(&zdt1, c)), "encoding.binary.bits");
    let mut c = Nsga2Config::new(10, 10, 1);
    c.reference_point = Some(vec![1.0]);
    assert_eq!(invalid_field(Nsga2::new(&zdt1, c)), "reference_point");
    // the message names the field, the value and the accepted range
    let e = Nsga2::new(&zdt1, Nsga2Config::new(7, 10, 1)).err().unwrap();
    let text = format!("{}: {}", e, std::error::Error::source(&e).unwrap());
    assert!(
        text.contains("`pop_size` = 7: expected an even number"),
        "{text}"
    );
}

#[test]
fn binary_variant_fronts_are_feasible_unique_and_reproducible() {
    for name in ["bnh", "osy"] {
        let p = Benchmark::by_name(name).unwrap();
        let a = run(&p, Nsga2Config::paper_variant(50, 100, 21));
        let b = in_pool(2, || run(&p, Nsga2Config::paper_variant(50, 100, 21)));
        assert_eq!(fingerprint(&a), fingerprint(&b));
        assert!(!a.front.is_empty());
        assert!(a.front.iter().all(|i| i.is_feasible()));
        for (i, u) in a.front.iter().enumerate() {
            for v in &a.front[i + 1..] {
                assert_ne!(u.x, v.x, "{name}: duplicate in the front");
            }
        }
        assert!(a
            .population
            .iter()
            .all(|i| i.genes.len() == p.bounds().len()));
    }
}

#[test]
fn observer_sees_every_generation_with_hypervolume() {
    let p = Benchmark::by_name("zdt1").unwrap();
    let mut config = Nsga2Config::new(20, 15, 2);
    config.reference_point = Some(vec![1.1, 1.1]);
    let mut seen = Vec::new();
    let mut obs = |r: &GenerationReport<'_>| {
        seen.push((r.generation, r.evaluations + r.cache_hits, r.hypervolume));
        assert_eq!(r.population.len(), 20);
        assert!(r.front.iter().all(|i| i.is_feasible()));
        ObserverAction::Continue
    };
    Nsga2::new(&p, config).unwrap().run(&mut obs).unwrap();
    assert_eq!(seen.len(), 15);
    for (k, (g, evals, hv)) in seen.iter().enumerate() {
        assert_eq!(*g, k + 1);
        assert_eq!(*evals, 20 * (k + 1));
        assert!(hv.is_some_and(|v| v.is_finite() && v >= 0.0));
    }
}

struct OneVar;

impl Problem for OneVar {
    type Error = Infallible;
    fn bounds(&self) -> Vec<(f64, f64)> {
        vec![(0.0, 1.0)]
    }
    fn num_objectives(&self) -> usize {
        2
    }
    fn evaluate(&self, x: &[f64]) -> Result<Evaluation, Infallible> {
        Ok(Evaluation::unconstrained(vec![x[0], 1.0 - x[0]]))
    }
}

#[test]
fn a_search_space_smaller_than_the_population_does_not_panic() {
    // 2 bits: only 4 distinct points for a population of 10
    let mut config = Nsga2Config::paper_variant(10, 20, 1);
    if let Encoding::Binary(b) = &mut config.encoding {
        b.bits = 2;
    }
    let r = run(&OneVar, config);
    assert!(r.population.len() <= 4);
    assert_eq!(r.front.len(), r.population.len());
    assert!(r.evaluations <= 4);
}
