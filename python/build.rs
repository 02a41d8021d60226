//! Build identity of the binding for `ridecontrol.build_info()`: the source commit (with a
//! `+dirty` mark when the work tree differs from it), the compiler and the target. Identical
//! results across machines need identical builds, so a study compares these on every worker.

use std::process::Command;

fn git(args: &[&str]) -> Option<String> {
    let out = Command::new("git")
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .ok()?;
    if !out.status.success() {
        return None;
    }
    let s = String::from_utf8(out.stdout).ok()?.trim().to_string();
    (!s.is_empty()).then_some(s)
}

fn main() {
    let commit = git(&["rev-parse", "HEAD"]);
    let dirty = commit.is_some()
        && git(&[
            "status",
            "--porcelain",
            "--untracked-files=no",
            "--",
            "../src",
            "../Cargo.toml",
            "../Cargo.lock",
            "src",
            "Cargo.toml",
        ])
        .is_some();
    let commit = match (commit, dirty) {
        (Some(c), true) => format!("{c}+dirty"),
        (Some(c), false) => c,
        (None, _) => std::env::var("RIDECONTROL_COMMIT").unwrap_or_else(|_| "unknown".into()),
    };
    println!("cargo:rustc-env=RIDECONTROL_BUILD_COMMIT={commit}");
    for p in ["HEAD", "index", "logs/HEAD"] {
        if let Some(path) = git(&["rev-parse", "--git-path", p]) {
            let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(path);
            println!("cargo:rerun-if-changed={}", path.display());
        }
    }
    println!("cargo:rerun-if-env-changed=RIDECONTROL_COMMIT");
    let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into());
    let version = Command::new(rustc)
        .arg("--version")
        .output()
        .ok()
        .and_then(|o| String::from_utf8(o.stdout).ok())
        .map(|s| s.trim().to_string())
        .unwrap_or_else(|| "unknown".into());
    println!("cargo:rustc-env=RIDECONTROL_BUILD_RUSTC={version}");
    println!(
        "cargo:rustc-env=RIDECONTROL_BUILD_TARGET={}",
        std::env::var("TARGET").unwrap_or_default()
    );
    println!(
        "cargo:rustc-env=RIDECONTROL_BUILD_PROFILE={}",
        std::env::var("PROFILE").unwrap_or_default()
    );
}
