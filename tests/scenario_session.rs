//! The library's run and study paths that the CLI and the Python binding share: a run
//! assembled by `scenario::session` gives `ridecontrol run --json` bit for bit, and a design
//! problem rebuilt on a worker from the portable scenario and the database's JSON text (what a
//! process pool or a Dask worker gets) evaluates designs to the same bits as the problem of
//! the scenario file.

use ridecontrol::design::setup::DesignSetup;
use ridecontrol::hydro::HydroDatabase;
use ridecontrol::optim::{evaluate_point, outcome_record, Problem};
use ridecontrol::scenario::load::{LoadedScenario, RunOverrides};
use ridecontrol::scenario::session::{metrics_map, summary_json, ScenarioRun};
use std::path::Path;
use std::process::Command;

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

#[test]
fn a_session_run_gives_the_cli_json_summary_bit_for_bit() {
    let path = Path::new(ROOT).join("scenarios/wpc_sea_state5_rcs.json");
    let out = Command::new(env!("CARGO_BIN_EXE_ridecontrol"))
        .args([
            "run",
            "--json",
            "--no-log",
            "--duration-s",
            "20",
            "--seed",
            "4",
        ])
        .arg(&path)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let cli: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();

    let loaded = LoadedScenario::from_path(&path).unwrap();
    let o = RunOverrides {
        duration_s: Some(20.0),
        seed: Some(4),
        log_every: None,
    };
    // with wave elevations sampled (what a logged run or the binding's series ask for): the
    // metrics do not depend on it
    let mut run = ScenarioRun::new(loaded, &o, true).unwrap();
    assert!(run.coverage_warning().is_none());
    let mut metrics = run.metrics();
    run.sim.run_with(&mut run.hook, &mut metrics).unwrap();
    let mut map = metrics_map(&metrics.summary());
    let steps = run.sim.n_steps();
    map.insert("steps".into(), steps as f64);
    let lib = summary_json(
        &run.loaded.scenario.name,
        run.settings.seed,
        &map,
        steps,
        None,
        run.sim.plant().n_states(),
    );
    assert_eq!(lib, cli);
}

#[test]
fn a_problem_rebuilt_from_portable_text_and_database_json_evaluates_to_the_same_bits() {
    let path = Path::new(ROOT).join("scenarios/paper_case_irregular.json");
    let here = DesignSetup::new(LoadedScenario::from_path(&path).unwrap()).unwrap();
    let p = here
        .problem(here.section.bounds, false, None)
        .expect("the scenario's problem");

    // what travels to a worker: text only
    let text = serde_json::to_string(&here.loaded.portable()).unwrap();
    let db_text = serde_json::to_string(&here.db).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let loaded = LoadedScenario::from_text(&text, "<worker>", dir.path()).unwrap();
    let db: HydroDatabase = serde_json::from_str(&db_text).unwrap();
    assert_eq!(db, here.db, "the database round-trips through JSON exactly");
    let there = DesignSetup::with_database(loaded, db).unwrap();
    let q = there.problem(there.section.bounds, false, None).unwrap();
    assert_eq!(p.id(), q.id(), "checkpoints of both resume on each other");

    for x in [[1.0, 0.02, 0.02], [1.85, 0.06, 0.053], [0.5, 0.08, 0.01]] {
        let a = outcome_record(evaluate_point(&p, &x), &x, 2, p.num_constraints(), 0, 0);
        let b = outcome_record(evaluate_point(&q, &x), &x, 2, q.num_constraints(), 0, 0);
        let bits = |v: &[f64]| v.iter().map(|f| f.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&a.f), bits(&b.f), "{x:?}");
        assert_eq!(bits(&a.g), bits(&b.g), "{x:?}");
        assert_eq!(a.status, b.status);
    }
}

#[test]
fn a_design_section_is_required_before_the_database_is_built() {
    let path = Path::new(ROOT).join("scenarios/wpc_sea_state5_rcs.json");
    let loaded = LoadedScenario::from_path(&path).unwrap();
    let e = DesignSetup::design_section(&loaded).unwrap_err();
    assert!(e.is_input());
    assert!(
        e.to_string().contains("missing the `design` section"),
        "{e}"
    );
}
