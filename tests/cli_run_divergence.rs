//! `ridecontrol run` on a run that diverges: exit code 1, the time and
//! state of the divergence on stderr, and the MCAP log closed cleanly with the failure
//! recorded (readable by the `mcap` crate with chunk CRCs checked, `/log` holds the error
//! line, the `summary` metadata says `failed`).
//!
//! The divergence is deterministic and does not depend on the controller or on a kernel
//! fit: the WPC at 3.7 m/s (Fn 0.6) in a long regular head wave (λ/L = 6) with the
//! constant-coefficient plant frozen at that encounter frequency (2.6 rad/s). There the strip
//! coefficients' speed terms (U/ω_e²)B⁰ in A35, A53 and (U²/ω_e²)A⁰ in A55 make M + A(ω_e)
//! strongly non-symmetric, and the frozen plant has a real eigenvalue of about +3 1/s: the
//! state grows by e³ per second until the divergence check stops the run.

use std::path::{Path, PathBuf};
use std::process::Command;

/// A temporary folder with the hull file and the diverging scenario `diverge.json`.
fn setup() -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    std::fs::create_dir_all(dir.path().join("hulls")).unwrap();
    std::fs::copy(
        root.join("scenarios/hulls/wpc_model.json"),
        dir.path().join("hulls/wpc_model.json"),
    )
    .unwrap();
    let s = serde_json::json!({
        "name": "diverge",
        "vessel": {"hull_file": "hulls/wpc_model.json"},
        "speed": {"speed_mps": 3.7},
        "heading_deg": 180.0,
        "water": {"rho_kg_m3": 1025.0},
        "hydro": {"stations": 21, "panels_per_side": 8, "frequencies": 16,
                  "omega_max_rad_s": 6.0, "radiation_frequencies": 12},
        "sea": {"type": "regular", "amplitude_m": 0.01, "wavelength_over_length": 6.0,
                "heading_deg": 180.0},
        "simulation": {"duration_s": 60.0, "dt_s": 0.01, "seed": 1,
                       "plant": "constant_coefficient", "method": "exact", "ramp_s": 2.0}
    });
    let path = dir.path().join("diverge.json");
    std::fs::write(&path, serde_json::to_string_pretty(&s).unwrap()).unwrap();
    (dir, path)
}

#[test]
fn a_diverging_run_exits_1_names_time_and_state_and_closes_its_log_as_failed() {
    let (dir, _) = setup();
    let out = Command::new(env!("CARGO_BIN_EXE_ridecontrol"))
        .current_dir(dir.path())
        .args(["run", "diverge.json", "--out", "diverge.mcap"])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "stderr: {stderr}");
    // the time and the state that diverged
    let at = stderr
        .find("diverged at t = ")
        .unwrap_or_else(|| panic!("{stderr}"));
    let t_s: f64 = stderr[at + 16..]
        .split(' ')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert!(t_s > 0.0 && t_s < 60.0, "{stderr}");
    for field in ["heave", "pitch", "heave velocity", "pitch rate"] {
        assert!(stderr.contains(field), "no {field} in: {stderr}");
    }
    // which limit stopped it: the pitch range of the linear model (it is reached first here)
    // or the state-norm limit
    assert!(
        stderr.contains("beyond the linear model's range") || stderr.contains("state norm"),
        "no reason in: {stderr}"
    );
    assert!(
        stderr.contains("diverge.mcap"),
        "log path not named: {stderr}"
    );

    // the log: complete and readable (summary, indexes, chunk CRCs), marked failed
    let buf = std::fs::read(dir.path().join("diverge.mcap")).unwrap();
    assert!(buf.starts_with(b"\x89MCAP0\r\n") && buf.ends_with(b"\x89MCAP0\r\n"));
    let msgs: Vec<mcap::Message> =
        mcap::MessageStream::new_with_options(&buf, mcap::read::Options::ValidateChunkCrcs.into())
            .unwrap()
            .collect::<Result<_, _>>()
            .unwrap();
    let summary = mcap::Summary::read(&buf).unwrap().expect("summary section");
    let meta = |name: &str| {
        let idx = summary
            .metadata_indexes
            .iter()
            .find(|m| m.name == name)
            .unwrap_or_else(|| panic!("no `{name}` metadata"));
        mcap::read::metadata(&buf, idx).unwrap().metadata
    };
    let s = meta("summary");
    assert_eq!(s["status"], "failed", "{s:?}");
    assert!(s["failure_reason"].contains("diverged"), "{s:?}");
    let last_t: f64 = s["last_t_s"].parse().unwrap();
    assert!(last_t > 0.0 && last_t <= t_s, "{last_t} vs {t_s}");
    assert_eq!(meta("scenario")["scenario"], "diverge");
    let errors: Vec<String> = msgs
        .iter()
        .filter(|m| m.channel.topic == "/log")
        .map(|m| serde_json::from_slice::<serde_json::Value>(&m.data).unwrap())
        .filter(|v| v["level"] == 4)
        .map(|v| v["message"].as_str().unwrap().to_string())
        .collect();
    assert!(
        errors
            .iter()
            .any(|e| e.contains("FAILED") && e.contains("diverged")),
        "{errors:?}"
    );
    // every per-step message ends before the divergence, and the motion stream is complete
    // up to the last logged step
    let motion: Vec<f64> = msgs
        .iter()
        .filter(|m| m.channel.topic == "/sim/motion")
        .map(|m| {
            serde_json::from_slice::<serde_json::Value>(&m.data).unwrap()["t_s"]
                .as_f64()
                .unwrap()
        })
        .collect();
    assert!(!motion.is_empty());
    assert!(motion.iter().all(|t| *t <= t_s));
    assert!((motion[motion.len() - 1] - last_t).abs() < 1e-9);
    // no temporary file left behind
    let names: Vec<String> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert!(names.iter().all(|n| !n.ends_with(".part")), "{names:?}");
}
