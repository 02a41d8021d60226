//! Benchmark regression of the NSGA-II optimiser against the pymoo 0.6.2 anchor runs
//! (`tests/data/pymoo_anchor/`, nsga.md §4 and §6.2).
//!
//! The full suite (10 problems × 21 seeds × 25,000 evaluations) is `#[ignore]`d:
//! `cargo test --release --test optim_benchmarks -- --ignored --nocapture`. The default suite
//! runs a fast subset whose thresholds come from the anchor data at the same budget.

use ridecontrol::optim::benchmarks::Benchmark;
use ridecontrol::optim::indicators::{hypervolume, igd};
use ridecontrol::optim::{Nsga2, Nsga2Config, NullObserver};

const ANCHORS: &str = include_str!("data/pymoo_anchor/pymoo_anchor_results.json");

/// Per-seed hypervolumes of pymoo at `evals` evaluations.
fn anchor_hv(problem: &str, evals: usize) -> Vec<f64> {
    let v: serde_json::Value = serde_json::from_str(ANCHORS).expect("anchor JSON parses");
    v["problems"][problem]["at"][evals.to_string()]["per_seed_hv"]
        .as_array()
        .expect("per-seed values present")
        .iter()
        .map(|x| x.as_f64().expect("number"))
        .collect()
}

struct Outcome {
    hv: f64,
    igd: Option<f64>,
}

/// One run at pop 100 with the given number of generations (evaluations = 100·generations),
/// measured on the feasible non-dominated members of the final population.
fn run(problem: &Benchmark, seed: u64, generations: usize) -> Outcome {
    let mut config = Nsga2Config::new(100, generations, seed);
    config.parallel = false;
    let result = Nsga2::new(problem, config)
        .expect("valid configuration")
        .run(&mut NullObserver)
        .expect("run completes");
    assert_eq!(result.evaluations + result.cache_hits, 100 * generations);
    for ind in &result.front {
        assert!(
            ind.is_feasible(),
            "{}: infeasible point in the front",
            problem.name()
        );
    }
    // no duplicates in normalised x
    let bounds = ridecontrol::optim::Problem::bounds(problem);
    for (i, a) in result.front.iter().enumerate() {
        for b in &result.front[i + 1..] {
            let same =
                a.x.iter()
                    .zip(&b.x)
                    .zip(&bounds)
                    .all(|((u, v), (lo, hi))| ((u - v) / (hi - lo)).abs() <= 1e-12);
            assert!(!same, "{}: duplicate point in the front", problem.name());
        }
    }
    let pts: Vec<Vec<f64>> = result
        .front
        .iter()
        .map(|i| problem.indicator_space(&i.f))
        .collect();
    let hv = hypervolume(&pts, &problem.reference_point());
    let igd = problem.pareto_front(5000).map(|z| igd(&z, &pts));
    Outcome { hv, igd }
}

fn median(v: &[f64]) -> f64 {
    let mut s = v.to_vec();
    s.sort_by(|a, b| a.partial_cmp(b).expect("no NaN"));
    let n = s.len();
    if n % 2 == 1 {
        s[n / 2]
    } else {
        0.5 * (s[n / 2 - 1] + s[n / 2])
    }
}

/// Standard normal CDF (erfc by Numerical Recipes' Chebyshev fit, |error| < 1.2e-7).
fn normal_cdf(z: f64) -> f64 {
    let x = -z / std::f64::consts::SQRT_2;
    let t = 1.0 / (1.0 + 0.5 * x.abs());
    let y = t
        * (-x * x - 1.26551223
            + t * (1.00002368
                + t * (0.37409196
                    + t * (0.09678418
                        + t * (-0.18628806
                            + t * (0.27886807
                                + t * (-1.13520398
                                    + t * (1.48851587 + t * (-0.82215223 + t * 0.17087277)))))))))
            .exp();
    let erfc = if x >= 0.0 { y } else { 2.0 - y };
    0.5 * erfc
}

/// One-sided Mann-Whitney U test, H1: `ours` tends to be smaller than `theirs`. Normal
/// approximation with mid-ranks, tie correction and continuity correction; returns p.
fn mann_whitney_p_less(ours: &[f64], theirs: &[f64]) -> f64 {
    let (n1, n2) = (ours.len() as f64, theirs.len() as f64);
    let mut all: Vec<(f64, bool)> = ours.iter().map(|&v| (v, true)).collect();
    all.extend(theirs.iter().map(|&v| (v, false)));
    all.sort_by(|a, b| a.0.partial_cmp(&b.0).expect("no NaN"));
    let n = all.len();
    let mut ranks = vec![0.0; n];
    let mut tie_term = 0.0;
    let mut i = 0;
    while i < n {
        let mut j = i;
        while j + 1 < n && all[j + 1].0.to_bits() == all[i].0.to_bits() {
            j += 1;
        }
        let r = 0.5 * ((i + 1) as f64 + (j + 1) as f64);
        for rank in ranks.iter_mut().take(j + 1).skip(i) {
            *rank = r;
        }
        let t = (j - i + 1) as f64;
        tie_term += t * t * t - t;
        i = j + 1;
    }
    let r1: f64 = all
        .iter()
        .zip(&ranks)
        .filter(|(a, _)| a.1)
        .map(|(_, r)| r)
        .sum();
    let u1 = r1 - n1 * (n1 + 1.0) / 2.0;
    let nn = n1 + n2;
    let var = n1 * n2 / 12.0 * ((nn + 1.0) - tie_term / (nn * (nn - 1.0)));
    let z = (u1 - n1 * n2 / 2.0 + 0.5) / var.sqrt();
    normal_cdf(z)
}

#[test]
fn mann_whitney_known_cases() {
    // identical samples: p ≈ 0.5; clearly smaller: p tiny; clearly larger: p ≈ 1
    let a: Vec<f64> = (0..21).map(|i| i as f64).collect();
    let p = mann_whitney_p_less(&a, &a);
    assert!((p - 0.5).abs() < 0.05, "{p}");
    let lower: Vec<f64> = a.iter().map(|v| v - 100.0).collect();
    assert!(mann_whitney_p_less(&lower, &a) < 1e-6);
    assert!(mann_whitney_p_less(&a, &lower) > 0.999);
    approx::assert_relative_eq!(normal_cdf(0.0), 0.5, epsilon = 1e-7);
    approx::assert_relative_eq!(normal_cdf(1.959964), 0.975, epsilon = 1e-6);
}

/// How the per-seed values are checked (nsga.md §6.2).
enum PerSeed {
    All(f64),
    AtLeast(usize, f64),
}

struct Case {
    name: &'static str,
    median_hv: f64,
    per_seed: PerSeed,
    median_igd: Option<f64>,
    mann_whitney: bool,
}

fn check_case(case: &Case, seeds: u64, generations: usize) -> (f64, Option<f64>) {
    let problem = Benchmark::by_name(case.name).expect("known problem");
    let outcomes: Vec<Outcome> = (1..=seeds).map(|s| run(&problem, s, generations)).collect();
    let hvs: Vec<f64> = outcomes.iter().map(|o| o.hv).collect();
    let med = median(&hvs);
    let med_igd = outcomes
        .iter()
        .map(|o| o.igd)
        .collect::<Option<Vec<f64>>>()
        .map(|v| median(&v));
    let pymoo = anchor_hv(case.name, 100 * generations);
    println!(
        "{:>6}: median HV {:.5} (pymoo {:.5}), min {:.5} (pymoo {:.5}), median IGD {}",
        case.name,
        med,
        median(&pymoo),
        hvs.iter().cloned().fold(f64::INFINITY, f64::min),
        pymoo.iter().cloned().fold(f64::INFINITY, f64::min),
        med_igd.map_or("n/a".to_string(), |v| format!("{v:.5}")),
    );
    assert!(
        med >= case.median_hv,
        "{}: median HV {med} < {}",
        case.name,
        case.median_hv
    );
    match case.per_seed {
        PerSeed::All(min) => {
            for (s, hv) in hvs.iter().enumerate() {
                assert!(*hv >= min, "{} seed {}: HV {hv} < {min}", case.name, s + 1);
            }
        }
        PerSeed::AtLeast(k, min) => {
            let good = hvs.iter().filter(|&&hv| hv >= min).count();
            println!("        {good}/{} seeds with HV ≥ {min}", hvs.len());
            assert!(good >= k, "{}: {good} seeds ≥ {min}, need {k}", case.name);
        }
    }
    if let (Some(limit), Some(v)) = (case.median_igd, med_igd) {
        assert!(v <= limit, "{}: median IGD {v} > {limit}", case.name);
    }
    if case.mann_whitney {
        let p = mann_whitney_p_less(&hvs, &pymoo);
        println!("        Mann-Whitney p(ours < pymoo) = {p:.4}");
        assert!(p >= 0.01, "{}: worse than pymoo (p = {p})", case.name);
    }
    (med, med_igd)
}

/// nsga.md §6.2, all ten problems at 25,000 evaluations, 21 seeds.
#[test]
#[ignore = "heavy: 210 runs of 25,000 evaluations (about a minute in release)"]
fn validate_pymoo_anchor_benchmarks_25k() {
    use PerSeed::*;
    let cases = [
        Case {
            name: "zdt1",
            median_hv: 0.8690,
            per_seed: All(0.8670),
            median_igd: Some(0.0055),
            mann_whitney: true,
        },
        Case {
            name: "zdt2",
            median_hv: 0.5355,
            per_seed: All(0.5340),
            median_igd: Some(0.0055),
            mann_whitney: true,
        },
        Case {
            name: "zdt3",
            median_hv: 1.3265,
            per_seed: All(1.3250),
            median_igd: Some(0.0060),
            mann_whitney: true,
        },
        Case {
            name: "zdt4",
            median_hv: 0.8600,
            per_seed: AtLeast(19, 0.8500),
            median_igd: Some(0.0080),
            mann_whitney: true,
        },
        Case {
            name: "zdt6",
            median_hv: 0.4920,
            per_seed: All(0.4900),
            median_igd: Some(0.0095),
            mann_whitney: true,
        },
        Case {
            name: "dtlz2",
            median_hv: 0.6950,
            per_seed: All(0.6850),
            median_igd: Some(0.0760),
            mann_whitney: true,
        },
        Case {
            name: "bnh",
            median_hv: 1.0190,
            per_seed: All(1.0180),
            median_igd: Some(0.0060),
            mann_whitney: true,
        },
        Case {
            name: "srn",
            median_hv: 0.7415,
            per_seed: All(0.7400),
            median_igd: None,
            mann_whitney: true,
        },
        Case {
            name: "tnk",
            median_hv: 0.5140,
            per_seed: All(0.5120),
            median_igd: Some(0.0050),
            mann_whitney: true,
        },
        Case {
            name: "osy",
            median_hv: 0.9400,
            per_seed: AtLeast(17, 0.9300),
            median_igd: None,
            mann_whitney: false,
        },
    ];
    for case in &cases {
        check_case(case, 21, 250);
    }
}

/// nsga.md §6.2 extra check: ZDT1 median HV at 10,000 evaluations ≥ 0.83 (pymoo 0.847).
#[test]
#[ignore = "heavy: 21 runs"]
fn validate_pymoo_anchor_zdt1_10k() {
    let case = Case {
        name: "zdt1",
        median_hv: 0.83,
        per_seed: PerSeed::All(0.0),
        median_igd: None,
        mann_whitney: true,
    };
    check_case(&case, 21, 100);
}

/// Fast subset for the default suite: 5 seeds of ZDT1 and TNK at 10,000 evaluations.
///
/// Thresholds from the pymoo per-seed values at 10k: the median of 5 must reach pymoo's
/// 10th percentile (ZDT1 0.8402, TNK 0.5119; an implementation equivalent to pymoo misses
/// that with probability < 1 %), and every seed must reach pymoo's minimum less two standard
/// deviations (ZDT1 0.8368 − 2·0.0041, TNK 0.51183 − 2·0.00054).
#[test]
fn regress_fast_subset_zdt1_tnk_10k() {
    let zdt1 = Case {
        name: "zdt1",
        median_hv: 0.8402,
        per_seed: PerSeed::All(0.8286),
        median_igd: None,
        mann_whitney: false,
    };
    check_case(&zdt1, 5, 100);
    let tnk = Case {
        name: "tnk",
        median_hv: 0.5119,
        per_seed: PerSeed::All(0.5107),
        median_igd: None,
        mann_whitney: false,
    };
    check_case(&tnk, 5, 100);
}

/// Fast subset: 3 seeds of ZDT1 at the full 25,000 evaluations against the §6.2 per-seed floor.
#[test]
fn regress_fast_subset_zdt1_25k() {
    let case = Case {
        name: "zdt1",
        median_hv: 0.8690,
        per_seed: PerSeed::All(0.8670),
        median_igd: Some(0.0055),
        mann_whitney: false,
    };
    check_case(&case, 3, 250);
}

/// Hypervolumes of the paper's variant (binary coding, two-point crossover 0.8, bit-flip
/// 0.1 per 30-bit variable, penalty fitness; pop 50, 500 generations) for seeds 1..=21.
fn paper_variant_hvs(name: &str) -> Vec<f64> {
    let problem = Benchmark::by_name(name).expect("known problem");
    (1..=21)
        .map(|seed| {
            let mut config = Nsga2Config::paper_variant(50, 500, seed);
            config.parallel = false;
            let r = Nsga2::new(&problem, config)
                .expect("valid configuration")
                .run(&mut NullObserver)
                .expect("run completes");
            assert_eq!(r.evaluations + r.cache_hits, 25_000);
            assert!(r.front.iter().all(|i| i.is_feasible()));
            let pts: Vec<Vec<f64>> = r
                .front
                .iter()
                .map(|i| problem.indicator_space(&i.f))
                .collect();
            hypervolume(&pts, &problem.reference_point())
        })
        .collect()
}

/// nsga.md §6.3 paper-replication mode: no external anchor exists, so the 21-seed figures
/// are recorded as golden regression values. A change here means the variant's behaviour
/// changed: investigate, then re-record deliberately. Recorded 2026-12-13; re-recorded
/// 2026-12-24 when the tournament permutations moved to `rand`'s shuffle (a new realisation of
/// every run: medians +1.4e-4 on BNH and +4.4e-5 on ZDT1, extremes within 1.4e-3, inside the
/// seed-to-seed spread; the anchored problems stay non-inferior to pymoo).
#[test]
#[ignore = "heavy: 42 runs of 25,000 evaluations"]
fn regress_paper_variant_bnh_zdt1_golden() {
    // (problem, median, min, max) recorded with this test's --nocapture output
    let golden = [
        ("bnh", 1.012899384446, 1.009663203052, 1.014537086111),
        ("zdt1", 0.863373285339, 0.862115737128, 0.865066955708),
    ];
    let got: Vec<(f64, f64, f64)> = golden
        .iter()
        .map(|(name, ..)| {
            let hvs = paper_variant_hvs(name);
            let m = median(&hvs);
            let mn = hvs.iter().cloned().fold(f64::INFINITY, f64::min);
            let mx = hvs.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
            println!("paper variant {name}: median {m:.12}, min {mn:.12}, max {mx:.12}");
            (m, mn, mx)
        })
        .collect();
    for ((name, med, lo, hi), (m, mn, mx)) in golden.iter().zip(got) {
        for (g, want) in [(m, med), (mn, lo), (mx, hi)] {
            assert!((g - want).abs() <= 1e-9, "{name}: {g} vs golden {want}");
        }
    }
}

/// CONSTR has no pymoo anchor: a sanity check only. Three seeds at 25,000 evaluations must
/// reach 98 % of the hypervolume of the analytic front (the anchored 2-D constrained problems
/// reach 99.1-99.5 % with 100 points, nsga.md §4), and IGD to that front below 0.01.
#[test]
fn constr_approaches_its_analytic_front() {
    let problem = Benchmark::by_name("constr").unwrap();
    let hv_true = hypervolume(
        &problem.pareto_front(5000).unwrap(),
        &problem.reference_point(),
    );
    for seed in 1..=3 {
        let o = run(&problem, seed, 250);
        println!(
            "constr seed {seed}: HV {:.5} of {hv_true:.5}, IGD {:?}",
            o.hv, o.igd
        );
        assert!(
            o.hv >= 0.98 * hv_true,
            "seed {seed}: {} < 0.98·{hv_true}",
            o.hv
        );
        assert!(o.igd.unwrap() < 0.01);
    }
}
