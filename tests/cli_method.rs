//! `hydro.method` and `--method` through the binary: the `"auto"` criterion's choice and its
//! reason on the method line, the forced `"2.5d"` refused with exit code 2, an error naming
//! the field and nothing written (heading, a hull whose march cannot start, a speed below
//! the method's validity, an explicit strip-theory `interaction`, a bad `hydro.highspeed`),
//! the command-line override, and `rao --method strip,2.5d` (both tables, a `method` column,
//! one plot).

use ridecontrol::hydro::HydroDatabase;
use std::path::Path;
use std::process::{Command, Output};

/// A small Wigley III catamaran (its sections vanish at the bow) at Froude number `fn_`,
/// heading `heading`, with `hydro` extra fields `extra`.
fn wigley(fn_: f64, heading: f64, extra: &str) -> String {
    format!(
        r#"{{"name":"w3","vessel":{{"hull":{{"name":"Wigley III","demihull":
        {{"type":"wigley","length_m":3.0,"beam_m":0.3,"draught_m":0.1875,"alpha":0.0}},
        "spacing_m":1.2}},"kyy_m":0.75}},
        "speed":{{"froude":{fn_}}},"heading_deg":{heading},"water":{{"rho_kg_m3":1000}},
        "hydro":{{"stations":11,"panels_per_side":6,"frequencies":4,"radiation_frequencies":8{extra}}}}}"#
    )
}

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

fn read_db(dir: &Path) -> HydroDatabase {
    serde_json::from_str(&std::fs::read_to_string(dir.join("db.json")).unwrap()).unwrap()
}

/// Exit code 2, every `needle` in stderr, no output file.
fn assert_refused(dir: &Path, scenario: &str, extra_args: &[&str], needles: &[&str]) {
    let _ = std::fs::remove_file(dir.join("db.json"));
    let mut args = vec!["hydro", scenario, "--out", "db.json"];
    args.extend_from_slice(extra_args);
    let o = run(dir, &args);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {e}");
    for n in needles {
        assert!(e.contains(n), "{args:?}: `{n}` not in: {e}");
    }
    assert!(!dir.join("db.json").exists(), "{args:?}: output written");
}

#[test]
fn auto_picks_2_5d_in_head_seas_at_fn_0_45_and_strip_below_fn_0_4_with_the_reason() {
    let d = tempfile::tempdir().unwrap();
    let p = d.path();
    write(p, "fast.json", &wigley(0.45, 180.0, ""));
    let o = run(p, &["hydro", "fast.json", "--out", "db.json"]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(0), "{e}");
    assert!(
        e.contains("hydro: 2.5d (auto: head seas, Fn 0.450 >= 0.4"),
        "{e}"
    );
    let db = read_db(p);
    assert_eq!(db.method.as_deref(), Some("2.5d"));
    assert!(db.method_reason.as_deref().unwrap().starts_with("auto:"));
    assert!(db.radiation.is_empty() && db.radiation_at_speed.len() == 4 + 8);
    db.check_consistency().unwrap();
    // an explicit interaction is unused under "auto" resolving to 2.5-D, and the line says so
    write(
        p,
        "inter.json",
        &wigley(0.45, 180.0, r#","interaction":true"#),
    );
    let o = run(p, &["hydro", "inter.json", "--out", "db.json", "--force"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("hydro.interaction unused"),
        "{}",
        stderr(&o)
    );

    write(p, "slow.json", &wigley(0.3, 180.0, ""));
    let o = run(p, &["hydro", "slow.json", "--out", "db.json", "--force"]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(0), "{e}");
    assert!(e.contains("hydro: strip (auto: Fn 0.300 < 0.4"), "{e}");
    assert_eq!(read_db(p).method.as_deref(), Some("strip"));

    write(p, "oblique.json", &wigley(0.45, 150.0, ""));
    let o = run(p, &["hydro", "oblique.json", "--out", "db.json", "--force"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("heading 30.0 deg off head seas"),
        "{}",
        stderr(&o)
    );
    assert_eq!(read_db(p).method.as_deref(), Some("strip"));

    // the command line overrides the file
    let o = run(
        p,
        &[
            "hydro",
            "fast.json",
            "--out",
            "db.json",
            "--force",
            "--method",
            "strip",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("hydro: strip (given)"),
        "{}",
        stderr(&o)
    );
    assert_eq!(read_db(p).method.as_deref(), Some("strip"));
    // a database written before the method was recorded still loads
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(p.join("db.json")).unwrap()).unwrap();
    v.as_object_mut().unwrap().remove("method");
    let old: HydroDatabase = serde_json::from_value(v).unwrap();
    assert!(old.method.is_none());
}

#[test]
fn forced_2_5d_outside_its_validity_is_refused_naming_the_field() {
    let d = tempfile::tempdir().unwrap();
    let p = d.path();
    let forced = r#","method":"2.5d""#;
    write(p, "oblique.json", &wigley(0.45, 150.0, forced));
    assert_refused(
        p,
        "oblique.json",
        &[],
        &["oblique.json", "heading_deg", "head seas"],
    );
    write(p, "slow.json", &wigley(0.15, 180.0, forced));
    assert_refused(
        p,
        "slow.json",
        &[],
        &["speed.froude", "Fn >= 0.2", "Fn 0.150", "upstream"],
    );
    write(
        p,
        "inter.json",
        &wigley(0.45, 180.0, &format!(r#"{forced},"interaction":false"#)),
    );
    assert_refused(
        p,
        "inter.json",
        &[],
        &["hydro.interaction", "hydro.method", "strip-theory"],
    );
    write(
        p,
        "hs.json",
        &wigley(
            0.45,
            180.0,
            &format!(r#"{forced},"highspeed":{{"fs_growth":3}}"#),
        ),
    );
    assert_refused(
        p,
        "hs.json",
        &[],
        &["hydro.highspeed.fs_growth", "[1, 1.5]"],
    );
    write(p, "typo.json", &wigley(0.45, 180.0, r#","method":"3d""#));
    assert_refused(p, "typo.json", &[], &["3d", "2.5d"]);
    // a prismatic hull (full section at the bow) in a hull file: the march cannot start
    write(
        p,
        "box.json",
        r#"{"name":"box","demihull":{"type":"offsets","draught_m":0.1,"stations":[
            {"x_m":0.0,"points_m":[[0.0,0.0],[0.1,0.0],[0.1,0.2]]},
            {"x_m":2.0,"points_m":[[0.0,0.0],[0.1,0.0],[0.1,0.2]]}]}}"#,
    );
    write(
        p,
        "blunt.json",
        r#"{"name":"b","vessel":{"hull_file":"box.json"},"speed":{"froude":0.5},
            "heading_deg":180,"water":{"rho_kg_m3":1025},"hydro":{"method":"2.5d"}}"#,
    );
    assert_refused(
        p,
        "blunt.json",
        &[],
        &["vessel.hull_file", "box.json", "100.0 %", "bow section"],
    );
    // the same from the command line; "auto" sends it to strip theory and names why
    write(
        p,
        "blunt_auto.json",
        r#"{"name":"b","vessel":{"hull_file":"box.json"},"speed":{"froude":0.5},
            "heading_deg":180,"water":{"rho_kg_m3":1025},"hydro":{"frequencies":4,"radiation_frequencies":4}}"#,
    );
    assert_refused(
        p,
        "blunt_auto.json",
        &["--method", "2.5d"],
        &["vessel.hull_file", "--method 2.5d"],
    );
    let o = run(p, &["hydro", "blunt_auto.json", "--out", "db.json"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("hydro: strip (auto: bow section 100.0 %"),
        "{}",
        stderr(&o)
    );
    // a bad --method value
    assert_refused(
        p,
        "blunt_auto.json",
        &["--method", "panel"],
        &["--method", "panel"],
    );
}

#[test]
fn rao_with_two_methods_prints_both_and_plots_them_together() {
    let d = tempfile::tempdir().unwrap();
    let p = d.path();
    write(p, "fast.json", &wigley(0.45, 180.0, ""));
    let grid = ["--wavelength-over-length", "1:2:3"];
    let o = run(
        p,
        &[
            &[
                "rao",
                "fast.json",
                "--method",
                "strip,2.5d",
                "--format",
                "csv",
            ],
            &grid[..],
        ]
        .concat(),
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = String::from_utf8_lossy(&o.stdout);
    let lines: Vec<&str> = out.lines().collect();
    assert!(
        lines[0].starts_with("method,wavelength_over_length"),
        "{out}"
    );
    assert_eq!(
        lines.iter().filter(|l| l.starts_with("strip,")).count(),
        3,
        "{out}"
    );
    assert_eq!(
        lines.iter().filter(|l| l.starts_with("2.5d,")).count(),
        3,
        "{out}"
    );
    let e = stderr(&o);
    assert!(
        e.contains("hydro: strip (given)") && e.contains("hydro: 2.5d (given)"),
        "{e}"
    );
    let o = run(
        p,
        &[
            &[
                "rao",
                "fast.json",
                "--method",
                "strip,2.5d",
                "--format",
                "json",
                "--plot",
                "r.svg",
            ],
            &grid[..],
        ]
        .concat(),
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let methods: Vec<&str> = v
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["method"].as_str().unwrap())
        .collect();
    assert_eq!(methods, ["strip", "strip", "strip", "2.5d", "2.5d", "2.5d"]);
    let svg = std::fs::read_to_string(p.join("r.svg")).unwrap();
    assert!(svg.contains("strip: heave") && svg.contains("2.5d: pitch"));
    // one method: the table as before, no method column
    let o = run(
        p,
        &[&["rao", "fast.json", "--format", "csv"], &grid[..]].concat(),
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(String::from_utf8_lossy(&o.stdout).starts_with("wavelength_over_length"));
    assert!(stderr(&o).contains("hydro: 2.5d (auto"), "{}", stderr(&o));
}
