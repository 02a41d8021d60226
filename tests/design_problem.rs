//! The ride-control design problem on the synthetic model-scale WPC database: tuning,
//! optimisation (feasibility, non-dominance, reproducibility, thread-count independence,
//! resume) and input validation.

use ridecontrol::design::report::pareto_set;
use ridecontrol::design::synthetic::model_wpc_database;
use ridecontrol::design::{
    tune, ControllerGains, Design, DesignBounds, FeedbackGains, FrequencyDomainEvaluator, Limits,
    Objective, RideControlProblem, SeaSpec,
};
use ridecontrol::optim::sort::dominates;
use ridecontrol::optim::{Nsga2, Nsga2Config, NullObserver, ObserverAction, Problem};

fn gains() -> ControllerGains {
    ControllerGains {
        tfoil: FeedbackGains {
            pitch_up_rate_s: 0.2,
            ..FeedbackGains::default()
        },
        tab: FeedbackGains {
            pitch_up_rate_s: -0.1,
            ..FeedbackGains::default()
        },
    }
}

fn problem(sea: SeaSpec, co_design: bool) -> RideControlProblem<FrequencyDomainEvaluator> {
    let ev = FrequencyDomainEvaluator::new(model_wpc_database(0.4), sea, Limits::default(), None)
        .unwrap();
    RideControlProblem::new(
        ev,
        vec![Objective::Heave, Objective::Pitch],
        DesignBounds::default(),
        gains(),
        co_design,
    )
    .unwrap()
}

fn regular() -> SeaSpec {
    SeaSpec::Regular {
        wavelength_over_length: 1.0,
        amplitude_m: 0.02,
    }
}

fn irregular() -> SeaSpec {
    SeaSpec::Irregular { hs_m: 0.1134 }
}

fn max_g(g: &[f64]) -> f64 {
    g.iter().copied().fold(f64::NEG_INFINITY, f64::max)
}

#[test]
fn tuning_improves_the_objective_within_the_limits() {
    for sea in [regular(), irregular()] {
        let p = problem(sea, false);
        let start = Design {
            l_t_m: 1.0,
            at_m2: 0.02,
            af_m2: 0.02,
            gains: gains(),
        };
        let r = tune(&p, &start, &DesignBounds::default(), 200).unwrap();
        assert!(max_g(&r.before_g) <= 0.0, "the start is feasible");
        assert!(
            max_g(&r.after_g) <= 0.0,
            "tuned gains break a constraint: {:?}",
            r.after_g
        );
        assert!(
            r.after_j < 0.95 * r.before_j,
            "J {} -> {}",
            r.before_j,
            r.after_j
        );
        assert!(r.evaluations <= 200 + 4);
        // The tuned design evaluates to the reported objectives.
        let (_, e) = p.evaluate_design(&r.after).unwrap();
        assert_eq!(e.objectives, r.after_f);
        // Deterministic.
        let again = tune(&p, &start, &DesignBounds::default(), 200).unwrap();
        assert_eq!(again.after, r.after);
    }
}

#[test]
fn tight_angle_limit_binds_during_tuning() {
    // With a 1° T-foil limit the tuned gains must respect it (the constraint is active).
    let limits = Limits {
        tfoil_max_deg: 1.0,
        ..Limits::default()
    };
    let ev =
        FrequencyDomainEvaluator::new(model_wpc_database(0.4), regular(), limits, None).unwrap();
    let start = Design {
        l_t_m: 1.0,
        at_m2: 0.02,
        af_m2: 0.02,
        gains: ControllerGains::default(),
    };
    let p = RideControlProblem::new(
        ev,
        vec![Objective::Heave, Objective::Pitch],
        DesignBounds::default(),
        start.gains,
        false,
    )
    .unwrap();
    let r = tune(&p, &start, &DesignBounds::default(), 300).unwrap();
    let (after, _) = p.evaluate_design(&r.after).unwrap();
    // The constraint is the fraction of the time beyond the limit (≤ the 0.3 % tolerance):
    // for a sinusoid of amplitude A, (2/π) acos(1°/A) ≤ tol, i.e. A ≤ 1°/cos(π tol/2).
    let tol = limits.saturation_tolerance;
    assert!(after.tfoil_saturation_fraction <= tol * (1.0 + 1e-9));
    let a_max = 1.0 / (std::f64::consts::FRAC_PI_2 * tol).cos();
    assert!(
        after.tfoil_peak_deg <= a_max + 1e-9,
        "T-foil peak {}° (limit 1°, amplitude allowed by the tolerance {a_max}°)",
        after.tfoil_peak_deg
    );
    assert!(after.tfoil_peak_deg > 0.9, "the limit binds");
    assert!(r.after_j < r.before_j);
}

fn run(
    p: &RideControlProblem<FrequencyDomainEvaluator>,
    threads: usize,
) -> ridecontrol::optim::Nsga2Result {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(|| {
            Nsga2::new(p, Nsga2Config::new(20, 10, 7))
                .unwrap()
                .run(&mut NullObserver)
                .unwrap()
        })
}

#[test]
fn pareto_points_are_feasible_non_dominated_and_reproducible() {
    for (sea, co) in [(regular(), true), (irregular(), false), (irregular(), true)] {
        let p = problem(sea, co);
        let r1 = run(&p, 1);
        let r2 = run(&p, 2);
        assert_eq!(r1.archive, r2.archive, "thread count changed the run");
        let idx = pareto_set(&r1.archive);
        assert!(!idx.is_empty());
        for &i in &idx {
            let rec = &r1.archive[i];
            assert!(
                rec.g.iter().all(|&g| g <= 0.0),
                "infeasible Pareto point {rec:?}"
            );
            for other in r1.archive.iter().filter(|o| o.cv <= 0.0) {
                assert!(!dominates(&other.f, &rec.f), "dominated within the archive");
            }
            let e = p.evaluate(&rec.x).unwrap();
            assert_eq!(e.objectives, rec.f);
            assert_eq!(e.constraints, rec.g);
        }
    }
}

#[test]
fn resume_gives_the_same_front() {
    let p = problem(irregular(), true);
    let dir = tempfile::tempdir().unwrap();
    let ck = dir.path().join("ck.json");
    let full = Nsga2::new(&p, Nsga2Config::new(20, 10, 3))
        .unwrap()
        .run(&mut NullObserver)
        .unwrap();
    let mut stop = |r: &ridecontrol::optim::GenerationReport<'_>| {
        if r.generation >= 4 {
            ObserverAction::Stop
        } else {
            ObserverAction::Continue
        }
    };
    let part = Nsga2::new(&p, Nsga2Config::new(20, 10, 3))
        .unwrap()
        .with_checkpoint(&ck)
        .run(&mut stop)
        .unwrap();
    assert!(part.generations < 10);
    let resumed = Nsga2::resume(&p, &ck)
        .unwrap()
        .run(&mut NullObserver)
        .unwrap();
    assert_eq!(resumed.front, full.front);
    // Another problem (other sea) refuses the checkpoint.
    let other = problem(regular(), true);
    assert!(Nsga2::resume(&other, &ck).is_err());
}

#[test]
fn optimised_designs_reduce_heave_and_pitch_against_the_naked_hull() {
    for sea in [regular(), irregular()] {
        let p = problem(sea, false);
        let r = run(&p, 2);
        let (_, naked) = p.evaluate_design(&Design::naked()).unwrap();
        for &i in &pareto_set(&r.archive) {
            let f = &r.archive[i].f;
            assert!(
                f[0] < naked.objectives[0] && f[1] < naked.objectives[1],
                "{f:?} vs {:?}",
                naked.objectives
            );
        }
    }
}

#[test]
fn frequency_domain_naked_response_matches_the_rao_module() {
    // With no surfaces the regular-wave objectives are the naked-hull RAOs at λ/L = 1.
    let db = model_wpc_database(0.4);
    let ev = FrequencyDomainEvaluator::new(db.clone(), regular(), Limits::default(), None).unwrap();
    let r = ridecontrol::design::MotionEvaluator::response(&ev, &Design::naked()).unwrap();
    let raos = ridecontrol::hydro::rao::raos(&db);
    // Bracketing RAO points: the interpolated value lies between them (coefficients are
    // interpolated, not the RAOs, so only a bracket holds exactly).
    let j = raos
        .iter()
        .position(|p| p.wavelength_over_length < 1.0)
        .unwrap();
    let (a, b) = (&raos[j - 1], &raos[j]);
    let (lo, hi) = (
        a.heave_amplitude.min(b.heave_amplitude),
        a.heave_amplitude.max(b.heave_amplitude),
    );
    assert!(
        r.heave > 0.9 * lo && r.heave < 1.1 * hi,
        "{} not near [{lo}, {hi}]",
        r.heave
    );
}

#[test]
fn bad_bounds_and_objectives_are_rejected() {
    let ev = || {
        FrequencyDomainEvaluator::new(model_wpc_database(0.4), regular(), Limits::default(), None)
            .unwrap()
    };
    let obj = vec![Objective::Heave, Objective::Pitch];
    for b in [
        DesignBounds {
            at_m2: (-0.01, 0.08),
            ..DesignBounds::default()
        },
        DesignBounds {
            af_m2: (0.0, 0.08),
            ..DesignBounds::default()
        },
        DesignBounds {
            l_t_m: (-0.5, 2.0),
            ..DesignBounds::default()
        },
        DesignBounds {
            l_t_m: (0.5, 5.0),
            ..DesignBounds::default()
        },
        DesignBounds {
            l_t_m: (1.0, 0.5),
            ..DesignBounds::default()
        },
    ] {
        let e = RideControlProblem::new(ev(), obj.clone(), b, gains(), false)
            .err()
            .expect("accepted bad bounds");
        assert!(e.to_string().contains("design.bounds"), "{e}");
    }
    assert!(Objective::parse("drag")
        .unwrap_err()
        .to_string()
        .contains("drag"));
    assert!(FrequencyDomainEvaluator::new(
        model_wpc_database(0.4),
        SeaSpec::Irregular { hs_m: -1.0 },
        Limits::default(),
        None
    )
    .is_err());
}

/// With the `appendage_drag` objective the areas get a price: the Pareto set spreads over the
/// area box instead of sitting at the upper bounds (the heave/pitch-only optimum), and its
/// least-drag end has smaller foils and tabs than its least-pitch end. The drag itself is the
/// `design::drag` model of the same surfaces (0 for the naked hull).
#[test]
fn appendage_drag_puts_a_price_on_area() {
    let ev =
        FrequencyDomainEvaluator::new(model_wpc_database(0.4), regular(), Limits::default(), None)
            .unwrap();
    let p = RideControlProblem::new(
        ev,
        vec![Objective::Heave, Objective::Pitch, Objective::AppendageDrag],
        DesignBounds::default(),
        gains(),
        false,
    )
    .unwrap();
    let (naked, _) = p.evaluate_design(&Design::naked()).unwrap();
    assert!(
        naked.appendage_drag_n.abs() < f64::MIN_POSITIVE,
        "naked drag {}",
        naked.appendage_drag_n
    );
    let r = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap()
        .install(|| {
            Nsga2::new(&p, Nsga2Config::new(24, 15, 5))
                .unwrap()
                .run(&mut NullObserver)
                .unwrap()
        });
    let idx = pareto_set(&r.archive);
    let recs: Vec<_> = idx.iter().map(|&i| &r.archive[i]).collect();
    let area = |x: &[f64]| x[1] + x[2];
    let (lo, hi) = recs.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), rec| {
        (lo.min(area(&rec.x)), hi.max(area(&rec.x)))
    });
    let box_max = 2.0 * DesignBounds::default().at_m2.1;
    assert!(lo < 0.5 * box_max, "least total area on the front {lo} m²");
    assert!(
        hi > lo + 0.25 * box_max,
        "the front spans {lo}..{hi} m² only"
    );
    let least_drag = recs
        .iter()
        .min_by(|a, b| a.f[2].total_cmp(&b.f[2]))
        .unwrap();
    let least_pitch = recs
        .iter()
        .min_by(|a, b| a.f[1].total_cmp(&b.f[1]))
        .unwrap();
    assert!(area(&least_drag.x) < area(&least_pitch.x));
    assert!(least_drag.f[1] > least_pitch.f[1]);
    for rec in &recs {
        let (resp, e) = p.evaluate_design(&p.design(&rec.x)).unwrap();
        assert_eq!(e.objectives[2].to_bits(), resp.appendage_drag_n.to_bits());
        assert!(resp.appendage_drag_n > 0.0);
    }
}
