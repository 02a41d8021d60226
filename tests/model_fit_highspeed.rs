//! Plants from the 2.5-D database (src/hydro/highspeed, `hydro.method` "2.5d" or "auto"): the
//! database carries at-speed radiation data (`radiation_at_speed`) on a grid that contains
//! the encounter frequencies, so `model::fluid_memory` fits it directly at the run's speed
//! (src/model/fit_speed). Acceptance (timedomain.md §7.3, §7.5, as for the strip-theory plant
//! in tests/model_fit_wpc.rs): on the WPC main scenario (scenarios/wpc_sea_state5_rcs.json)
//! and on DELFT 372 at Fn 0.45 (tests/data/scenarios/delft372_fn045.json), both plants are
//! stable and reproduce the database RAOs within 2 % over the encounter band:
//!
//! - the **constant-coefficient** plant frozen at each encounter frequency of the database,
//!   its frequency response at that frequency: it is, but frozen at the lowest encounter
//!   frequencies it is unstable (with strip-theory coefficients too, over a wider band):
//!   see `check_constant_coefficient` for the numbers and the cause;
//! - the **fluid-memory** plant, its frequency response at every encounter frequency and
//!   its regular-wave time-domain steady state (against its own frequency response 0.5 %,
//!   1°; against the database RAO 2 %, 3°) at the encounter frequencies up to 25 rad/s
//!   (the fixed-step simulation at period/200 gets expensive above; the frequency response
//!   covers the rest).

mod common;

use common::{phase_deg, steady_state};
use ridecontrol::hydro::HydroDatabase;
use ridecontrol::model::{
    constant_coefficient, database_rao, fluid_memory_targeted, stable_speed_range, FitOptions,
    FrozenFrequency, Plant, PlantKind, OUT_HEAVE, OUT_PITCH, PLANT_R2_TARGET,
};
use ridecontrol::scenario::load::LoadedScenario;

fn path(rel: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)
}

/// The scenario's database by "auto" (2.5-D) and by strip theory.
fn database(rel: &str) -> (HydroDatabase, HydroDatabase) {
    let loaded = LoadedScenario::from_path(&path(rel)).unwrap();
    let db = loaded.build_database().unwrap();
    assert_eq!(
        db.method.as_deref(),
        Some("2.5d"),
        "{rel}: {:?}",
        db.method_reason
    );
    let strip = loaded
        .with_method(ridecontrol::scenario::MethodSpec::Strip)
        .unwrap()
        .build_database()
        .unwrap();
    assert_eq!(strip.method.as_deref(), Some("strip"));
    (db, strip)
}

fn stable(plant: &Plant) -> f64 {
    plant
        .poles()
        .iter()
        .map(|l| l.re)
        .fold(f64::NEG_INFINITY, f64::max)
}

/// The constant-coefficient plant frozen at every encounter frequency of `db`: the
/// encounter frequencies where it is unstable, and the worst relative deviation
/// |H − RAO|/|RAO| of heave and pitch at the frequencies where it is stable.
fn constant_coefficient_scan(label: &str, db: &HydroDatabase) -> (Vec<(f64, f64)>, f64) {
    let mut worst = 0.0f64;
    let mut unstable = Vec::new();
    for i in 0..db.len() {
        let we = db.omega_e_rad_s[i];
        let plant = match constant_coefficient(db, &FrozenFrequency::Given(we), &[]) {
            Ok(p) => p,
            Err(e) => {
                println!("  {label}: frozen at ω_e {we:.3}: refused: {e}");
                unstable.push((we, f64::NAN));
                continue;
            }
        };
        let re = stable(&plant);
        if re >= 0.0 {
            if unstable.is_empty() {
                let a = [db.a33[i], db.a35[i], db.a53[i], db.a55[i]];
                let b = [db.b33[i], db.b35[i], db.b53[i], db.b55[i]];
                println!(
                    "  {label}: frozen at ω_e {we:.3}: A {a:?}, B {b:?}, M {:.2}, I55 {:.2}; {:?}",
                    db.mass_kg,
                    db.i55_kg_m2,
                    ridecontrol::model::diagnose_instability(&plant)
                );
            }
            unstable.push((we, re));
            continue;
        }
        let got = plant.wave_response(we, db.f3[i], db.f5[i]).unwrap();
        let want = database_rao(db, i).unwrap();
        for (g, w) in [got[OUT_HEAVE], got[OUT_PITCH]].iter().zip(want) {
            worst = worst.max((g - w).norm() / w.norm());
        }
    }
    println!(
        "{label}: constant-coefficient plants: {} of {} frozen frequencies unstable {:?}; \
         worst RAO deviation where stable {:.3} %",
        unstable.len(),
        db.len(),
        unstable,
        100.0 * worst
    );
    (unstable, worst)
}

/// The constant-coefficient acceptance, and where it fails. Frozen at an encounter
/// frequency, the plant's frequency response there is the database RAO (to round-off), but
/// frozen at the **lowest** encounter frequencies it is unstable, with strip-theory
/// coefficients as with 2.5-D ones: there the at-speed added-mass couplings carry the
/// ω_e⁻² speed terms (STF's U B/ω_e², U² A/ω_e²; the 2.5-D march has the same), strongly
/// antisymmetric (WPC 3.7 m/s, 2.5-D, ω_e = 2.62 rad/s: A35 = −200 kg m, A53 = +55 kg m
/// against M + A33 = 128 kg, I55 + A55 = 121 kg m²), and a frozen model applies them at
/// the rigid-body mode's own frequency (≈ 8.6 rad/s), where they act as a circulatory
/// coupling: `diagnose_instability` names a heave/pitch mode destabilised by the
/// forward-speed terms. Measured: WPC 2.5-D unstable frozen at 2.62-3.89 rad/s (3 of 48
/// frequencies; strip theory 2.62-5.38, 5 of 48), DELFT 372 Fn 0.45 2.5-D at 2.70-4.07 rad/s
/// (7 of 60; strip theory 15 of 60, 6 of them refused: M + A not positive definite). This
/// test pins that finding (the unstable frozen frequencies are the lowest ones, fewer than
/// strip theory's, below `unstable_below`) rather than narrowing the band: the fluid-memory
/// plant, which is the plant for a broad-band run, passes everywhere.
fn check_constant_coefficient(
    label: &str,
    db: &HydroDatabase,
    strip: &HydroDatabase,
    unstable_below: f64,
) {
    let (unstable, worst) = constant_coefficient_scan(label, db);
    let (unstable_strip, _) = constant_coefficient_scan(&format!("{label} (strip theory)"), strip);
    assert!(worst <= 0.02, "{label}: {worst}");
    let mut order: Vec<usize> = (0..db.len()).collect();
    order.sort_by(|&a, &b| db.omega_e_rad_s[a].total_cmp(&db.omega_e_rad_s[b]));
    for (k, &(we, _)) in unstable.iter().enumerate() {
        assert_eq!(
            we.to_bits(),
            db.omega_e_rad_s[order[k]].to_bits(),
            "{label}: unstable frozen plants are not the lowest frequencies: {unstable:?}"
        );
        assert!(we < unstable_below, "{label}: unstable frozen at {we}");
    }
    assert!(unstable.len() < unstable_strip.len(), "{label}");
}

/// The fluid-memory plant: stable, frequency response within 2 % of the database RAOs at
/// every encounter frequency, steady state (item 4) below `td_max` rad/s.
fn check_fluid_memory(label: &str, db: &HydroDatabase, td_max: f64) -> Plant {
    let (plant, rep) =
        fluid_memory_targeted(db, &FitOptions::default(), PLANT_R2_TARGET, &[]).unwrap();
    assert_eq!(plant.kind, PlantKind::FluidMemoryAtSpeed);
    let at = rep.at_speed.as_ref().unwrap();
    println!(
        "{label}: fluid memory, {} states, order {}, max Re λ {:+.3e}; G {:?}, data at ω_min {:?}; \
         C + G det {:.4e}; transfer error {:.3e} at {:.3} rad/s; kernel passivity {:+.3e} ({})",
        rep.n_states,
        at.order,
        rep.max_pole_real_rad_s,
        at.added_restoring,
        at.added_restoring_lowest_data,
        at.static_stiffness_det,
        at.max_relative_transfer_error,
        at.max_relative_transfer_error_at_rad_s,
        at.kernel_passivity_min_eig,
        at.kernel_passivity_bound
    );
    for k in &rep.kernels {
        println!(
            "  {:<6} R²(A) {:.6} R²(B) {:.6}",
            &k.name[..3],
            k.r2_a,
            k.r2_b
        );
    }
    assert!(stable(&plant) < 0.0, "{label}: unstable fluid-memory plant");
    assert!(at.static_stiffness_positive_definite);
    let mut worst_fr = 0.0f64;
    let mut worst_td = [0.0f64; 4];
    let mut checked = 0;
    for i in 0..db.len() {
        let we = db.omega_e_rad_s[i];
        let fr = plant.wave_response(we, db.f3[i], db.f5[i]).unwrap();
        let own = [fr[OUT_HEAVE], fr[OUT_PITCH]];
        let raw = database_rao(db, i).unwrap();
        for k in 0..2 {
            let e = (own[k] - raw[k]).norm() / raw[k].norm();
            worst_fr = worst_fr.max(e);
            println!(
                "  ω_e {we:7.3} {} |RAO| {:.4}: FRF {:6.3} %",
                ["heave", "pitch"][k],
                raw[k].norm(),
                100.0 * e
            );
        }
        if we.abs() <= td_max {
            checked += 1;
            let got = steady_state(&plant, db, i);
            for k in 0..2 {
                let e_own = (got[k].norm() / own[k].norm() - 1.0).abs();
                let p_own = phase_deg(got[k], own[k]);
                let e_raw = (got[k].norm() / raw[k].norm() - 1.0).abs();
                let p_raw = phase_deg(got[k], raw[k]);
                worst_td = [
                    worst_td[0].max(e_own),
                    worst_td[1].max(p_own),
                    worst_td[2].max(e_raw),
                    worst_td[3].max(p_raw),
                ];
                assert!(
                    e_own <= 0.005 && p_own <= 1.0,
                    "{label} ω_e {we}: vs own FRF"
                );
                assert!(
                    e_raw <= 0.02 && p_raw <= 3.0,
                    "{label} ω_e {we:.3}: {} steady state {} vs database RAO {} ({:.2} %, {p_raw:.2}°)",
                    ["heave", "pitch"][k],
                    got[k],
                    raw[k],
                    100.0 * e_raw
                );
            }
        }
    }
    println!(
        "{label}: FRF worst {:.3} % over {} frequencies; steady state at {checked} frequencies \
         <= {td_max} rad/s: vs own {:.3} % {:.2}°, vs database {:.3} % {:.2}°",
        100.0 * worst_fr,
        db.len(),
        100.0 * worst_td[0],
        worst_td[1],
        100.0 * worst_td[2],
        worst_td[3]
    );
    assert!(worst_fr <= 0.02, "{label}: FRF {:.3} %", 100.0 * worst_fr);
    assert!(checked >= 10, "{label}: {checked} steady-state frequencies");
    plant
}

/// The at-speed grid: increasing, from well below to well above the encounter band, every
/// encounter frequency on it (the same values as the per-frequency tables).
fn check_grid(db: &HydroDatabase) {
    let g = &db.radiation_at_speed;
    assert!(db.radiation.is_empty() && g.len() >= 8);
    assert!(g
        .windows(2)
        .all(|w| w[1].omega_e_rad_s > w[0].omega_e_rad_s));
    let lo = db
        .omega_e_rad_s
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min);
    let hi = db.omega_e_rad_s.iter().copied().fold(0.0, f64::max);
    assert!(g[0].omega_e_rad_s <= 0.11 * lo && g[g.len() - 1].omega_e_rad_s >= 3.9 * hi);
    for i in 0..db.len() {
        let r = g
            .iter()
            .find(|r| r.omega_e_rad_s == db.omega_e_rad_s[i])
            .expect("encounter frequency on the grid");
        assert_eq!(r.a33.to_bits(), db.a33[i].to_bits());
        assert_eq!(r.b55.to_bits(), db.b55[i].to_bits());
    }
    db.check_consistency().unwrap();
}

#[test]
fn wpc_main_scenario_2_5d_fluid_memory_plant_matches_the_database_raos_frozen_plants_fail_at_low_omega_e(
) {
    let (db, strip) = database("scenarios/wpc_sea_state5_rcs.json");
    check_grid(&db);
    check_fluid_memory("WPC 3.7 m/s", &db, 25.0);
    check_constant_coefficient("WPC 3.7 m/s", &db, &strip, 4.0);
}

#[test]
fn delft372_fn045_2_5d_fluid_memory_plant_matches_the_database_raos_frozen_plants_fail_at_low_omega_e(
) {
    let (db, strip) = database("tests/data/scenarios/delft372_fn045.json");
    check_grid(&db);
    check_fluid_memory("DELFT 372 Fn 0.45", &db, 25.0);
    check_constant_coefficient("DELFT 372 Fn 0.45", &db, &strip, 4.1);
}

/// The stable speed range of the WPC plant (fluid memory on 2.5-D coefficients, the main
/// scenario's resolution, forced "2.5d"), 2 to 8 m/s, boundaries bisected to 0.05 m/s:
/// `cargo test --release --test model_fit_highspeed -- --ignored --nocapture
/// wpc_stable_speed_range_on_2_5d` (about 25 s). Measured: stable at every speed from 2.0 to
/// 7.5 m/s (max Re λ −0.3 to −1.8 1/s, net static pitch stiffness k55 falling from 8660 to
/// 7286 N m/rad, 10-46 states); at 8.0 m/s no fit reaches R² 0.99 (K35: R²(B) 0.947), which
/// is a fit failure, not an instability. The strip-theory plant of the same hull diverges
/// statically above about 4.5 m/s (tests/model_fit_wpc.rs): the 2.5-D data settle at low
/// frequency (−ω_e²A → G), where the 2-D strip added mass keeps growing like ln(1/ω).
#[test]
#[ignore]
fn wpc_stable_speed_range_on_2_5d_coefficients() {
    let loaded = LoadedScenario::from_path(&path("scenarios/wpc_sea_state5_rcs.json")).unwrap();
    let speeds: Vec<f64> = (4..=16).map(|i| 0.5 * i as f64).collect();
    let report = stable_speed_range(&speeds, 0.05, |u| {
        let text = loaded
            .text
            .replace(r#""speed_mps": 3.7"#, &format!(r#""speed_mps": {u}"#));
        assert_ne!(text, loaded.text, "speed field not found");
        let l = LoadedScenario::from_text(&text, "wpc at speed", &loaded.base_dir)
            .unwrap()
            .with_method(ridecontrol::scenario::MethodSpec::HighSpeed)
            .unwrap();
        let db = l.build_database().map_err(|e| e.to_string())?;
        fluid_memory_targeted(&db, &FitOptions::default(), PLANT_R2_TARGET, &[])
            .map(|(p, _)| p)
            .map_err(|e| e.to_string())
    });
    for p in &report.points {
        println!(
            "  U {:6.3}: stable {:?}, max Re λ {:+.3e}, k55 {:>9.1}, states {}{}",
            p.speed_mps,
            p.stable,
            p.max_pole_real_rad_s,
            p.static_stiffness.map_or(f64::NAN, |k| k[1][1]),
            p.n_states,
            p.error
                .as_deref()
                .map(|e| format!(" error: {e}"))
                .unwrap_or_default()
        );
    }
    println!(
        "stable ranges {:?}, boundaries {:?}",
        report.stable_ranges_mps, report.boundaries
    );
}
