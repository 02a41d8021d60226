//! `ridecontrol run` and `ridecontrol model` end to end on a small WPC scenario (coarse strip
//! settings so each run takes about a second): JSON fields, logging on and off, identical log
//! bytes on repeat, bad input (exit 2, no log file), the model export.

use std::path::{Path, PathBuf};
use std::process::Command;

fn bin() -> &'static str {
    env!("CARGO_BIN_EXE_ridecontrol")
}

/// A temporary folder with the hull file and a small scenario `small.json` (edited by `edit`).
fn setup(edit: impl Fn(&mut serde_json::Value)) -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    std::fs::create_dir_all(dir.path().join("hulls")).unwrap();
    std::fs::copy(
        root.join("scenarios/hulls/wpc_model.json"),
        dir.path().join("hulls/wpc_model.json"),
    )
    .unwrap();
    let text = std::fs::read_to_string(root.join("scenarios/wpc_sea_state5_rcs.json")).unwrap();
    let mut s: serde_json::Value = serde_json::from_str(&text).unwrap();
    s["name"] = "cli_small".into();
    // Coarse stations; 16 panels per side (8 resolve too few radiation frequencies for the
    // fluid-memory fit the scenario's plant needs) and the scenario's "auto" interaction.
    s["hydro"] = serde_json::json!({"stations": 21, "panels_per_side": 16, "frequencies": 16,
        "omega_max_rad_s": 12.0, "radiation_frequencies": 12, "interaction": "auto"});
    s["sea"]["components"] = 50.into();
    s["sea"]["omega_max_rad_s"] = 12.0.into();
    s["simulation"]["duration_s"] = 20.0.into();
    s["simulation"]["ramp_s"] = 2.0.into();
    edit(&mut s);
    let path = dir.path().join("small.json");
    std::fs::write(&path, serde_json::to_string_pretty(&s).unwrap()).unwrap();
    (dir, path)
}

fn run_in(dir: &Path, args: &[&str]) -> std::process::Output {
    Command::new(bin())
        .current_dir(dir)
        .args(args)
        .output()
        .unwrap()
}

fn files_in(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = walk(dir)
        .into_iter()
        .map(|p| p.strip_prefix(dir).unwrap().display().to_string())
        .collect();
    v.sort();
    v
}

fn walk(dir: &Path) -> Vec<PathBuf> {
    let mut out = vec![];
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            out.extend(walk(&p));
        } else {
            out.push(p);
        }
    }
    out
}

#[test]
fn run_json_has_the_summary_fields_and_writes_the_default_log() {
    let (dir, _) = setup(|_| {});
    let out = run_in(dir.path(), &["run", "small.json", "--json"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for k in [
        "heave_rms_m",
        "pitch_rms_deg",
        "accel_bow_rms_mps2",
        "msi_percent",
        "tfoil_limit_fraction",
        "trimtab_limit_fraction",
        "steps",
        "log_path",
    ] {
        assert!(v.get(k).is_some(), "missing {k} in {v}");
    }
    assert_eq!(v["steps"], 2000);
    assert!(v["heave_rms_m"].as_f64().unwrap() > 0.0);
    let log = v["log_path"].as_str().unwrap();
    assert!(
        log.starts_with("logs/cli_small-1-") && log.ends_with(".mcap"),
        "{log}"
    );
    let bytes = std::fs::read(dir.path().join(log)).unwrap();
    assert!(bytes.starts_with(b"\x89MCAP0\r\n"));
}

#[test]
fn no_log_writes_nothing() {
    let (dir, _) = setup(|_| {});
    let before = files_in(dir.path());
    let out = run_in(dir.path(), &["run", "small.json", "--no-log", "--json"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(v["log_path"].is_null());
    assert_eq!(files_in(dir.path()), before);
}

#[test]
fn same_scenario_and_seed_give_identical_summary_and_log_bytes() {
    let (dir, _) = setup(|_| {});
    let a = run_in(
        dir.path(),
        &[
            "run",
            "small.json",
            "--json",
            "--out",
            "a.mcap",
            "--seed",
            "5",
        ],
    );
    let b = run_in(
        dir.path(),
        &[
            "run",
            "small.json",
            "--json",
            "--out",
            "b.mcap",
            "--seed",
            "5",
        ],
    );
    assert!(a.status.success() && b.status.success());
    let mut va: serde_json::Value = serde_json::from_slice(&a.stdout).unwrap();
    let mut vb: serde_json::Value = serde_json::from_slice(&b.stdout).unwrap();
    va["log_path"] = serde_json::Value::Null;
    vb["log_path"] = serde_json::Value::Null;
    assert_eq!(va, vb);
    let la = std::fs::read(dir.path().join("a.mcap")).unwrap();
    let lb = std::fs::read(dir.path().join("b.mcap")).unwrap();
    assert!(
        la == lb,
        "log bytes differ ({} vs {} bytes)",
        la.len(),
        lb.len()
    );
    // --force is needed to overwrite.
    let c = run_in(dir.path(), &["run", "small.json", "--out", "a.mcap"]);
    assert_eq!(c.status.code(), Some(2));
}

fn assert_bad_input(edit: impl Fn(&mut serde_json::Value), needle: &str) {
    let (dir, _) = setup(edit);
    let before = files_in(dir.path());
    let out = run_in(dir.path(), &["run", "small.json"]);
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains(needle), "`{needle}` not in: {err}");
    assert_eq!(files_in(dir.path()), before, "files written on bad input");
}

#[test]
fn bad_input_exits_2_without_a_log() {
    assert_bad_input(|s| s["simulation"]["dt"] = 0.01.into(), "dt");
    assert_bad_input(|s| s["sea"]["hs_m"] = 0.0.into(), "hs_m");
    assert_bad_input(|s| s["sea"]["hs_m"] = (-1.0).into(), "hs_m");
    // Beyond the servo's stability limit (dt/T_a = 0.1/0.0213 > 2.5).
    assert_bad_input(|s| s["simulation"]["dt_s"] = 0.1.into(), "too coarse");
    assert_bad_input(
        |s| s["controller"]["loops"][0]["signal"] = "roll_rate".into(),
        "controller.loops[0].signal",
    );
    assert_bad_input(
        |s| s["controller"]["loops"][0]["actuators"][0] = "tfoil_centre".into(),
        "controller.loops[0].actuators[0]",
    );
    assert_bad_input(|s| s["heading_deg"] = 1e300.into(), "heading_deg");
    assert_bad_input(
        |s| s["sea"]["heading_deg"] = 170.0.into(),
        "sea.heading_deg",
    );
}

#[test]
fn non_finite_heading_is_bad_input() {
    // JSON has no NaN; an overflowing literal is what a file can hold.
    let (dir, path) = setup(|_| {});
    let text = std::fs::read_to_string(&path)
        .unwrap()
        .replace("\"heading_deg\": 180.0", "\"heading_deg\": 1e999");
    std::fs::write(&path, text).unwrap();
    let before = files_in(dir.path());
    let out = run_in(dir.path(), &["run", "small.json"]);
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(files_in(dir.path()), before);
}

#[test]
fn model_export_has_named_matrices_and_refuses_to_overwrite() {
    let (dir, _) = setup(|_| {});
    let out = run_in(dir.path(), &["model", "small.json", "--export", "m.json"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.path().join("m.json")).unwrap()).unwrap();
    let p = &v["plant"];
    let n = p["state_names"].as_array().unwrap().len();
    assert_eq!(p["continuous"]["a"].as_array().unwrap().len(), n);
    assert_eq!(p["discrete"]["b"].as_array().unwrap().len(), n);
    assert_eq!(p["input_names"].as_array().unwrap().len(), 2);
    assert_eq!(v["actuator_inputs"].as_array().unwrap().len(), 4);
    let again = run_in(dir.path(), &["model", "small.json", "--export", "m.json"]);
    assert_eq!(again.status.code(), Some(2));
}

/// The fluid-memory plant on coupled twin-hull sections at 3.7 m/s is unstable: `model` (and
/// `run`) refuse it with exit code 1, naming the eigenvalue and its likely cause.
#[test]
fn unstable_fluid_memory_plant_is_refused_with_its_eigenvalues() {
    // coupled twin sections are a strip-theory setting: pinned to strip theory ("auto" would
    // pick 2.5-D at this speed)
    let (dir, _) = setup(|s| {
        s["hydro"]["interaction"] = true.into();
        s["hydro"]["method"] = "strip".into();
    });
    for args in [
        &["model", "small.json", "--export", "m.json"][..],
        &["run", "small.json", "--no-log"][..],
    ] {
        let out = run_in(dir.path(), args);
        let err = String::from_utf8_lossy(&out.stderr).to_string();
        assert_eq!(out.status.code(), Some(1), "{err}");
        assert!(
            err.contains("unstable") && err.contains("λ = +") && err.contains("divergence"),
            "{err}"
        );
    }
    assert!(!dir.path().join("m.json").exists());
}
