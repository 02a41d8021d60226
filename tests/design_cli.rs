//! `optimize`, `tune`, `compare` end to end on a scenario that points at the synthetic WPC
//! database (no strip-theory build): outputs, reproduction of the recommended design from its
//! scenario file, resume, thread independence, and bad input (exit code 2, nothing touched).

use ridecontrol::design::synthetic::model_wpc_database;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The binary; `RIDECONTROL_TEST_BIN` overrides the shared one (other worktrees rebuild it).
fn bin() -> Command {
    Command::new(
        std::env::var("RIDECONTROL_TEST_BIN")
            .unwrap_or_else(|_| env!("CARGO_BIN_EXE_ridecontrol").into()),
    )
}

fn scenario(dir: &Path, name: &str, objectives: &str, extra_bounds: &str) -> PathBuf {
    let db = dir.join("db.json");
    if !db.exists() {
        std::fs::write(
            &db,
            serde_json::to_string(&model_wpc_database(0.4)).unwrap(),
        )
        .unwrap();
    }
    let hull = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/hulls/wpc_model.json");
    let text = format!(
        r#"{{ "name": "{name}", "vessel": {{ "hull_file": "{}" }}, "speed": {{ "froude": 0.4 }},
  "heading_deg": 180.0, "water": {{ "rho_kg_m3": 1000.0 }},
  "design": {{ "sea": {{ "irregular": {{ "hs_m": 0.1134 }} }}, "objectives": {objectives},
    "database_file": "db.json", "bounds": {{ "l_t_m": [0.5, 2.0] {extra_bounds} }},
    "controller": {{ "tfoil": {{ "pitch_up_rate_s": 0.2 }}, "tab": {{ "pitch_up_rate_s": -0.1 }} }} }} }}"#,
        hull.display()
    );
    let p = dir.join(format!("{name}.json"));
    std::fs::write(&p, text).unwrap();
    p
}

fn optimize(s: &Path, out: &Path, extra: &[&str]) -> std::process::Output {
    bin()
        .args([
            "optimize",
            s.to_str().unwrap(),
            "--pop",
            "20",
            "--generations",
            "10",
            "--seed",
            "5",
            "--co-design",
        ])
        .arg("--out-dir")
        .arg(out)
        .args(extra)
        .output()
        .unwrap()
}

fn json(p: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
}

#[test]
fn optimize_writes_outputs_reproducible_and_thread_independent() {
    let d = tempfile::tempdir().unwrap();
    let s = scenario(d.path(), "cli_case", r#"["heave", "pitch"]"#, "");
    let (a, b, c) = (d.path().join("a"), d.path().join("b"), d.path().join("c"));
    let o = optimize(&s, &a, &["--threads", "1"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(optimize(&s, &b, &["--threads", "2"]).status.success());
    for f in [
        "pareto.json",
        "pareto.csv",
        "archive.csv",
        "pareto.svg",
        "design_space.svg",
        "recommended.json",
    ] {
        assert!(a.join(f).exists(), "{f} missing");
    }
    let pa = json(&a.join("pareto.json"));
    assert_eq!(
        pa["points"],
        json(&b.join("pareto.json"))["points"],
        "thread count changed the front"
    );
    for p in pa["points"].as_array().unwrap() {
        assert!(p["g"]
            .as_array()
            .unwrap()
            .iter()
            .all(|g| g.as_f64().unwrap() <= 0.0));
    }
    // Interrupted run + resume = uninterrupted front.
    let o = optimize(&s, &c, &["--stop-after", "4"]);
    assert!(o.status.success());
    assert!(!c.join("pareto.json").exists());
    let o = bin()
        .args([
            "optimize",
            s.to_str().unwrap(),
            "--resume",
            "--co-design",
            "--out-dir",
        ])
        .arg(&c)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(json(&c.join("pareto.json"))["points"], pa["points"]);
    // The recommended scenario reproduces its objectives.
    let k = pa["recommended"].as_u64().unwrap() as usize;
    let f = &pa["points"][k]["f"];
    let o = bin()
        .args(["compare", "--json", "--no-tune"])
        .arg(a.join("recommended.json"))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let t: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let row = t["rows"]
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["case"] == "selected design")
        .unwrap();
    assert_eq!(&row["objectives"], f);
    assert_eq!(t["evaluator"], pa["evaluator"]);
    // A resume directory from another scenario: exit 2, results untouched.
    let before = std::fs::read(a.join("pareto.json")).unwrap();
    let ck_before = std::fs::read(a.join("checkpoint.json")).unwrap();
    let s2 = scenario(d.path(), "other", r#"["heave", "bow_acceleration"]"#, "");
    let o = bin()
        .args([
            "optimize",
            s2.to_str().unwrap(),
            "--resume",
            "--co-design",
            "--out-dir",
        ])
        .arg(&a)
        .output()
        .unwrap();
    assert_eq!(
        o.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert_eq!(std::fs::read(a.join("pareto.json")).unwrap(), before);
    assert_eq!(std::fs::read(a.join("checkpoint.json")).unwrap(), ck_before);
    // A fresh run into a used directory is refused.
    assert_eq!(optimize(&s, &a, &[]).status.code(), Some(2));
}

#[test]
fn tune_improves_and_writes_a_scenario() {
    let d = tempfile::tempdir().unwrap();
    let s = scenario(d.path(), "tune_case", r#"["heave", "pitch"]"#, "");
    let out = d.path().join("tuned.json");
    let o = bin()
        .args([
            "tune",
            s.to_str().unwrap(),
            "--budget",
            "150",
            "--json",
            "--out",
        ])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let r: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(r["after_j"].as_f64().unwrap() < r["before_j"].as_f64().unwrap());
    assert!(r["after_g"]
        .as_array()
        .unwrap()
        .iter()
        .all(|g| g.as_f64().unwrap() <= 0.0));
    assert_eq!(json(&out)["design"]["selected"], r["after"]);
}

#[test]
fn bad_input_exits_2_and_writes_nothing() {
    let d = tempfile::tempdir().unwrap();
    let cases = [
        scenario(d.path(), "bad_obj", r#"["heave", "drag"]"#, ""),
        scenario(
            d.path(),
            "bad_area",
            r#"["heave", "pitch"]"#,
            r#", "at_m2": [-0.01, 0.08]"#,
        ),
    ];
    for s in &cases {
        let out = d.path().join("never");
        let o = optimize(s, &out, &[]);
        assert_eq!(
            o.status.code(),
            Some(2),
            "{}",
            String::from_utf8_lossy(&o.stderr)
        );
        assert!(!out.exists());
    }
    let s = scenario(d.path(), "good", r#"["heave", "pitch"]"#, "");
    let out = d.path().join("never");
    let o = optimize(&s, &out, &["--lt-m", "0.5,9.0"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("bow"));
    let o = optimize(&s, &out, &["--lt-m", "-1,1.0"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(!out.exists());
}

/// `compare` judges the rows by the evaluator `optimize` uses on the scenario (time-domain
/// for the paper's irregular case), so a design is feasible in both or in neither;
/// `--evaluator` overrides it.
#[test]
fn compare_uses_the_evaluator_of_optimize() {
    let s = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/paper_case_irregular.json");
    for (flag, expect) in [
        (None, "time-domain"),
        (Some("frequency-domain"), "frequency-domain"),
    ] {
        let mut c = bin();
        c.args([
            "compare",
            "--json",
            "--no-tune",
            "--design",
            "1.973,0.0414,0.0277",
        ])
        .arg(&s);
        if let Some(f) = flag {
            c.args(["--evaluator", f]);
        }
        let o = c.output().unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let t: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        assert_eq!(t["evaluator"], expect);
        assert_eq!(t["rows"].as_array().unwrap().len(), 3);
    }
    let o = bin()
        .args(["compare", "--evaluator", "exact"])
        .arg(&s)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--evaluator"));
}
