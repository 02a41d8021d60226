//! Design that means something, on the paper's irregular case (reduced for the default
//! suite: coarser strip sections, 60 components, 60 s runs):
//!
//! - co-design with physical gain bounds and the appendage drag (the bundled defaults) give a
//!   Pareto set of distinct designs inside the box, and the saturation constraints measured on
//!   the simulated commands bind in the search;
//! - 1 and 2 threads give the same archive; a run stopped and resumed gives the same archive;
//! - an operational profile's objective is the weighted mean of its conditions, each
//!   condition bit for bit what `ridecontrol run` gives on the condition's scenario;
//! - a full-scale run's comfort equals the model run's reported at full scale;
//! - bad profiles exit 2 naming the field and write nothing.

use ridecontrol::design::setup::{DesignOptions, DesignSetup};
use ridecontrol::design::{Aggregate, Design, MotionEvaluator};
use ridecontrol::optim::{Nsga2, Nsga2Config, NullObserver, ObserverAction, Problem, Record};
use ridecontrol::scenario::load::LoadedScenario;
use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// The binary; `RIDECONTROL_TEST_BIN` overrides the shared one (other worktrees rebuild it).
fn bin() -> Command {
    Command::new(
        std::env::var("RIDECONTROL_TEST_BIN")
            .unwrap_or_else(|_| env!("CARGO_BIN_EXE_ridecontrol").into()),
    )
}

/// `scenarios/paper_case_irregular.json` with its bundled design defaults, reduced in cost.
fn reduced_paper_case() -> serde_json::Value {
    let text = std::fs::read_to_string(root().join("scenarios/paper_case_irregular.json")).unwrap();
    let mut s: serde_json::Value = serde_json::from_str(&text).unwrap();
    s["vessel"]["hull_file"] = root()
        .join("scenarios/hulls/wpc_model.json")
        .to_string_lossy()
        .into_owned()
        .into();
    s["hydro"] = serde_json::json!({"stations": 21, "panels_per_side": 12, "frequencies": 24,
        "omega_max_rad_s": 14.0, "interaction": false});
    s["sea"]["components"] = 60.into();
    s["simulation"]["duration_s"] = 60.0.into();
    s["simulation"]["ramp_s"] = 5.0.into();
    s
}

fn setup_of(v: &serde_json::Value, dir: &Path) -> DesignSetup {
    let loaded =
        LoadedScenario::from_text(&serde_json::to_string(v).unwrap(), "<test>", dir).unwrap();
    DesignSetup::new(loaded).unwrap()
}

fn inside(x: f64, (lo, hi): (f64, f64)) -> bool {
    x > lo + 1e-9 * (hi - lo) && x < hi - 1e-9 * (hi - lo)
}

fn run_search(
    problem: &impl Problem<Error = ridecontrol::design::DesignError>,
    pop: usize,
    gens: usize,
    threads: usize,
) -> Vec<Record> {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(|| {
            Nsga2::new(problem, Nsga2Config::new(pop, gens, 3))
                .unwrap()
                .run(&mut NullObserver)
                .unwrap()
                .archive
        })
}

/// The trade-off checks shared by the default-suite and the full test.
fn assert_trade_off(problem: &impl Problem, archive: &[Record], min_front: usize) {
    let front = ridecontrol::design::report::pareto_set(archive);
    assert!(
        front.len() >= min_front,
        "Pareto set of {} designs (want >= {min_front})",
        front.len()
    );
    let bounds = problem.bounds();
    let interior = front
        .iter()
        .filter(|&&i| {
            archive[i]
                .x
                .iter()
                .zip(&bounds)
                .any(|(&x, &b)| inside(x, b))
        })
        .count();
    assert!(
        2 * interior > front.len(),
        "{interior} of {} Pareto designs have a variable strictly inside its bounds",
        front.len()
    );
    // The last two constraints are the saturation constraints: some designs saturate
    // (g > -1: commanded beyond a limit part of the time), some are rejected by them (g > 0).
    let n = problem.num_constraints();
    let sat = |r: &Record, k: usize| r.g.len() == n && r.g[n - 2 + k] > -1.0;
    let rej = |r: &Record| r.g.len() == n && (r.g[n - 2] > 0.0 || r.g[n - 1] > 0.0);
    let saturating = archive.iter().filter(|r| sat(r, 0) || sat(r, 1)).count();
    let rejected = archive.iter().filter(|r| rej(r)).count();
    assert!(
        saturating > 0 && rejected > 0,
        "angle constraints never bind: {saturating} saturating, {rejected} rejected of {}",
        archive.len()
    );
}

#[test]
fn paper_case_reduced_shows_the_trade_off_and_is_thread_and_resume_independent() {
    let d = tempfile::tempdir().unwrap();
    let setup = setup_of(&reduced_paper_case(), d.path());
    let problem = setup.design_problem(&DesignOptions::default()).unwrap();
    assert!(
        problem.co_design(),
        "the bundled default co-designs the gains"
    );
    assert_eq!(
        problem.objectives().len(),
        3,
        "heave, pitch, appendage drag"
    );
    // Physical gain bounds: finite, positive width, not the old unit box.
    let g = problem.design_bounds().gains;
    assert!(g
        .iter()
        .all(|(lo, hi)| hi > lo && lo.is_finite() && hi.is_finite()));
    assert!(g[0].1 > 1.0, "T-foil pitch gain bound {:?}", g[0]);
    let a1 = run_search(&problem, 16, 8, 1);
    let a2 = run_search(&problem, 16, 8, 2);
    assert_eq!(a1.len(), a2.len());
    for (x, y) in a1.iter().zip(&a2) {
        assert_eq!(x.x, y.x);
        assert_eq!(x.f, y.f, "thread count changed an objective");
        assert_eq!(x.g, y.g);
    }
    assert_trade_off(&problem, &a1, 10);
    // Stop after 3 generations, resume: the same archive.
    let ck = d.path().join("ck.json");
    let mut n = 0;
    let stop = &mut |_: &ridecontrol::optim::GenerationReport<'_>| {
        n += 1;
        if n >= 3 {
            ObserverAction::Stop
        } else {
            ObserverAction::Continue
        }
    };
    rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap()
        .install(|| {
            Nsga2::new(&problem, Nsga2Config::new(16, 8, 3))
                .unwrap()
                .with_checkpoint(&ck)
                .run(stop)
                .unwrap()
        });
    let resumed = Nsga2::resume(&problem, &ck)
        .unwrap()
        .run(&mut NullObserver)
        .unwrap()
        .archive;
    assert_eq!(resumed.len(), a1.len());
    for (x, y) in resumed.iter().zip(&a1) {
        assert_eq!(
            (&x.x, &x.f, &x.g),
            (&y.x, &y.f, &y.g),
            "resume changed the search"
        );
    }
}

/// The bundled scenario as shipped (strip database, 200 components, 600 s runs); several
/// minutes on two cores.
#[test]
#[ignore]
fn paper_case_bundled_defaults_give_a_pareto_set_with_binding_angle_constraints() {
    let loaded =
        LoadedScenario::from_path(&root().join("scenarios/paper_case_irregular.json")).unwrap();
    let setup = DesignSetup::new(loaded).unwrap();
    let problem = setup.design_problem(&DesignOptions::default()).unwrap();
    let archive = run_search(&problem, 50, 40, 2);
    assert_trade_off(&problem, &archive, 10);
}

/// A 3-condition profile: two speeds, two seas, one heading change.
fn profile_case() -> serde_json::Value {
    let mut s = reduced_paper_case();
    s["simulation"]["duration_s"] = 30.0.into();
    s["design"]["conditions"] = serde_json::json!([
        { "name": "ss5 3.7 m/s", "weight": 0.5 },
        { "name": "ss4 3.0 m/s", "speed": { "speed_mps": 3.0 },
          "sea": { "type": "pierson_moskowitz", "hs_m": 0.07, "components": 60,
                   "omega_max_rad_s": 14.0 }, "weight": 0.3 },
        { "name": "ss5 bow seas", "heading_deg": 150.0, "seeds": [7], "weight": 0.2 }
    ]);
    s
}

#[test]
fn profile_objective_is_the_weighted_mean_of_single_condition_runs() {
    let d = tempfile::tempdir().unwrap();
    let setup = setup_of(&profile_case(), d.path());
    let problem = setup.design_problem(&DesignOptions::default()).unwrap();
    assert_eq!(problem.evaluator().databases().len(), 3);
    let design = Design {
        l_t_m: 1.4,
        at_m2: 0.04,
        af_m2: 0.03,
        gains: setup.section.controller,
    };
    let conds = problem.evaluate_conditions(&design).unwrap();
    assert_eq!(conds.len(), 3);
    let mut runs = Vec::new();
    for (c, cond) in conds.iter().enumerate() {
        let v = setup.condition_scenario(c, 0, &design).unwrap();
        let p: PathBuf = d.path().join(format!("c{c}.json"));
        std::fs::write(&p, serde_json::to_string_pretty(&v).unwrap()).unwrap();
        let o = bin()
            .args(["run", "--no-log", "--json"])
            .arg(&p)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let m: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        let heave = m["heave_rms_m"].as_f64().unwrap();
        let pitch = m["pitch_rms_deg"].as_f64().unwrap();
        assert_eq!(
            cond.response.heave.to_bits(),
            heave.to_bits(),
            "condition {c}: heave {} vs run {heave}",
            cond.response.heave
        );
        assert_eq!(
            cond.response.pitch.to_bits(),
            pitch.to_bits(),
            "condition {c}"
        );
        runs.push((cond.weight, heave, pitch));
    }
    let (_, e) = problem.evaluate_design(&design).unwrap();
    let wsum: f64 = runs.iter().map(|r| r.0).sum();
    let heave: f64 = runs.iter().map(|r| r.0 * r.1).sum::<f64>() / wsum;
    let pitch: f64 = runs.iter().map(|r| r.0 * r.2).sum::<f64>() / wsum;
    assert_eq!(e.objectives[0].to_bits(), heave.to_bits());
    assert_eq!(e.objectives[1].to_bits(), pitch.to_bits());
    let heave_pairs: Vec<(f64, f64)> = runs.iter().map(|r| (r.0, r.1)).collect();
    assert_eq!(
        Aggregate::Mean.combine(&heave_pairs).to_bits(),
        heave.to_bits()
    );
    // Constraints hold in every condition: the combined one is the worst.
    for k in 0..e.constraints.len() {
        let worst = conds
            .iter()
            .map(|c| c.evaluation.constraints[k])
            .fold(f64::NEG_INFINITY, f64::max);
        assert_eq!(e.constraints[k], worst);
    }
    // The heading change moved the response (the condition is really another one).
    assert_ne!(conds[0].response.heave, conds[2].response.heave);
}

fn write(dir: &Path, name: &str, v: &serde_json::Value) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, serde_json::to_string_pretty(v).unwrap()).unwrap();
    p
}

#[test]
fn bad_profiles_exit_2_naming_the_field_and_write_nothing() {
    let d = tempfile::tempdir().unwrap();
    let base = profile_case();
    let cases: Vec<(&str, serde_json::Value, &str)> = vec![
        ("empty", serde_json::json!([]), "design.conditions"),
        (
            "negative",
            serde_json::json!([{ "weight": -1.0 }, { "weight": 2.0 }]),
            "design.conditions[0].weight",
        ),
        (
            "zero_sum",
            serde_json::json!([{ "weight": 0.0 }, { "weight": 0.0 }]),
            "design.conditions.weight",
        ),
        (
            "bad_sea",
            serde_json::json!([{ "weight": 1.0, "sea": { "type": "pierson_moskowitz", "hs_m": -0.1 } }]),
            "design.conditions[0].sea.hs_m",
        ),
    ];
    for (name, conds, field) in cases {
        let mut s = base.clone();
        s["design"]["conditions"] = conds;
        let p = write(d.path(), &format!("{name}.json"), &s);
        let out = d.path().join(format!("out_{name}"));
        let o = bin()
            .args(["optimize", "--pop", "4", "--generations", "1", "--out-dir"])
            .arg(&out)
            .arg(&p)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{name}: {err}");
        assert!(err.contains(field), "{name}: `{field}` not named in: {err}");
        assert!(!out.exists(), "{name}: wrote {}", out.display());
    }
}

/// The naked WPC at model scale, and the same vessel at full scale (hull file
/// `wpc_full.json`, speed × √λ, Hs × λ, frequencies / √λ, time step, duration and ramp × √λ).
fn model_and_full_scale() -> (serde_json::Value, serde_json::Value, f64) {
    // The hull file's scale, 86 m / 3.9 m.
    let lambda: f64 = 86.0 / 3.9;
    let r = lambda.sqrt();
    let hull = |f: &str| {
        root()
            .join("scenarios/hulls")
            .join(f)
            .to_string_lossy()
            .into_owned()
    };
    let model = serde_json::json!({
        "name": "naked_model", "vessel": { "hull_file": hull("wpc_model.json") },
        "speed": { "speed_mps": 3.7 }, "heading_deg": 180.0, "water": { "rho_kg_m3": 1025.0 },
        "hydro": { "stations": 21, "panels_per_side": 12, "frequencies": 24,
                   "omega_max_rad_s": 14.0, "interaction": false, "method": "strip" },
        "sea": { "type": "pierson_moskowitz", "hs_m": 0.1134, "components": 60,
                 "omega_max_rad_s": 14.0 },
        "simulation": { "duration_s": 120.0, "dt_s": 0.01, "seed": 2,
                        "plant": "constant_coefficient", "ramp_s": 5.0 }
    });
    let full = serde_json::json!({
        "name": "naked_full", "vessel": { "hull_file": hull("wpc_full.json") },
        "speed": { "speed_mps": 3.7 * r }, "heading_deg": 180.0, "water": { "rho_kg_m3": 1025.0 },
        "hydro": { "stations": 21, "panels_per_side": 12, "frequencies": 24,
                   "omega_max_rad_s": 14.0 / r, "interaction": false, "method": "strip" },
        "sea": { "type": "pierson_moskowitz", "hs_m": 0.1134 * lambda, "components": 60,
                 "omega_max_rad_s": 14.0 / r },
        "simulation": { "duration_s": 120.0 * r, "dt_s": 0.01 * r, "seed": 2,
                        "plant": "constant_coefficient", "ramp_s": 5.0 * r }
    });
    (model, full, lambda)
}

fn run_json(p: &Path, extra: &[&str]) -> serde_json::Value {
    let o = bin()
        .args(["run", "--no-log", "--json"])
        .args(extra)
        .arg(p)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&o.stdout).unwrap()
}

#[test]
fn full_scale_run_equals_the_model_run_reported_at_full_scale() {
    let d = tempfile::tempdir().unwrap();
    let (model, full, lambda) = model_and_full_scale();
    let pm = write(d.path(), "model.json", &model);
    let pf = write(d.path(), "full.json", &full);
    let m_model = run_json(&pm, &[]);
    let m_scaled = run_json(&pm, &["--full-scale"]);
    let m_full = run_json(&pf, &[]);
    let m_full2 = run_json(&pf, &["--full-scale"]);
    let get = |m: &serde_json::Value, k: &str| m[k].as_f64().unwrap();
    // A full-scale hull (froude_scale 1) is reported as it is.
    for k in ["heave_rms_m", "msi_percent", "msi_iso_percent"] {
        assert_eq!(get(&m_full, k), get(&m_full2, k), "{k}");
    }
    // Model scale: MSI by O'Hanlon-McCauley is ~0 (frequencies √λ too high); at full scale
    // it is what the ship feels.
    assert!(get(&m_model, "msi_percent") < 0.01);
    assert!(get(&m_scaled, "msi_percent") > 1.0);
    // The model run reported at full scale equals the full-scale run: heave × λ,
    // accelerations and pitch unchanged, both MSIs. The two runs are the same computation
    // on Froude-similar inputs, so they agree to rounding (relative 1e-6 leaves room for the
    // strip solver's iterative parts).
    let rel = |a: f64, b: f64| (a - b).abs() / b.abs().max(1e-300);
    for k in [
        "heave_rms_m",
        "pitch_rms_deg",
        "accel_bow_rms_mps2",
        "msi_percent",
        "msi_iso_percent",
        "msi_bow_percent",
    ] {
        let (a, b) = (get(&m_scaled, k), get(&m_full, k));
        assert!(
            rel(a, b) < 1e-6,
            "{k}: model at full scale {a} vs full-scale run {b}"
        );
    }
    assert!(
        rel(
            get(&m_scaled, "heave_rms_m"),
            lambda * get(&m_model, "heave_rms_m")
        ) < 1e-12
    );
    assert_eq!(
        get(&m_scaled, "accel_bow_rms_mps2"),
        get(&m_model, "accel_bow_rms_mps2")
    );
}
