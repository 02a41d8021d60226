//! `ridecontrol hydro` and `ridecontrol rao` through the binary: success paths and bad input
//! (exit code 2, an error naming the file, the field and the accepted range, nothing written).

use ridecontrol::hydro::HydroDatabase;
use std::path::Path;
use std::process::{Command, Output};

const SMALL: &str = r#"{"name":"w3small","vessel":{"hull":{"name":"Wigley III","demihull":
 {"type":"wigley","length_m":3.0,"beam_m":0.3,"draught_m":0.1875,"alpha":0.0}},"kyy_m":0.75},
 "speed":{"froude":0.3},"heading_deg":180,"water":{"rho_kg_m3":1000},
 "hydro":{"stations":11,"panels_per_side":6,"frequencies":4,"radiation_frequencies":4}}"#;

fn run(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_ridecontrol"))
        .current_dir(dir)
        .args(args)
        .output()
        .unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn write(dir: &Path, name: &str, text: &str) {
    std::fs::write(dir.join(name), text).unwrap();
}

#[test]
fn hydro_writes_a_database_and_refuses_to_overwrite() {
    let d = tempfile::tempdir().unwrap();
    write(d.path(), "s.json", SMALL);
    let o = run(d.path(), &["hydro", "s.json", "--out", "db.json"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let db: HydroDatabase =
        serde_json::from_str(&std::fs::read_to_string(d.path().join("db.json")).unwrap()).unwrap();
    db.check_consistency().unwrap();
    assert_eq!(db.len(), 4);
    // radiation frequencies dropped for failed energy checks are named in the warnings, and
    // so is the number of upper-tail frequencies not solved when the tail stops early
    let dropped = db.warnings.iter().filter(|w| w.contains("dropped")).count();
    let not_solved: usize = db
        .warnings
        .iter()
        .filter_map(|w| w.rsplit("; ").next()?.strip_suffix(" rad/s not solved"))
        .map(|t| t.split(' ').next().unwrap().parse::<usize>().unwrap())
        .sum();
    assert_eq!(db.radiation.len() + dropped + not_solved, 4 + 4);
    assert!(String::from_utf8_lossy(&o.stdout).contains("wrote `db.json`"));
    let before = std::fs::read(d.path().join("db.json")).unwrap();
    let o = run(d.path(), &["hydro", "s.json", "--out", "db.json"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--force"), "{}", stderr(&o));
    assert_eq!(std::fs::read(d.path().join("db.json")).unwrap(), before);
    let o = run(
        d.path(),
        &["hydro", "s.json", "--out", "db.json", "--force"],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
}

#[test]
fn rao_prints_csv_and_plots_svg() {
    let d = tempfile::tempdir().unwrap();
    write(d.path(), "s.json", SMALL);
    let o = run(
        d.path(),
        &[
            "rao",
            "s.json",
            "--wavelength-over-length",
            "1:2:3",
            "--format",
            "csv",
            "--plot",
            "r.svg",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = String::from_utf8_lossy(&o.stdout);
    let lines: Vec<&str> = out.lines().collect();
    assert!(lines[0].starts_with("wavelength_over_length,omega_rad_s"));
    assert_eq!(lines.len(), 4);
    let svg = std::fs::read_to_string(d.path().join("r.svg")).unwrap();
    assert!(svg.contains("<svg") && svg.contains("lambda/L [-]") && svg.contains("[m/m]"));
    let o = run(
        d.path(),
        &[
            "rao",
            "s.json",
            "--omega-e-rad-s",
            "4:6:2",
            "--format",
            "json",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let we = v[1]["omega_e_rad_s"].as_f64().unwrap();
    assert!((we - 6.0).abs() < 1e-9, "{we}");
    // sign at the boundary: in long head waves the hull follows the surface, heave in phase
    // with the elevation at the LCG, bow-up pitch = surface slope = +90° ahead of it
    let o = run(
        d.path(),
        &[
            "rao",
            "s.json",
            "--wavelength-over-length",
            "30:30:1",
            "--format",
            "json",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let hp = v[0]["heave_phase_deg"].as_f64().unwrap();
    let pp = v[0]["pitch_phase_bow_up_deg"].as_f64().unwrap();
    assert!(hp.abs() < 3.0 && (pp - 90.0).abs() < 3.0, "{hp} {pp}");
}

/// Bad input: exit code 2, the message names the file, the field and the range, and no
/// output file appears.
fn assert_bad(dir: &Path, args: &[&str], needles: &[&str]) {
    let o = run(dir, args);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {e}");
    for n in needles {
        assert!(e.contains(n), "{args:?}: `{n}` not in: {e}");
    }
    assert!(!dir.join("out.json").exists());
    assert!(!dir.join("p.svg").exists());
    let leftovers: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().contains(".part"))
        .collect();
    assert!(leftovers.is_empty());
}

#[test]
fn bad_input_exits_2_naming_file_field_and_range() {
    let d = tempfile::tempdir().unwrap();
    let p = d.path();
    let hydro = |f: &'static str| ["hydro", f, "--out", "out.json"];
    // unknown field
    write(
        p,
        "unknown.json",
        &SMALL.replace("\"heading_deg\"", "\"headng\":1,\"heading_deg\""),
    );
    assert_bad(p, &hydro("unknown.json"), &["unknown.json", "headng"]);
    // negative dimension
    write(
        p,
        "neg.json",
        &SMALL.replace("\"beam_m\":0.3", "\"beam_m\":-0.3"),
    );
    assert_bad(
        p,
        &hydro("neg.json"),
        &[
            "neg.json",
            "vessel.hull.demihull.beam_m",
            "-0.3",
            "[0.01, 60] m",
        ],
    );
    // zero dimension
    write(
        p,
        "zero.json",
        &SMALL.replace("\"draught_m\":0.1875", "\"draught_m\":0"),
    );
    assert_bad(
        p,
        &hydro("zero.json"),
        &["zero.json", "draught_m", "[0.005, 20] m"],
    );
    // implausible dimension: a 3e9 m hull (its plant's eigen-decomposition never converges)
    write(
        p,
        "huge.json",
        &SMALL.replace("\"length_m\":3.0", "\"length_m\":3e9"),
    );
    assert_bad(
        p,
        &hydro("huge.json"),
        &[
            "huge.json",
            "demihull.length_m",
            "[0.5, 300] m",
            "300 m ship",
        ],
    );
    // slender-hull proportions: a beam of 0.6 L
    write(
        p,
        "wide.json",
        &SMALL.replace("\"beam_m\":0.3", "\"beam_m\":1.8"),
    );
    assert_bad(
        p,
        &hydro("wide.json"),
        &["wide.json", "demihull.beam_m", "= [0.02, 0.5] L"],
    );
    // frequency <= 0
    write(
        p,
        "freq.json",
        &SMALL.replace(
            "\"frequencies\":4",
            "\"frequencies\":4,\"omega_min_rad_s\":0",
        ),
    );
    assert_bad(
        p,
        &hydro("freq.json"),
        &["freq.json", "hydro.omega_min_rad_s", "[0.05, 60] rad/s"],
    );
    // unreadable file
    assert_bad(p, &hydro("missing.json"), &["missing.json"]);
    // stations out of order, in a hull file named by the scenario
    write(
        p,
        "hull.json",
        r#"{"name":"box","demihull":{"type":"offsets","draught_m":0.1,"stations":[
            {"x_m":0.0,"points_m":[[0.0,0.0],[0.1,0.0],[0.1,0.2]]},
            {"x_m":2.0,"points_m":[[0.0,0.0],[0.1,0.0],[0.1,0.2]]},
            {"x_m":1.0,"points_m":[[0.0,0.0],[0.1,0.0],[0.1,0.2]]}]}}"#,
    );
    write(
        p,
        "order.json",
        r#"{"name":"o","vessel":{"hull_file":"hull.json"},"speed":{"speed_mps":1.0},
            "heading_deg":180,"water":{"rho_kg_m3":1025}}"#,
    );
    assert_bad(
        p,
        &hydro("order.json"),
        &["hull.json", "demihull.stations[2].x_m", "increasing"],
    );
    // missing hull file
    write(
        p,
        "nohull.json",
        &std::fs::read_to_string(p.join("order.json"))
            .unwrap()
            .replace("hull.json", "nope.json"),
    );
    assert_bad(p, &hydro("nohull.json"), &["nope.json", "vessel.hull_file"]);
    // speed given twice
    write(
        p,
        "speed.json",
        &SMALL.replace("{\"froude\":0.3}", "{\"froude\":0.3,\"speed_kn\":2}"),
    );
    assert_bad(
        p,
        &hydro("speed.json"),
        &["speed.json", "`speed`", "exactly one"],
    );
    // rao: bad grid, no plot written
    write(p, "ok.json", SMALL);
    assert_bad(
        p,
        &[
            "rao",
            "ok.json",
            "--omega-rad-s",
            "0:2:3",
            "--plot",
            "p.svg",
        ],
        &["--omega-rad-s", "> 0"],
    );
    assert_bad(
        p,
        &[
            "rao",
            "ok.json",
            "--wavelength-over-length",
            "1:2",
            "--plot",
            "p.svg",
        ],
        &["first:last:count"],
    );
}

/// The lines starting with `warning:` on stderr.
fn warning_lines(o: &Output) -> Vec<String> {
    stderr(o)
        .lines()
        .filter(|l| l.starts_with("warning:"))
        .map(str::to_string)
        .collect()
}

/// `rao scenarios/wigley3.json` and the README's main command print at most one line per
/// warning kind of the database (each naming its count and what it means), and `--verbose`
/// prints every warning.
#[test]
fn database_warnings_print_one_line_per_kind() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let d = tempfile::tempdir().unwrap();
    let kinds = 6; // ridecontrol::hydro::WarningKind has six variants
    let w3 = root.join("scenarios/wigley3.json");
    let w3 = w3.to_str().unwrap();
    let o = run(d.path(), &["rao", w3]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let lines = warning_lines(&o);
    assert!(!lines.is_empty() && lines.len() <= kinds, "{lines:#?}");
    let mut unique = lines.clone();
    unique.dedup();
    assert_eq!(unique, lines);
    for l in &lines {
        assert!(
            l.contains(" section solves at ") && l.contains(" rad/s"),
            "a count and the frequencies: {l}"
        );
    }
    // the default grid: 81 points from lambda/L 0.5 to 3, uniform in wave frequency
    assert_eq!(String::from_utf8_lossy(&o.stdout).lines().count(), 81 + 3);
    let v = run(d.path(), &["rao", w3, "--verbose"]);
    assert!(warning_lines(&v).len() > lines.len());

    // the main scenario pinned to strip theory (whose warnings these are: the scenario uses
    // 2.5-D), its hull file made absolute
    let mut sc: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(root.join("scenarios/wpc_sea_state5_rcs.json")).unwrap(),
    )
    .unwrap();
    // (on demihull sections, as "auto" picks them for strip theory at this speed: the coupled
    // sections' gap resonances make the fluid-memory plant unstable)
    sc["hydro"]["method"] = "strip".into();
    sc["hydro"]["interaction"] = "auto".into();
    sc["vessel"]["hull_file"] = root
        .join("scenarios/hulls/wpc_model.json")
        .to_str()
        .unwrap()
        .into();
    let main = d.path().join("main_strip.json");
    std::fs::write(&main, serde_json::to_string(&sc).unwrap()).unwrap();
    let main = main.to_str().unwrap();
    let o = run(d.path(), &["run", main, "--duration-s", "2", "--no-log"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let lines = warning_lines(&o);
    assert!(lines.len() <= kinds, "{lines:#?}");
    for l in lines.iter().filter(|l| l.contains("(waves of ")) {
        assert!(
            l.contains("% of the sea's variance]"),
            "weighted by the sea: {l}"
        );
    }
    let db_path = d.path().join("main.json");
    let h = run(
        d.path(),
        &["hydro", main, "--out", db_path.to_str().unwrap()],
    );
    assert_eq!(h.status.code(), Some(0), "{}", stderr(&h));
    let db: HydroDatabase =
        serde_json::from_str(&std::fs::read_to_string(&db_path).unwrap()).unwrap();
    assert_eq!(lines.len(), db.warning_summary.len());
    let v = run(
        d.path(),
        &["run", main, "--duration-s", "2", "--no-log", "-v"],
    );
    assert_eq!(warning_lines(&v).len(), db.warnings.len());
}
