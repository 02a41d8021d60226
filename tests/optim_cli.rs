//! `ridecontrol nsga2` end to end: output file, exit codes for bad input, checkpoint/resume.
//!
//! The tests run the binary Cargo built for this test run.

use std::path::Path;
use std::process::Command;

fn nsga2(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_ridecontrol"))
        .arg("nsga2")
        .args(args)
        .output()
        .expect("binary runs")
}

fn read(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).expect("output exists")).expect("JSON")
}

#[test]
fn writes_the_front_with_the_documented_fields() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("front.json");
    let o = nsga2(&[
        "--problem",
        "tnk",
        "--pop",
        "40",
        "--generations",
        "30",
        "--seed",
        "3",
        "--threads",
        "2",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        stdout.contains("nsga2 tnk") && stdout.contains("HV"),
        "{stdout}"
    );
    let v = read(&out);
    assert_eq!(v["problem"], "tnk");
    assert_eq!(v["seed"], 3);
    assert_eq!(
        v["evaluations"].as_u64().unwrap() + v["cache_hits"].as_u64().unwrap(),
        1200
    );
    let hv = v["hypervolume"].as_f64().unwrap();
    assert!(hv > 0.3 && hv < 0.52, "{hv}");
    assert_eq!(v["reference_point"].as_array().unwrap().len(), 2);
    let front = v["front"].as_array().unwrap();
    assert!(!front.is_empty());
    for p in front {
        assert_eq!(p["x"].as_array().unwrap().len(), 2);
        assert_eq!(p["f"].as_array().unwrap().len(), 2);
        assert!(p["cv"].as_f64().unwrap() <= 0.0);
    }
    // same seed, one thread: the same file
    let out1 = dir.path().join("front1.json");
    let o = nsga2(&[
        "--problem",
        "tnk",
        "--pop",
        "40",
        "--generations",
        "30",
        "--seed",
        "3",
        "--threads",
        "1",
        "--out",
        out1.to_str().unwrap(),
    ]);
    assert!(o.status.success());
    assert_eq!(read(&out), read(&out1));
}

#[test]
fn bad_input_exits_with_code_2_and_a_clear_message() {
    let cases: [(&[&str], &str); 6] = [
        (&["--problem", "zdt5"], "one of: zdt1"),
        (&["--problem", "zdt1", "--pop", "0"], "pop_size"),
        (&["--problem", "zdt1", "--pop", "9"], "even"),
        (&["--problem", "zdt1", "--generations", "0"], "generations"),
        (&["--problem", "zdt1", "--threads", "0"], "threads"),
        (&["--problem", "zdt1", "--resume"], "--checkpoint"),
    ];
    for (args, needle) in cases {
        let o = nsga2(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(needle), "{args:?}: {err}");
    }
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("missing.json");
    let o = nsga2(&[
        "--problem",
        "zdt1",
        "--checkpoint",
        missing.to_str().unwrap(),
        "--resume",
    ]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn checkpoint_and_resume_extend_a_run_exactly() {
    let dir = tempfile::tempdir().unwrap();
    let ckpt = dir.path().join("run.json");
    let (a, b) = (dir.path().join("a.json"), dir.path().join("b.json"));
    let common = ["--problem", "zdt2", "--pop", "20", "--seed", "8"];
    // uninterrupted: 40 generations
    let mut args = common.to_vec();
    args.extend(["--generations", "40", "--out", a.to_str().unwrap()]);
    assert!(nsga2(&args).status.success());
    // 15 generations with a checkpoint, then resumed to 40
    let mut args = common.to_vec();
    args.extend([
        "--generations",
        "15",
        "--checkpoint",
        ckpt.to_str().unwrap(),
    ]);
    assert!(nsga2(&args).status.success());
    let o = nsga2(&[
        "--problem",
        "zdt2",
        "--generations",
        "40",
        "--checkpoint",
        ckpt.to_str().unwrap(),
        "--resume",
        "--out",
        b.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(read(&a), read(&b));
    let archive = std::fs::read_to_string(dir.path().join("run.json.archive.jsonl")).unwrap();
    let v = read(&b);
    assert_eq!(
        archive.lines().count() as u64,
        v["evaluations"].as_u64().unwrap()
    );
    // resuming on another problem is refused as bad input
    let o = nsga2(&[
        "--problem",
        "zdt1",
        "--checkpoint",
        ckpt.to_str().unwrap(),
        "--resume",
    ]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn binary_variant_runs_from_the_cli() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("front.json");
    let o = nsga2(&[
        "--problem",
        "bnh",
        "--binary",
        "--pop",
        "50",
        "--generations",
        "40",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v = read(&out);
    assert_eq!(v["variant"], "binary-penalty");
    assert!(v["front"]
        .as_array()
        .unwrap()
        .iter()
        .all(|p| p["cv"].as_f64().unwrap() <= 0.0));
}
