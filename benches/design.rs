//! Design-evaluation speed: one NSGA-II generation of 50 designs (the paper's population) on
//! the irregular sea, frequency-domain evaluator, synthetic 60-frequency WPC database; and
//! the two parts of one evaluation (response, stability constraints).
//!
//! Time-domain evaluator (`design_td/*`): the paper's irregular case as `ridecontrol optimize`
//! simulates it (the run sections of `scenarios/paper_case_irregular.json`: strip-theory
//! database on demihull sections, constant-coefficient plant, 200 components, 600 s at
//! dt = 0.01 s, PID at 100 Hz, servo lag, rate and angle limits; objectives heave and pitch,
//! so no accelerations are evaluated), 20 random designs in the default bounds evaluated
//! serially (`designs_per_s` = 20 / time; 25,000 designs on 2 cores take 12,500 /
//! designs_per_s seconds), the same with the fluid-memory plant of `wpc_sea_state5_rcs.json`
//! (30 states) and every metric (`*_fluid_memory_all_metrics`), and one design with a
//! one-step run (the per-design set-up: plant terms, matrix exponential, wave-bank solves,
//! controller).
//!
//! The bundled defaults (`design_paper/*`): the problem `ridecontrol optimize
//! scenarios/paper_case_irregular.json` solves, built by `DesignSetup::design_problem` (co-design
//! of the gains within their physical bounds, objectives heave, pitch and appendage drag with the
//! induced drag from the simulated lift, saturation-time constraints), 20 random points of its
//! box evaluated serially (`25,000 designs on 2 cores` = 12,500 × the time per design); and the
//! 6-condition operational profile `scenarios/wpc_profile_ss456.json` (fluid-memory plant, six
//! databases built once), 2 points.

mod common;

use criterion::{criterion_group, criterion_main, Criterion};
use ridecontrol::design::synthetic::model_wpc_database;
use ridecontrol::design::{analyse, FreezeFrequency};
use ridecontrol::design::{
    surfaces, ControllerGains, Design, DesignBounds, FeedbackGains, FrequencyDomainEvaluator,
    Limits, MotionEvaluator, Objective, RideControlProblem, SeaSpec,
};
use ridecontrol::optim::Problem;
use ridecontrol::rng::Rng;
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let db = model_wpc_database(0.598);
    let ev = FrequencyDomainEvaluator::new(
        db.clone(),
        SeaSpec::Irregular { hs_m: 0.1134 },
        Limits::default(),
        None,
    )
    .unwrap();
    let gains = ControllerGains {
        tfoil: FeedbackGains {
            pitch_up_rate_s: 0.2,
            ..FeedbackGains::default()
        },
        tab: FeedbackGains {
            pitch_up_rate_s: -0.1,
            ..FeedbackGains::default()
        },
    };
    let p = RideControlProblem::new(
        ev.clone(),
        vec![Objective::Heave, Objective::Pitch],
        DesignBounds::default(),
        gains,
        false,
    )
    .unwrap();
    let mut rng = Rng::new(1);
    let xs: Vec<Vec<f64>> = (0..50)
        .map(|_| {
            p.bounds()
                .iter()
                .map(|&(lo, hi)| lo + (hi - lo) * rng.uniform())
                .collect()
        })
        .collect();
    c.bench_function("design/generation_50_irregular_serial", |b| {
        b.iter(|| {
            for x in &xs {
                black_box(p.evaluate(x).unwrap());
            }
        })
    });
    let d = Design {
        l_t_m: 1.5,
        at_m2: 0.04,
        af_m2: 0.03,
        gains,
    };
    c.bench_function("design/response_only", |b| {
        b.iter(|| black_box(ev.response(black_box(&d)).unwrap()))
    });
    let s = surfaces(&d, db.x_transom_m).unwrap();
    c.bench_function("design/stability_only", |b| {
        b.iter(|| black_box(analyse(&db, black_box(&s), FreezeFrequency::default()).unwrap()))
    });
}

fn bench_time_domain(c: &mut Criterion) {
    use ridecontrol::design::TimeDomainEvaluator;
    let load = |name: &str, duration: Option<f64>| {
        common::bundled_scenario(name, |file| {
            if let (Some(d), Some(s)) = (duration, file.simulation.as_mut()) {
                s.duration_s = d;
                s.ramp_s = 0.0;
            }
        })
    };
    let (file, scenario) = load("paper_case_irregular.json", None);
    let db = ridecontrol::hydro::database(&scenario.hydro_input()).expect("database");
    let heave_pitch = [Objective::Heave, Objective::Pitch];
    let ev = TimeDomainEvaluator::new(db.clone(), &file, &scenario, None, Limits::default())
        .expect("evaluator")
        .with_objectives(&heave_pitch);
    let (file1, scenario1) = load("paper_case_irregular.json", Some(0.01));
    let ev1 = TimeDomainEvaluator::new(db, &file1, &scenario1, None, Limits::default())
        .expect("evaluator")
        .with_objectives(&heave_pitch);
    let (file_fm, scenario_fm) = load("wpc_sea_state5_rcs.json", None);
    let db_fm = ridecontrol::hydro::database(&scenario_fm.hydro_input()).expect("database");
    let ev_fm = TimeDomainEvaluator::new(db_fm, &file_fm, &scenario_fm, None, Limits::default())
        .expect("evaluator");
    let b = DesignBounds::default();
    let mut rng = Rng::new(7);
    let mut pick = |(lo, hi): (f64, f64)| lo + (hi - lo) * rng.uniform();
    let designs: Vec<Design> = (0..20)
        .map(|_| Design {
            l_t_m: pick(b.l_t_m),
            at_m2: pick(b.at_m2),
            af_m2: pick(b.af_m2),
            gains: ControllerGains {
                tfoil: FeedbackGains {
                    pitch_up_rate_s: 0.3,
                    ..FeedbackGains::default()
                },
                tab: FeedbackGains {
                    pitch_up_rate_s: -0.2,
                    ..FeedbackGains::default()
                },
            },
        })
        .collect();
    let mut g = c.benchmark_group("design_td");
    g.sample_size(10);
    g.bench_function("20_designs_600s_serial", |bch| {
        bch.iter(|| {
            for d in &designs {
                black_box(ev.response(d).expect("response"));
            }
        })
    });
    g.bench_function("20_designs_600s_serial_fluid_memory_all_metrics", |bch| {
        bch.iter(|| {
            for d in &designs {
                black_box(ev_fm.response(d).expect("response"));
            }
        })
    });
    g.bench_function("one_design_setup_only", |bch| {
        bch.iter(|| black_box(ev1.response(&designs[0]).expect("response")))
    });
    g.finish();
}

fn bench_paper_defaults(c: &mut Criterion) {
    use ridecontrol::design::setup::{DesignOptions, DesignSetup};
    use ridecontrol::scenario::load::LoadedScenario;
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
    let setup = |name: &str| {
        DesignSetup::new(LoadedScenario::from_path(&root.join(name)).expect("scenario"))
            .expect("setup")
    };
    let paper = setup("paper_case_irregular.json");
    let p = paper
        .design_problem(&DesignOptions::default())
        .expect("problem");
    let mut rng = Rng::new(11);
    let xs: Vec<Vec<f64>> = (0..20)
        .map(|_| {
            p.bounds()
                .iter()
                .map(|&(lo, hi)| lo + (hi - lo) * rng.uniform())
                .collect()
        })
        .collect();
    let profile = setup("wpc_profile_ss456.json");
    let pp = profile
        .design_problem(&DesignOptions::default())
        .expect("profile problem");
    let mut g = c.benchmark_group("design_paper");
    g.sample_size(10);
    g.bench_function("20_designs_600s_serial_bundled_defaults", |b| {
        b.iter(|| {
            for x in &xs {
                // A design that the physics rejects (diverged run) is part of a search too.
                let _ = black_box(p.evaluate(x));
            }
        })
    });
    g.bench_function("2_designs_profile_6_conditions_serial", |b| {
        b.iter(|| {
            for x in &xs[..2] {
                let _ = black_box(pp.evaluate(x));
            }
        })
    });
    g.finish();
}

criterion_group!(benches, bench, bench_time_domain, bench_paper_defaults);
criterion_main!(benches);
