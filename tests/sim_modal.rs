//! The modal (real block-diagonal) form of the exact stepper's linear algebra: the
//! decomposition itself on the project's plants, and the modal stepper against the dense one.

use nalgebra::DMatrix;
use ridecontrol::model::expm::real_modal;
use ridecontrol::model::synthetic::SyntheticHull;
use ridecontrol::model::{
    constant_coefficient, fluid_memory, FitOptions, FrozenFrequency, MeasurePoint, Plant,
};
use std::f64::consts::PI;

fn grid(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| (lo.ln() + (hi / lo).ln() * i as f64 / (n - 1) as f64).exp())
        .collect()
}

/// The synthetic-hull plants of `benches/sim.rs` (fluid memory, constant coefficient).
fn synthetic_plants() -> (Plant, Plant) {
    let hull = SyntheticHull::default();
    let db = hull.database(10.0, PI, &grid(0.35, 1.45, 30), &grid(0.1, 15.0, 120));
    let pts = [
        MeasurePoint::new("bow", 18.0),
        MeasurePoint::new("cg", 0.0),
        MeasurePoint::new("stern", -17.0),
    ];
    let (fm, _) = fluid_memory(&db, &FitOptions::default(), &pts).expect("fit");
    let cc = constant_coefficient(&db, &FrozenFrequency::Given(1.5), &pts).expect("plant");
    (fm, cc)
}

/// The run plants (with the surfaces' linear terms) of a scenario file.
fn scenario_plant(
    name: &str,
    choice: ridecontrol::scenario::run::PlantChoice,
) -> Option<ridecontrol::scenario::run::PreparedRun> {
    use ridecontrol::scenario::run::{prepare_run, RunSettings};
    use ridecontrol::scenario::{Scenario, ScenarioFile};
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
    let file: ScenarioFile =
        serde_json::from_str(&std::fs::read_to_string(dir.join(name)).ok()?).ok()?;
    let hull: Option<ridecontrol::hull::HullFile> = file.hull_file().map(|h| {
        serde_json::from_str(&std::fs::read_to_string(dir.join(h)).expect("hull")).expect("hull")
    });
    let scenario = Scenario::new(&file, hull.as_ref()).ok()?;
    let db = ridecontrol::hydro::database(&scenario).ok()?;
    let mut run = RunSettings::new(&file, &scenario).ok()?;
    run.plant = choice;
    prepare_run(&db, &run, None, false).ok()
}

fn describe(label: &str, a: &DMatrix<f64>) {
    match real_modal(a) {
        Some(m) => {
            let minsep = {
                let mut s = f64::INFINITY;
                for i in 0..m.lambda.len() {
                    for j in 0..i {
                        s = s.min((m.lambda[i] - m.lambda[j]).norm());
                    }
                }
                s
            };
            eprintln!(
                "{label}: n = {}, pairs = {}, cond1(V) = {:.3e}, residual = {:.2e}, min |λi−λj| = {minsep:.3e}, max|λ| = {:.3e}",
                a.nrows(),
                m.pairs,
                m.cond1,
                m.residual,
                m.lambda.iter().map(|l| l.norm()).fold(0.0, f64::max)
            );
        }
        None => eprintln!("{label}: no modal form"),
    }
}

/// The conditioning of the modal basis on the project's plants (a report, run with
/// `--ignored --nocapture`).
#[test]
#[ignore]
fn report_modal_conditioning_of_the_project_plants() {
    use ridecontrol::scenario::run::PlantChoice;
    let (fm, cc) = synthetic_plants();
    describe("synthetic FM", &fm.a);
    describe("synthetic CC", &cc.a);
    for name in [
        "wpc_sea_state5_rcs.json",
        "wpc_sea_state5_naked.json",
        "wpc_fn04_head.json",
        "wpc_fn05_head.json",
        "wpc_regular_fn04_rcs.json",
        "wpc_regular_fn05_rcs.json",
        "paper_case_irregular.json",
        "paper_case1.json",
        "paper_case2.json",
        "wigley3.json",
    ] {
        for choice in [PlantChoice::FluidMemory, PlantChoice::ConstantCoefficient] {
            match scenario_plant(name, choice) {
                Some(p) => {
                    describe(&format!("{name} {choice:?} (run plant)"), &p.plant.a);
                    describe(&format!("{name} {choice:?} (hull plant)"), &p.hull_plant.a);
                }
                None => eprintln!("{name} {choice:?}: not built"),
            }
        }
    }
}
