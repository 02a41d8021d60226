//! One scenario format: every file in `scenarios/` parses with the `design` section as part of
//! `ScenarioFile` (unknown fields rejected), validates, and the paper's cases carry both the
//! design and the run sections; the recommended scenario written by `optimize` runs with
//! `ridecontrol run` and has the design in its `actuators` (per-foil areas = totals / 2) and
//! controller.

use ridecontrol::design::synthetic::model_wpc_database;
use ridecontrol::hull::HullFile;
use ridecontrol::scenario::run::RunSettings;
use ridecontrol::scenario::{Scenario, ScenarioError, ScenarioFile};
use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn load(path: &Path) -> (ScenarioFile, Result<Scenario, ScenarioError>) {
    let file: ScenarioFile = serde_json::from_str(&std::fs::read_to_string(path).unwrap())
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let hull: Option<HullFile> = file.hull_file().map(|rel| {
        serde_json::from_str(&std::fs::read_to_string(path.parent().unwrap().join(rel)).unwrap())
            .unwrap()
    });
    let sc = Scenario::new(&file, hull.as_ref());
    (file, sc)
}

#[test]
fn every_scenario_file_parses_and_validates_with_its_design_section() {
    let mut n = 0;
    for e in std::fs::read_dir(root().join("scenarios")).unwrap() {
        let p = e.unwrap().path();
        if p.extension().and_then(|x| x.to_str()) != Some("json") {
            continue;
        }
        let (file, sc) = load(&p);
        let sc = sc.unwrap_or_else(|e| panic!("{}: {e}", p.display()));
        if file.sea.is_some() && file.simulation.is_some() {
            RunSettings::new(&file, &sc).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
        }
        let name = p.file_stem().unwrap().to_string_lossy().into_owned();
        if name.starts_with("paper_case") {
            // Design and run sections in one file.
            let d = file.design.as_ref().expect("design section");
            assert!(d.objectives().is_ok());
            assert!(file.sea.is_some() && file.simulation.is_some() && file.controller.is_some());
            // The run sections are the Fig. 10 reference layout: totals A_T = A_F = 0.02 m²,
            // 0.01 m² per foil on each of the two demihulls.
            let a = file.actuators.as_ref().unwrap();
            let (at, af) = a.total_areas_m2();
            assert!(
                (at - 0.02).abs() < 1e-12 && (af - 0.02).abs() < 1e-12,
                "{name}"
            );
            assert_eq!(a.demihulls, 2);
        }
        n += 1;
    }
    assert!(n >= 10);
}

#[test]
fn design_section_is_strict_and_validated() {
    let p = root().join("scenarios/paper_case1.json");
    let text = std::fs::read_to_string(&p).unwrap();
    // Unknown field inside `design`: a parse error naming it.
    let bad = text.replace("\"objectives\"", "\"objectivs\"");
    let e = serde_json::from_str::<ScenarioFile>(&bad).unwrap_err();
    assert!(e.to_string().contains("objectivs"), "{e}");
    // A bad value: a validation error with the field path.
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["design"]["objectives"] = serde_json::json!(["heave", "drag"]);
    let file: ScenarioFile = serde_json::from_value(v.clone()).unwrap();
    let hull: HullFile = serde_json::from_str(
        &std::fs::read_to_string(root().join("scenarios/hulls/wpc_model.json")).unwrap(),
    )
    .unwrap();
    let e = Scenario::new(&file, Some(&hull)).unwrap_err();
    assert!(e.to_string().contains("design.objectives"), "{e}");
    v["design"]["objectives"] = serde_json::json!(["heave", "msi"]);
    v["design"]["bounds"]["l_t_m"] = serde_json::json!([0.5, 9.0]);
    let file: ScenarioFile = serde_json::from_value(v.clone()).unwrap();
    let e = Scenario::new(&file, Some(&hull)).unwrap_err();
    assert!(e.to_string().contains("design.bounds.l_t_m"), "{e}");
    v["design"]["bounds"]["l_t_m"] = serde_json::json!([0.5, 2.0]);
    v["design"]["exposure_s"] = serde_json::json!(-1.0);
    let file: ScenarioFile = serde_json::from_value(v).unwrap();
    let e = Scenario::new(&file, Some(&hull)).unwrap_err();
    assert!(e.to_string().contains("design.exposure_s"), "{e}");
}

/// The binary; `RIDECONTROL_TEST_BIN` overrides the shared one (other worktrees rebuild it).
fn bin() -> Command {
    Command::new(
        std::env::var("RIDECONTROL_TEST_BIN")
            .unwrap_or_else(|_| env!("CARGO_BIN_EXE_ridecontrol").into()),
    )
}

fn small_design_run_scenario(dir: &Path) -> PathBuf {
    std::fs::write(
        dir.join("db.json"),
        serde_json::to_string(&model_wpc_database(0.4)).unwrap(),
    )
    .unwrap();
    let text = std::fs::read_to_string(root().join("scenarios/paper_case_irregular.json")).unwrap();
    let mut s: serde_json::Value = serde_json::from_str(&text).unwrap();
    s["name"] = "design_run_small".into();
    s["vessel"]["hull_file"] = root()
        .join("scenarios/hulls/wpc_model.json")
        .to_string_lossy()
        .into_owned()
        .into();
    // Coarse stations; 16 panels per side (8 resolve too few radiation frequencies for the
    // fluid-memory fit the scenario's plant needs) and the scenario's "auto" interaction.
    s["hydro"] = serde_json::json!({"stations": 21, "panels_per_side": 16, "frequencies": 16,
        "omega_max_rad_s": 12.0, "radiation_frequencies": 12, "interaction": "auto"});
    s["sea"]["components"] = 40.into();
    s["sea"]["omega_max_rad_s"] = 12.0.into();
    s["simulation"]["duration_s"] = 8.0.into();
    s["simulation"]["ramp_s"] = 2.0.into();
    s["design"]["database_file"] = "db.json".into();
    // The design database is the synthetic WPC, whose made-up a(ω) and b(ω) are not a causal
    // (Kramers-Kronig) pair: the fluid-memory fit of its Z35 coupling is refused (best R²(B)
    // 0.35), so the runs of the designs evaluated on it use the constant-coefficient plant
    // (the scenario itself has moved to the fluid-memory plant on its strip database).
    s["simulation"]["plant"] = "constant_coefficient".into();
    let p = dir.join("small.json");
    std::fs::write(&p, serde_json::to_string_pretty(&s).unwrap()).unwrap();
    p
}

#[test]
fn recommended_scenario_runs_and_carries_the_design_in_its_actuators() {
    let d = tempfile::tempdir().unwrap();
    let s = small_design_run_scenario(d.path());
    // The input itself runs (design section and run sections in one file).
    let o = bin()
        .args(["run", "--no-log", "--json"])
        .arg(&s)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let out = d.path().join("opt");
    let o = bin()
        .args(["optimize", "--pop", "8", "--generations", "2", "--out-dir"])
        .arg(&out)
        .arg(&s)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(out.join("recommended.mcap").exists());
    let rec = out.join("recommended.json");
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&rec).unwrap()).unwrap();
    let sel = &v["design"]["selected"];
    let at = sel["at_m2"].as_f64().unwrap();
    let af = sel["af_m2"].as_f64().unwrap();
    let act = &v["actuators"];
    assert!((act["tfoil"]["area_per_foil_m2"].as_f64().unwrap() - at / 2.0).abs() < 1e-15);
    assert!((act["trimtab"]["area_per_foil_m2"].as_f64().unwrap() - af / 2.0).abs() < 1e-15);
    assert_eq!(act["tfoil"]["lt_m"], sel["l_t_m"]);
    assert!(act["tfoil"].get("area_m2").is_none());
    let k = sel["gains"]["tfoil"]["pitch_up_rate_s"].as_f64().unwrap();
    let kp = v["controller"]["loops"]
        .as_array()
        .unwrap()
        .iter()
        .find(|l| l["name"] == "tfoil_pitch")
        .unwrap()["kp"]
        .as_f64()
        .unwrap();
    assert_eq!(kp, -k);
    // ... and runs as it is.
    let o = bin()
        .args(["run", "--no-log", "--json"])
        .arg(&rec)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // `stability` reads the same file and takes design.selected.
    let o = bin()
        .args(["stability", "--format", "json"])
        .arg(&rec)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let r: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(r["surfaces"][0]["surface"]["x_m"], sel["l_t_m"]);
    assert_eq!(r["surfaces"][0]["surface"]["area_m2"], sel["at_m2"]);
}
