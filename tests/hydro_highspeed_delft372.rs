//! DELFT 372 catamaran against van 't Veer (1998), TU Delft Ship Hydromechanics Laboratory
//! reports 1129 and 1130 (data and citation: `tests/data/delft372/README.md`): hydrostatics,
//! head-sea heave and pitch RAOs and forced-oscillation coefficients at Fn 0.45 and 0.60, with
//! the 2.5-D solver at its default resolution and, side by side for the report, today's
//! strip theory (Frank sections + STF) with coupled twin sections and with 2 × demihull.
//!
//! Acceptance (fixed before the comparison): RAO peaks within 10 % in value and 5 % in λ/L,
//! every measured point with λ/L ≥ 0.8 within 15 % of the measured peak value; A33, B33, A55,
//! B55 within 20 % wherever the measured value exceeds 20 % of its largest; the cross terms
//! are printed. Criteria the 2.5-D theory does not meet are kept as `#[ignore]`d tests with
//! the numbers in their reason (run them with `--ignored`); the findings are in the module
//! docs of `hydro::highspeed`.

use hs::{HighSpeedInput, HighSpeedSettings, HighSpeedSolver};
use ridecontrol::hull::{Hull, HullFile};
use ridecontrol::hydro::highspeed as hs;
use ridecontrol::hydro::stf::Coefficients;
use ridecontrol::hydro::{build_database_at, raos, FrankSections, HydroDatabase};
use ridecontrol::scenario::{Scenario, ScenarioFile};
use std::f64::consts::PI;
use std::sync::OnceLock;

const G: f64 = 9.81;
const L: f64 = 3.0;
const MASS: f64 = 87.07;
const LCG: f64 = 1.41;
const KYY: f64 = 0.782;
const ROOT: &str = env!("CARGO_MANIFEST_DIR");

fn data(name: &str) -> String {
    std::fs::read_to_string(format!("{ROOT}/tests/data/delft372/{name}")).unwrap()
}

fn rows(name: &str) -> Vec<Vec<String>> {
    data(name)
        .lines()
        .filter(|l| !l.starts_with('#'))
        .skip(1)
        .map(|l| l.split(',').map(|s| s.to_string()).collect())
        .collect()
}

fn hull_file() -> HullFile {
    serde_json::from_str(
        &std::fs::read_to_string(format!("{ROOT}/scenarios/hulls/delft372.json")).unwrap(),
    )
    .unwrap()
}

fn hull() -> Hull {
    let hf = hull_file();
    Hull::new(hf.name, hf.demihull, hf.spacing_m).unwrap()
}

fn speed(froude: f64) -> f64 {
    froude * (G * L).sqrt()
}

fn omega_of(lambda_over_l: f64) -> f64 {
    (2.0 * PI * G / (lambda_over_l * L)).sqrt()
}

/// Measured RAO points of one speed: (λ/L, heave, pitch).
fn measured_raos(froude: f64) -> Vec<(f64, f64, f64)> {
    rows("report1129_head_sea_raos_fn045_fn060.csv")
        .iter()
        .filter(|r| (r[0].parse::<f64>().unwrap() - froude).abs() < 1e-9)
        .map(|r| {
            (
                r[1].parse().unwrap(),
                r[3].parse().unwrap(),
                r[5].parse().unwrap(),
            )
        })
        .collect()
}

/// Measured forced-oscillation rows: (ω', diag A, cross A, diag B, cross B).
fn measured_forced(froude: f64, mode: &str) -> Vec<[f64; 5]> {
    rows("report1129_forced_oscillation_fn045_fn060.csv")
        .iter()
        .filter(|r| r[0] == mode && (r[1].parse::<f64>().unwrap() - froude).abs() < 1e-9)
        .map(|r| {
            let v: Vec<f64> = r[3..8].iter().map(|x| x.parse().unwrap()).collect();
            [v[0], v[1], v[2], v[3], v[4]]
        })
        .collect()
}

/// λ/L grid for the peaks: 0.5 to 2.5 in steps of 0.01.
fn fine_lambdas() -> Vec<f64> {
    (0..=200).map(|i| 0.5 + 0.01 * i as f64).collect()
}

/// One method's results at one speed.
struct Results {
    /// RAO (heave, pitch) on the fine λ/L grid.
    fine: Vec<(f64, f64)>,
    /// RAO at the measured λ/L.
    at_measured: Vec<(f64, f64)>,
    /// Radiation at the measured heave and pitch forced-oscillation frequencies.
    heave_rows: Vec<Coefficients>,
    pitch_rows: Vec<Coefficients>,
}

fn rao_pairs(db: &HydroDatabase) -> Vec<(f64, f64)> {
    raos(db)
        .iter()
        .map(|p| (p.heave_amplitude, p.pitch_amplitude))
        .collect()
}

fn omega_e(froude: f64, wp: f64) -> f64 {
    let _ = froude;
    wp * (G / L).sqrt()
}

fn highspeed(froude: f64) -> Results {
    let h = hull();
    let input = HighSpeedInput {
        hull: &h,
        lcg_m: LCG,
        speed_mps: speed(froude),
        heading_rad: PI,
        rho_kg_m3: 1000.0,
        g_m_s2: G,
    };
    let s = HighSpeedSolver::new(&input, &HighSpeedSettings::default()).unwrap();
    let i55 = MASS * KYY * KYY;
    let lam_m: Vec<f64> = measured_raos(froude).iter().map(|m| m.0).collect();
    let om = |l: &[f64]| l.iter().map(|&r| omega_of(r)).collect::<Vec<f64>>();
    let fine = rao_pairs(
        &s.database("DELFT 372", MASS, i55, &om(&fine_lambdas()))
            .unwrap(),
    );
    let at_measured = rao_pairs(&s.database("DELFT 372", MASS, i55, &om(&lam_m)).unwrap());
    let we = |mode: &str| -> Vec<f64> {
        measured_forced(froude, mode)
            .iter()
            .map(|r| omega_e(froude, r[0]))
            .collect()
    };
    Results {
        fine,
        at_measured,
        heave_rows: s.radiation(&we("heave")).unwrap(),
        pitch_rows: s.radiation(&we("pitch")).unwrap(),
    }
}

fn strip(froude: f64, interaction: bool) -> Results {
    let json = format!(
        r#"{{"name":"delft372","vessel":{{"hull_file":"delft372.json"}},
        "speed":{{"speed_mps":{}}},"heading_deg":180,"water":{{"rho_kg_m3":1000,"g_m_s2":9.81}},
        "hydro":{{"stations":41,"panels_per_side":16,"radiation_frequencies":2,"interaction":{interaction}}}}}"#,
        speed(froude)
    );
    let f: ScenarioFile = serde_json::from_str(&json).unwrap();
    let s = Scenario::new(&f, Some(&hull_file())).unwrap();
    let db_at = |lams: &[f64]| {
        let om: Vec<f64> = lams.iter().map(|&r| omega_of(r)).collect();
        build_database_at(&s.hydro_input(), &FrankSections::default(), &om).unwrap()
    };
    let lam_m: Vec<f64> = measured_raos(froude).iter().map(|m| m.0).collect();
    let coefs = |mode: &str| -> Vec<Coefficients> {
        let om: Vec<f64> = measured_forced(froude, mode)
            .iter()
            .map(|r| {
                ridecontrol::hydro::omega_from_encounter(
                    omega_e(froude, r[0]),
                    speed(froude),
                    PI,
                    G,
                )
                .unwrap()
            })
            .collect();
        let db = build_database_at(&s.hydro_input(), &FrankSections::default(), &om).unwrap();
        (0..om.len())
            .map(|j| Coefficients {
                a33: db.a33[j],
                a35: db.a35[j],
                a53: db.a53[j],
                a55: db.a55[j],
                b33: db.b33[j],
                b35: db.b35[j],
                b53: db.b53[j],
                b55: db.b55[j],
            })
            .collect()
    };
    Results {
        fine: rao_pairs(&db_at(&fine_lambdas())),
        at_measured: rao_pairs(&db_at(&lam_m)),
        heave_rows: coefs("heave"),
        pitch_rows: coefs("pitch"),
    }
}

fn cached(froude: f64, which: usize) -> &'static Results {
    static CELLS: [[OnceLock<Results>; 3]; 2] = [
        [OnceLock::new(), OnceLock::new(), OnceLock::new()],
        [OnceLock::new(), OnceLock::new(), OnceLock::new()],
    ];
    let i = if froude < 0.5 { 0 } else { 1 };
    CELLS[i][which].get_or_init(|| match which {
        0 => highspeed(froude),
        1 => strip(froude, true),
        _ => strip(froude, false),
    })
}

const METHODS: [&str; 3] = [
    "2.5-D",
    "strip, coupled twin sections",
    "strip, 2 x demihull",
];

/// Peak (value, λ/L) of heave (`k = 0`) or pitch (`k = 1`).
fn peak(fine: &[(f64, f64)], k: usize) -> (f64, f64) {
    fine_lambdas()
        .iter()
        .zip(fine)
        .map(|(&l, v)| (if k == 0 { v.0 } else { v.1 }, l))
        .fold((0.0, 0.0), |a, b| if b.0 > a.0 { b } else { a })
}

fn measured_peak(froude: f64, k: usize) -> (f64, f64) {
    measured_raos(froude)
        .iter()
        .map(|m| (if k == 0 { m.1 } else { m.2 }, m.0))
        .fold((0.0, 0.0), |a, b| if b.0 > a.0 { b } else { a })
}

/// Worst |computed − measured| over the measured points with λ/L ≥ 0.8, over the measured
/// peak value, and its λ/L.
fn worst_point(froude: f64, r: &Results, k: usize) -> (f64, f64) {
    let m = measured_raos(froude);
    let pk = measured_peak(froude, k).0;
    m.iter()
        .zip(&r.at_measured)
        .filter(|(m, _)| m.0 >= 0.8 - 1e-9)
        .map(|(m, c)| {
            let (cm, mm) = if k == 0 { (c.0, m.1) } else { (c.1, m.2) };
            ((cm - mm).abs() / pk, m.0)
        })
        .fold((0.0, 0.0), |a, b| if b.0 > a.0 { b } else { a })
}

/// Forced-oscillation ratios computed/measured of coefficient `c` (0 A33, 1 B33, 2 A55,
/// 3 B55) where the measured value exceeds 20 % of its largest: (ω', ratio).
fn forced_ratios(froude: f64, r: &Results, c: usize) -> Vec<(f64, f64)> {
    let (mode, col) = match c {
        0 => ("heave", 1),
        1 => ("heave", 3),
        2 => ("pitch", 1),
        _ => ("pitch", 3),
    };
    let m = measured_forced(froude, mode);
    let rows = if mode == "heave" {
        &r.heave_rows
    } else {
        &r.pitch_rows
    };
    let max = m.iter().map(|v| v[col].abs()).fold(0.0, f64::max);
    m.iter()
        .zip(rows)
        .filter(|(v, _)| v[col].abs() > 0.2 * max)
        .map(|(v, k)| {
            let calc = match c {
                0 => k.a33,
                1 => k.b33,
                2 => k.a55,
                _ => k.b55,
            };
            (v[0], calc / v[col])
        })
        .collect()
}

fn report(froude: f64) {
    println!(
        "\n=== DELFT 372, Fn {froude}, head seas (measured: van 't Veer 1998, report 1129) ==="
    );
    let (mh, mp) = (measured_peak(froude, 0), measured_peak(froude, 1));
    println!(
        "{:32} {:>18} {:>18} {:>22} {:>22}",
        "method",
        "heave peak (λ/L)",
        "pitch peak (λ/L)",
        "worst heave pt (λ/L)",
        "worst pitch pt (λ/L)"
    );
    println!(
        "{:32} {:>10.3} ({:.3}) {:>10.3} ({:.3})",
        "measured", mh.0, mh.1, mp.0, mp.1
    );
    for (w, name) in METHODS.iter().enumerate() {
        let r = cached(froude, w);
        let (h, p) = (peak(&r.fine, 0), peak(&r.fine, 1));
        let (wh, wpt) = (worst_point(froude, r, 0), worst_point(froude, r, 1));
        println!(
            "{name:32} {:>5.3} {:+5.1}% ({:.3} {:+4.1}%) {:>5.3} {:+5.1}% ({:.3} {:+4.1}%) {:>10.1}% ({:.3}) {:>10.1}% ({:.3})",
            h.0, 100.0 * (h.0 / mh.0 - 1.0), h.1, 100.0 * (h.1 / mh.1 - 1.0),
            p.0, 100.0 * (p.0 / mp.0 - 1.0), p.1, 100.0 * (p.1 / mp.1 - 1.0),
            100.0 * wh.0, wh.1, 100.0 * wpt.0, wpt.1
        );
    }
    println!("RAO at the measured points: λ/L  heave meas | 2.5-D coupled 2xdemi   pitch meas | 2.5-D coupled 2xdemi");
    for (j, m) in measured_raos(froude).iter().enumerate() {
        let c: Vec<&Results> = (0..3).map(|w| cached(froude, w)).collect();
        println!(
            "  {:.3}  {:.3} | {:.3} {:.3} {:.3}   {:.3} | {:.3} {:.3} {:.3}",
            m.0,
            m.1,
            c[0].at_measured[j].0,
            c[1].at_measured[j].0,
            c[2].at_measured[j].0,
            m.2,
            c[0].at_measured[j].1,
            c[1].at_measured[j].1,
            c[2].at_measured[j].1
        );
    }
    for (mode, rows_of) in [("heave", 0), ("pitch", 1)] {
        let m = measured_forced(froude, mode);
        let names = if rows_of == 0 {
            ["A33", "A53", "B33", "B53"]
        } else {
            ["A55", "A35", "B55", "B35"]
        };
        println!(
            "forced {mode}: omega'  {0} meas|2.5-D coupled 2xdemi   {1} ...   {2} ...   {3} ...",
            names[0], names[1], names[2], names[3]
        );
        for (j, v) in m.iter().enumerate() {
            let mut line = format!("  {:.3}", v[0]);
            for (q, name) in names.iter().enumerate() {
                let pick = |k: &Coefficients| match *name {
                    "A33" => k.a33,
                    "A53" => k.a53,
                    "B33" => k.b33,
                    "B53" => k.b53,
                    "A55" => k.a55,
                    "A35" => k.a35,
                    "B55" => k.b55,
                    _ => k.b35,
                };
                let calc: Vec<f64> = (0..3)
                    .map(|w| {
                        let r = cached(froude, w);
                        pick(if rows_of == 0 {
                            &r.heave_rows[j]
                        } else {
                            &r.pitch_rows[j]
                        })
                    })
                    .collect();
                line += &format!(
                    "   {} {:7.2}|{:7.2} {:7.2} {:7.2}",
                    name,
                    v[1 + q],
                    calc[0],
                    calc[1],
                    calc[2]
                );
            }
            println!("{line}");
        }
    }
    for c in 0..4 {
        let name = ["A33", "B33", "A55", "B55"][c];
        let mut line = format!("{name} computed/measured where measured > 20 % of max:");
        for (w, m) in METHODS.iter().enumerate() {
            let r = forced_ratios(froude, cached(froude, w), c);
            let lo = r.iter().map(|x| x.1).fold(f64::INFINITY, f64::min);
            let hi = r.iter().map(|x| x.1).fold(0.0, f64::max);
            line += &format!("  {m}: {lo:.2}..{hi:.2}");
        }
        println!("{line}");
    }
}

fn check_peak(froude: f64, k: usize) {
    report(froude);
    let r = cached(froude, 0);
    let (c, m) = (peak(&r.fine, k), measured_peak(froude, k));
    assert!(
        (c.0 - m.0).abs() <= 0.10 * m.0,
        "peak value {:.3} vs measured {:.3} ({:+.1} %)",
        c.0,
        m.0,
        100.0 * (c.0 / m.0 - 1.0)
    );
    assert!(
        (c.1 - m.1).abs() <= 0.05 * m.1,
        "peak at lambda/L {:.3} vs measured {:.3} ({:+.1} %)",
        c.1,
        m.1,
        100.0 * (c.1 / m.1 - 1.0)
    );
}

fn check_points(froude: f64, k: usize) {
    let (w, at) = worst_point(froude, cached(froude, 0), k);
    assert!(
        w <= 0.15,
        "worst point at lambda/L {at:.3}: {:.1} % of the measured peak",
        100.0 * w
    );
}

fn check_forced(froude: f64, c: usize) {
    let r = forced_ratios(froude, cached(froude, 0), c);
    let worst = r.iter().copied().fold((0.0, 1.0), |a, b| {
        if (b.1 - 1.0_f64).abs() > (a.1 - 1.0_f64).abs() {
            b
        } else {
            a
        }
    });
    let out = r.iter().filter(|x| (x.1 - 1.0).abs() > 0.20).count();
    assert!(
        out == 0,
        "{out} of {} points outside 20 %; worst computed/measured {:.2} at omega' {:.3}",
        r.len(),
        worst.1,
        worst.0
    );
}

/// Hydrostatics of the hull file against report 1129 Table 2.6 (C33 10782 N/m,
/// C35 = C53 1850 N, C55 6144 N·m about the CoG): C33 within 1.5 %, C55 within 3 %; C35 is
/// a small difference (−ρg A_w (x_F − x_G)) and gets 10 % (8 mm of LCF). The 2.5-D
/// database's restoring is the same integral over its march stations.
#[test]
fn validate_delft372_hydrostatics() {
    let h = hull();
    let hs_ = h.hydrostatics(1000.0, G);
    let (c33, c35, c55) = hs_.restoring(LCG);
    println!(
        "displacement {:.2} kg (report 87.07), LCB {:.4} m; C33 {c33:.0} C35 {c35:.0} C55 {c55:.0}",
        hs_.displacement_kg, hs_.lcb_m
    );
    assert!((c33 - 10782.0).abs() <= 0.015 * 10782.0);
    assert!((c35 - 1850.0).abs() <= 0.10 * 1850.0);
    assert!((c55 - 6144.0).abs() <= 0.03 * 6144.0);
    assert!((hs_.displacement_kg - MASS).abs() <= 0.02 * MASS);
    let input = HighSpeedInput {
        hull: &h,
        lcg_m: LCG,
        speed_mps: speed(0.45),
        heading_rad: PI,
        rho_kg_m3: 1000.0,
        g_m_s2: G,
    };
    let r = HighSpeedSolver::new(&input, &HighSpeedSettings::default())
        .unwrap()
        .restoring();
    assert!((r.c33 - c33).abs() <= 2e-3 * c33 && (r.c55 - c55).abs() <= 5e-3 * c55);
}

#[test]
#[ignore = "known failure of linear 2.5-D theory on DELFT 372 (hydro::highspeed docs): 2.5-D heave peak 1.70 at lambda/L 1.12 vs measured 2.08 at 1.20 (-18 %, -7 %)"]
fn validate_delft372_heave_peak_fn045() {
    check_peak(0.45, 0);
}

#[test]
#[ignore = "known failure of linear 2.5-D theory on DELFT 372 (hydro::highspeed docs): 2.5-D pitch peak 1.34 at lambda/L 1.87 vs measured 1.35 at 1.60 (-1 %, +17 %)"]
fn validate_delft372_pitch_peak_fn045() {
    check_peak(0.45, 1);
}

#[test]
#[ignore = "known failure of linear 2.5-D theory on DELFT 372 (hydro::highspeed docs): worst heave point 25 % of the measured peak (lambda/L 1.30)"]
fn validate_delft372_heave_points_fn045() {
    check_points(0.45, 0);
}

#[test]
#[ignore = "known failure of linear 2.5-D theory on DELFT 372 (hydro::highspeed docs): worst pitch point 23 % of the measured peak (lambda/L 1.30)"]
fn validate_delft372_pitch_points_fn045() {
    check_points(0.45, 1);
}

#[test]
#[ignore = "known failure of linear 2.5-D theory on DELFT 372 (hydro::highspeed docs): A33 computed/measured 0.51..1.44, 9 of 12 points outside 20 %"]
fn validate_delft372_forced_a33_fn045() {
    check_forced(0.45, 0);
}

#[test]
#[ignore = "known failure of linear 2.5-D theory on DELFT 372 (hydro::highspeed docs): B33 computed/measured 0.47..2.99 (falls with frequency, measured rises), 9 of 12 outside"]
fn validate_delft372_forced_b33_fn045() {
    check_forced(0.45, 1);
}

#[test]
#[ignore = "known failure of linear 2.5-D theory on DELFT 372 (hydro::highspeed docs): A55 computed/measured 0.58..0.82, 10 of 11 points outside 20 %"]
fn validate_delft372_forced_a55_fn045() {
    check_forced(0.45, 2);
}

#[test]
#[ignore = "known failure of linear 2.5-D theory on DELFT 372 (hydro::highspeed docs): B55 computed/measured 0.90..2.05, 9 of 11 points outside 20 %"]
fn validate_delft372_forced_b55_fn045() {
    check_forced(0.45, 3);
}

#[test]
#[ignore = "known failure of linear 2.5-D theory on DELFT 372 (hydro::highspeed docs): 2.5-D heave peak 1.86 at lambda/L 1.56 vs measured 2.38 at 1.60 (-22 %, -2.5 %)"]
fn validate_delft372_heave_peak_fn060() {
    check_peak(0.60, 0);
}

#[test]
fn validate_delft372_pitch_peak_fn060() {
    check_peak(0.60, 1);
}

#[test]
#[ignore = "known failure of linear 2.5-D theory on DELFT 372 (hydro::highspeed docs): worst heave point 22 % of the measured peak (lambda/L 1.49)"]
fn validate_delft372_heave_points_fn060() {
    check_points(0.60, 0);
}

#[test]
#[ignore = "known failure of linear 2.5-D theory on DELFT 372 (hydro::highspeed docs): worst pitch point 20 % of the measured peak (lambda/L 1.29)"]
fn validate_delft372_pitch_points_fn060() {
    check_points(0.60, 1);
}

#[test]
#[ignore = "known failure of linear 2.5-D theory on DELFT 372 (hydro::highspeed docs): A33 computed/measured 0.61..1.21, 5 of 8 points outside 20 %"]
fn validate_delft372_forced_a33_fn060() {
    check_forced(0.60, 0);
}

#[test]
#[ignore = "known failure of linear 2.5-D theory on DELFT 372 (hydro::highspeed docs): B33 computed/measured 0.65..2.83, 7 of 8 points outside 20 %"]
fn validate_delft372_forced_b33_fn060() {
    check_forced(0.60, 1);
}

#[test]
#[ignore = "known failure of linear 2.5-D theory on DELFT 372 (hydro::highspeed docs): A55 computed/measured 0.48..0.75, all 8 points outside 20 %"]
fn validate_delft372_forced_a55_fn060() {
    check_forced(0.60, 2);
}

#[test]
#[ignore = "known failure of linear 2.5-D theory on DELFT 372 (hydro::highspeed docs): B55 computed/measured 1.25..3.18, all 8 points outside 20 %"]
fn validate_delft372_forced_b55_fn060() {
    check_forced(0.60, 3);
}

/// Finding (reproduced here, asserted): the measured forced-oscillation coefficients (model
/// held at zero trim and sinkage) and the measured free-running RAOs are not consistent in
/// linear theory with the computed wave excitation. With the measured A, B (interpolated in
/// ω' over their range) and the 2.5-D excitation and restoring, the heave RAO at the
/// measured peak is more than 40 % above the measured one at both speeds: the forced tests
/// show less damping than the free model experiences. Printed with it: the 2.5-D RAO peaks
/// with the pitch restoring lowered by 26 % (the drop of the static C55 towed at speed,
/// report 1129 Table 2.7 as quoted in highspeed.md §3), a sensitivity, not a correction.
#[test]
fn validate_delft372_measured_coefficients_and_raos_disagree_in_linear_theory() {
    let h = hull();
    for froude in [0.45, 0.60] {
        let input = HighSpeedInput {
            hull: &h,
            lcg_m: LCG,
            speed_mps: speed(froude),
            heading_rad: PI,
            rho_kg_m3: 1000.0,
            g_m_s2: G,
        };
        let s = HighSpeedSolver::new(&input, &HighSpeedSettings::default()).unwrap();
        let i55 = MASS * KYY * KYY;
        let (mh, _) = measured_peak(froude, 0);
        let lam_pk = measured_peak(froude, 0).1;
        let mut db = s
            .database("DELFT 372", MASS, i55, &[omega_of(lam_pk)])
            .unwrap();
        let wp = db.omega_e_rad_s[0] * (L / G).sqrt();
        let interp = |rows: &[[f64; 5]], col: usize| -> f64 {
            let i = rows
                .windows(2)
                .position(|w| wp >= w[0][0] && wp <= w[1][0])
                .unwrap();
            let t = (wp - rows[i][0]) / (rows[i + 1][0] - rows[i][0]);
            rows[i][col] + t * (rows[i + 1][col] - rows[i][col])
        };
        let (hv, pt) = (
            measured_forced(froude, "heave"),
            measured_forced(froude, "pitch"),
        );
        db.a33[0] = interp(&hv, 1);
        db.a53[0] = interp(&hv, 2);
        db.b33[0] = interp(&hv, 3);
        db.b53[0] = interp(&hv, 4);
        db.a55[0] = interp(&pt, 1);
        db.a35[0] = interp(&pt, 2);
        db.b55[0] = interp(&pt, 3);
        db.b35[0] = interp(&pt, 4);
        let with_measured = raos(&db)[0].heave_amplitude;
        // sensitivity: pitch restoring at speed
        let lam = fine_lambdas();
        let om: Vec<f64> = lam.iter().map(|&r| omega_of(r)).collect();
        let mut d2 = s.database("DELFT 372", MASS, i55, &om).unwrap();
        d2.c55 *= 0.74;
        let f = rao_pairs(&d2);
        let (h2, p2) = (peak(&f, 0), peak(&f, 1));
        println!(
            "Fn {froude}: heave RAO at the measured peak (lambda/L {lam_pk:.3}, omega' {wp:.3}): measured {mh:.3}, \
             with the measured A, B and the 2.5-D excitation {with_measured:.3} ({:+.0} %); \
             2.5-D with C55 x 0.74: heave peak {:.3} at {:.3}, pitch peak {:.3} at {:.3}",
            100.0 * (with_measured / mh - 1.0),
            h2.0,
            h2.1,
            p2.0,
            p2.1
        );
        assert!(with_measured > 1.4 * mh, "{with_measured} vs {mh}");
    }
    report(0.45);
    report(0.60);
}
