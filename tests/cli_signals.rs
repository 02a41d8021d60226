//! SIGINT and SIGTERM during `run`, `optimize` and `tune`: the step (generation) under way
//! completes, the log is finished under its final name and marked interrupted (with the
//! simulated time reached), no temporary file remains, the exit code is 130 / 143; an
//! interrupted `optimize` resumes to the Pareto set of an uninterrupted run; the
//! temporary file of a killed run is removed by the next run in its folder. Children are
//! killed when a test ends.

mod log_common;

use ridecontrol::design::synthetic::model_wpc_database;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

struct Proc(Option<Child>);

impl Proc {
    fn pid(&self) -> u32 {
        self.0.as_ref().unwrap().id()
    }
    /// Wait up to `limit` for the exit.
    fn wait(mut self, limit: Duration) -> Output {
        let end = Instant::now() + limit;
        let mut c = self.0.take().unwrap();
        loop {
            if c.try_wait().unwrap().is_some() {
                return c.wait_with_output().unwrap();
            }
            if Instant::now() > end {
                let _ = c.kill();
                panic!("the command did not stop within {limit:?}");
            }
            std::thread::sleep(Duration::from_millis(20));
        }
    }
}

impl Drop for Proc {
    fn drop(&mut self) {
        if let Some(c) = &mut self.0 {
            let _ = c.kill();
            let _ = c.wait();
        }
    }
}

fn bin() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_ridecontrol"));
    c.current_dir(env!("CARGO_MANIFEST_DIR"));
    c
}

fn spawn(mut c: Command) -> Proc {
    Proc(Some(
        c.stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap(),
    ))
}

fn signal(pid: u32, sig: &str) {
    let ok = Command::new("kill")
        .args([&format!("-{sig}"), &pid.to_string()])
        .status()
        .unwrap()
        .success();
    assert!(ok, "kill -{sig} {pid}");
}

/// Wait up to `limit` for a file in `dir` whose name contains `part`.
fn wait_for(dir: &Path, part: &str, limit: Duration) -> PathBuf {
    let end = Instant::now() + limit;
    while Instant::now() < end {
        if let Some(p) = std::fs::read_dir(dir).ok().and_then(|r| {
            r.flatten()
                .map(|e| e.path())
                .find(|p| p.to_string_lossy().contains(part))
        }) {
            return p;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    panic!("no `{part}` in {} within {limit:?}", dir.display());
}

fn no_temporaries(dir: &Path) {
    let left: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .flatten()
        .map(|e| e.path())
        .filter(|p| {
            let n = p.file_name().unwrap().to_string_lossy().to_string();
            n.contains(".part") || n.contains(".tmp")
        })
        .collect();
    assert!(left.is_empty(), "temporary files left: {left:?}");
}

/// The log is complete (chunk CRCs, summary), marked interrupted, and its /log says so.
fn check_interrupted_log(path: &Path, signal: &str) -> f64 {
    let buf = std::fs::read(path).unwrap();
    let msgs = log_common::messages(&buf);
    assert!(!msgs.is_empty());
    let meta = log_common::metadata(&buf, "summary").expect("summary metadata");
    assert_eq!(meta["status"], "interrupted", "{meta:?}");
    assert_eq!(meta["failure_reason"], "");
    assert!(meta["interrupted_reason"].contains(signal), "{meta:?}");
    let t: f64 = meta["interrupted_at_t_s"].parse().unwrap();
    let last = msgs
        .iter()
        .rfind(|m| m.channel.topic == "/log")
        .map(log_common::json)
        .unwrap();
    let line = last["message"].as_str().unwrap();
    assert!(
        line.contains("INTERRUPTED") && line.contains(signal),
        "{line}"
    );
    // The per-step topics end at the time reached.
    let motion_end = msgs
        .iter()
        .filter(|m| m.channel.topic == "/sim/motion")
        .map(|m| m.log_time)
        .max()
        .unwrap();
    assert_eq!(motion_end, (t * 1e9).round() as u64);
    t
}

/// A copy of the bundled scenario `name` in `dir` as `file`, changed by `edit`, its hull file
/// made absolute.
fn bundled_copy(
    dir: &Path,
    name: &str,
    file: &str,
    edit: impl FnOnce(&mut serde_json::Value),
) -> PathBuf {
    let scenarios = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(scenarios.join(name)).unwrap()).unwrap();
    edit(&mut v);
    let hull = v["vessel"]["hull_file"].as_str().unwrap().to_string();
    v["vessel"]["hull_file"] = scenarios.join(hull).to_string_lossy().into_owned().into();
    let s = dir.join(file);
    std::fs::write(&s, v.to_string()).unwrap();
    s
}

#[test]
fn run_interrupted_by_sigint_and_sigterm_keeps_a_finished_log() {
    for (sig, code) in [("INT", 130), ("TERM", 143)] {
        let d = tempfile::tempdir().unwrap();
        let out = d.path().join("run.mcap");
        let mut c = bin();
        c.args([
            "run",
            "scenarios/wpc_sea_state5_rcs.json",
            "--duration-s",
            "80000",
            "--out",
        ])
        .arg(&out);
        let p = spawn(c);
        let pid = p.pid();
        wait_for(d.path(), ".part", Duration::from_secs(60));
        std::thread::sleep(Duration::from_millis(300));
        signal(pid, sig);
        let o = p.wait(Duration::from_secs(20));
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(code), "{stderr}");
        assert!(stderr.contains("interrupted"), "{stderr}");
        let t = check_interrupted_log(&out, &format!("SIG{sig}"));
        assert!(t > 0.0 && t < 100000.0);
        no_temporaries(d.path());
    }
}

#[test]
fn run_without_log_stops_on_sigint_and_a_killed_runs_part_file_is_removed() {
    let d = tempfile::tempdir().unwrap();
    // The main scenario at a tenth of its step, so that the run (8·10⁷ steps, tens of
    // seconds) is still under way when the signal comes.
    let s = bundled_copy(d.path(), "wpc_sea_state5_rcs.json", "fine_step.json", |v| {
        v["simulation"]["dt_s"] = 0.001.into();
    });
    let mut c = bin();
    c.args([
        "run",
        s.to_str().unwrap(),
        "--duration-s",
        "80000",
        "--no-log",
    ]);
    let p = spawn(c);
    let pid = p.pid();
    std::thread::sleep(Duration::from_millis(2500));
    signal(pid, "INT");
    let o = p.wait(Duration::from_secs(20));
    assert_eq!(o.status.code(), Some(130));
    // A log left by a killed run (its pid is not running: above Linux's largest pid_max) is
    // removed by the next run logging into the same folder; a short run completes.
    let stale = d.path().join("old.mcap.part4194303");
    std::fs::write(&stale, b"partial").unwrap();
    let o = bin()
        .args([
            "run",
            "scenarios/wpc_sea_state5_rcs.json",
            "--duration-s",
            "1",
            "--out",
        ])
        .arg(d.path().join("new.mcap"))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(!stale.exists());
    assert!(d.path().join("new.mcap").exists());
}

/// A design scenario on the synthetic WPC database (as in `tests/design_cli.rs`).
fn design_scenario(dir: &Path) -> PathBuf {
    let db = dir.join("db.json");
    std::fs::write(
        &db,
        serde_json::to_string(&model_wpc_database(0.4)).unwrap(),
    )
    .unwrap();
    let hull = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/hulls/wpc_model.json");
    let text = format!(
        r#"{{ "name": "sig_case", "vessel": {{ "hull_file": "{}" }}, "speed": {{ "froude": 0.4 }},
  "heading_deg": 180.0, "water": {{ "rho_kg_m3": 1000.0 }},
  "design": {{ "sea": {{ "irregular": {{ "hs_m": 0.1134 }} }}, "objectives": ["heave", "pitch"],
    "database_file": "db.json", "bounds": {{ "l_t_m": [0.5, 2.0] }},
    "controller": {{ "tfoil": {{ "pitch_up_rate_s": 0.2 }}, "tab": {{ "pitch_up_rate_s": -0.1 }} }} }} }}"#,
        hull.display()
    );
    let p = dir.join("sig_case.json");
    std::fs::write(&p, text).unwrap();
    p
}

fn optimize(s: &Path, out: &Path, gens: &str, extra: &[&str]) -> Command {
    let mut c = bin();
    c.args([
        "optimize",
        s.to_str().unwrap(),
        "--pop",
        "20",
        "--generations",
        gens,
        "--seed",
        "5",
        "--co-design",
        "--threads",
        "1",
    ])
    .arg("--out-dir")
    .arg(out)
    .args(extra);
    c
}

fn pareto(dir: &Path) -> serde_json::Value {
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("pareto.json")).unwrap()).unwrap();
    v["points"].clone()
}

#[test]
fn optimize_interrupted_writes_its_checkpoint_and_resumes_to_the_same_front() {
    let d = tempfile::tempdir().unwrap();
    let s = design_scenario(d.path());
    let gens = "60";
    let (a, b) = (d.path().join("a"), d.path().join("b"));
    let o = optimize(&s, &a, gens, &[]).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let p = spawn(optimize(&s, &b, gens, &[]));
    let pid = p.pid();
    wait_for(&b, "checkpoint.json", Duration::from_secs(60));
    signal(pid, "INT");
    let o = p.wait(Duration::from_secs(60));
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(130), "{stderr}");
    assert!(stderr.contains("--resume"), "{stderr}");
    assert!(b.join("checkpoint.json").exists());
    assert!(
        !b.join("pareto.json").exists(),
        "an interrupted run writes no front"
    );
    no_temporaries(&b);
    let o = bin()
        .args(["optimize", s.to_str().unwrap(), "--resume", "--co-design"])
        .args(["--threads", "1", "--out-dir"])
        .arg(&b)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(
        pareto(&a),
        pareto(&b),
        "resumed front = uninterrupted front"
    );
}

#[test]
fn tune_interrupted_during_its_logged_run_keeps_that_log() {
    let d = tempfile::tempdir().unwrap();
    // The paper's irregular case with its run sections, a long simulation.
    let s = bundled_copy(d.path(), "paper_case_irregular.json", "case.json", |v| {
        v["simulation"]["duration_s"] = 80000.0.into();
    });
    let out = d.path().join("tuned.json");
    let mut c = bin();
    c.args(["tune", s.to_str().unwrap(), "--budget", "12", "--out"])
        .arg(&out);
    let p = spawn(c);
    let pid = p.pid();
    wait_for(d.path(), "tuned.before.mcap.part", Duration::from_secs(120));
    std::thread::sleep(Duration::from_millis(300));
    signal(pid, "TERM");
    let o = p.wait(Duration::from_secs(30));
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(143), "{stderr}");
    assert!(
        out.exists(),
        "the tuned scenario was complete before the run"
    );
    check_interrupted_log(&d.path().join("tuned.before.mcap"), "SIGTERM");
    assert!(
        !d.path().join("tuned.after.mcap").exists(),
        "no run after the interruption"
    );
    no_temporaries(d.path());
}
