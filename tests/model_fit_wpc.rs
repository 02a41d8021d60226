//! The fluid-memory plant on the real WPC database (scenarios/hulls/wpc_model.json): fit
//! quality (timedomain.md §7.3), stability of the assembled plant at the paper's speeds, and
//! the regular-wave steady state (timedomain.md §7.5) against the
//! plant's own frequency response and against the strip-theory RAOs it came from.
//!
//! Two section models (the scenario's `hydro.interaction`): the coupled 2-D twin sections
//! (`true`), whose near-trapped-wave gap resonances make the plant unstable at speed, and
//! `"auto"`, which at the paper's speeds solves 2 × demihull because the gap standing wave is
//! not realised within the passage time L/U (src/hydro/interaction.rs).

mod common;

use common::{phase_deg, steady_state};
use ridecontrol::hull::HullFile;
use ridecontrol::hydro::{build_database, FrankSections, HydroDatabase};
use ridecontrol::model::{
    database_rao, diagnose_instability, fluid_memory, fluid_memory_targeted, plant_stability,
    stable_speed_range, FitOptions, FitReport, ModelError, Plant, PlantKind, PLANT_R2_TARGET,
};
use ridecontrol::model::{OUT_HEAVE, OUT_PITCH};
use ridecontrol::scenario::{Scenario, ScenarioFile};

fn wpc_hull() -> HullFile {
    let p = format!(
        "{}/scenarios/hulls/wpc_model.json",
        env!("CARGO_MANIFEST_DIR")
    );
    serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
}

/// The WPC scenario at model scale, as in scenarios/wpc_regular_fn04_naked.json (41
/// stations, 16 panels per side), `speed` a JSON speed object, `interaction` the JSON value
/// of `hydro.interaction`, `hydro_extra` more hydro fields.
fn wpc_scenario(speed: &str, heading_deg: f64, interaction: &str, hydro_extra: &str) -> Scenario {
    let json = format!(
        r#"{{"name":"wpc","vessel":{{"hull_file":"hulls/wpc_model.json"}},
        "speed":{speed},"heading_deg":{heading_deg},
        "water":{{"rho_kg_m3":1025}},
        "hydro":{{"stations":41,"panels_per_side":16,"interaction":{interaction}{hydro_extra}}}}}"#
    );
    let f: ScenarioFile = serde_json::from_str(&json).unwrap();
    Scenario::new(&f, Some(&wpc_hull())).unwrap()
}

/// The coupled-section (hull interaction) database at Froude number `froude`.
fn wpc_database(froude: f64, heading_deg: f64, hydro_extra: &str) -> HydroDatabase {
    let sc = wpc_scenario(
        &format!(r#"{{"froude":{froude}}}"#),
        heading_deg,
        "true",
        hydro_extra,
    );
    build_database(&sc.hydro_input(), &FrankSections::default()).unwrap()
}

fn print_report(rep: &FitReport) {
    for k in &rep.kernels {
        println!(
            "  {:<18} order {:2}  R²(A) {:.5}  R²(B) {:.5}  min Re K/max B {:+.2e}  a∞ {:.4}  \
             enforced {}  slowest pole {:.4} rad/s",
            k.name,
            k.order,
            k.r2_a,
            k.r2_b,
            k.min_re_k_over_max_b,
            k.a_inf,
            k.passivity_enforced,
            k.poles.iter().map(|p| -p[0]).fold(f64::INFINITY, f64::min)
        );
    }
    println!(
        "  states {}, matrix passivity min eig {:+.2e}, max plant pole Re {:+.3e} rad/s",
        rep.n_states, rep.matrix_passivity_min_eig, rep.max_pole_real_rad_s
    );
}

/// Item 4 on the real WPC database at Fn 0.4, head seas (the database of
/// scenarios/wpc_regular_fn04_naked.json).
///
/// Finding (the reason the checked band stops at ω_e = 6 rad/s, λ/L ≥ 1.5; see the report of
/// branch s2-fit): the 2-D twin-hull sections have near-trapped-wave resonances between the
/// demihulls (the damping b0 falls to 0.25 % of its peak at 5.44 rad/s, spikes at 9.18, 12.68
/// (transom section b_A = 1667 against 24-59 at the neighbouring frequencies), 15.5 rad/s, with
/// the added mass changing sign). The passive fits reproduce them at R² ≥ 0.99 (orders ~20,
/// poles with damping ratios down to 1e-4), but R² ≥ 0.99 of the strip integrals still leaves
/// 2.9 % (heave, 6.2 rad/s), 5.5 % (heave, 7.84 rad/s, within 10 % of the 7.4 rad/s pitch
/// resonance) and 3-44 % above 8.7 rad/s on the RAOs; and the forward-speed maps (not
/// passive) bring the lightly damped radiation modes to Re λ = −5.5e-5 rad/s, so above
/// ~9.6 rad/s the 45-period run has not reached a steady state either. Higher R² is not
/// reachable on these data (0.999 fails for the coupling). Not widened: the band is limited.
#[test]
fn wpc_fn04_head_seas_fluid_memory_steady_state_matches_strip_raos_below_twin_hull_resonances() {
    let db = wpc_database(0.4, 180.0, ",\"frequencies\":40");
    let (plant, rep) = fluid_memory(&db, &FitOptions::default(), &[]).unwrap();
    print_report(&rep);
    // timedomain.md §7.3 on the real data
    assert_fit_passes(&rep, 0.99);
    // pitch resonance of the strip RAOs (peak of |η5|/ζ over the database)
    let wn = (0..db.len())
        .map(|i| (db.omega_e_rad_s[i], database_rao(&db, i).unwrap()[1].norm()))
        .max_by(|x, y| x.1.total_cmp(&y.1))
        .unwrap()
        .0;
    assert!((wn - 7.4).abs() < 0.2, "pitch resonance at {wn}");
    assert_eq!(assert_item4(&plant, &db, (0.0, 6.0), wn), 12);
}

/// timedomain.md §7.3 on a fit report: R² of A and B at least `r2`, stable poles, passive
/// diagonal kernels and matrix, stable assembled plant.
fn assert_fit_passes(rep: &FitReport, r2: f64) {
    for k in &rep.kernels {
        assert!(k.r2_a >= r2 && k.r2_b >= r2, "{k:?}");
        assert!(k.poles.iter().all(|p| p[0] < -1e-3), "{k:?}");
        if !k.name.starts_with("Z35") {
            assert!(k.min_re_k_over_max_b >= -1e-6, "{k:?}");
        }
    }
    assert!(rep.passive && rep.matrix_passivity_min_eig >= -1e-6);
    assert!(rep.max_pole_real_rad_s < 0.0, "unstable plant: {rep:?}");
}

/// Net static stiffness K_s = H(0)⁻¹ of the plant's heave and pitch (row-major).
fn static_stiffness(plant: &Plant) -> [f64; 4] {
    let h = plant.frequency_response(0.0).unwrap();
    let g = nalgebra::Matrix2::new(
        h[(OUT_HEAVE, 0)].re,
        h[(OUT_HEAVE, 1)].re,
        h[(OUT_PITCH, 0)].re,
        h[(OUT_PITCH, 1)].re,
    );
    let k = g.try_inverse().unwrap();
    [k[(0, 0)], k[(0, 1)], k[(1, 0)], k[(1, 1)]]
}

/// Item 4 at the database frequencies with |ω_e| in `band`: the steady state against the
/// plant's own frequency response (0.5 %, 1°) and against the strip RAOs (2 %, 5 % within
/// ±10 % of the pitch resonance `wn`, 3°). Returns the number of frequencies checked.
fn assert_item4(plant: &Plant, db: &HydroDatabase, band: (f64, f64), wn: f64) -> usize {
    let idx: Vec<usize> = (0..db.len())
        .filter(|&i| (band.0..=band.1).contains(&db.omega_e_rad_s[i].abs()))
        .collect();
    let mut worst = [0.0f64; 4];
    for &i in &idx {
        let we = db.omega_e_rad_s[i];
        let got = steady_state(plant, db, i);
        let fr = plant.wave_response(we, db.f3[i], db.f5[i]).unwrap();
        let own = [fr[OUT_HEAVE], fr[OUT_PITCH]];
        let raw = database_rao(db, i).unwrap();
        let near = (we.abs() / wn.abs() - 1.0).abs() <= 0.1;
        for k in 0..2 {
            let name = ["heave", "pitch"][k];
            let e_own = (got[k].norm() / own[k].norm() - 1.0).abs();
            let p_own = phase_deg(got[k], own[k]);
            let e_raw = (got[k].norm() / raw[k].norm() - 1.0).abs();
            let p_raw = phase_deg(got[k], raw[k]);
            worst = [
                worst[0].max(e_own),
                worst[1].max(p_own),
                worst[2].max(e_raw),
                worst[3].max(p_raw),
            ];
            println!(
                "ω_e {we:7.3} {name} |strip| {:.4}: vs own FRF {:6.3}% {:5.2}°, vs strip {:6.2}% {:5.2}°",
                raw[k].norm(),
                100.0 * e_own,
                p_own,
                100.0 * e_raw,
                p_raw,
            );
            assert!(
                e_own <= 0.005 && p_own <= 1.0,
                "ω_e {we}: {name} vs own FRF"
            );
            let tol = if near { 0.05 } else { 0.02 };
            assert!(
                e_raw <= tol && p_raw <= 3.0,
                "ω_e {we}: {name} {} vs strip RAO {} ({:.2} %, {p_raw:.2}°)",
                got[k],
                raw[k],
                100.0 * e_raw
            );
        }
    }
    println!(
        "  {} frequencies in [{}, {}] rad/s: worst vs own {:.3} % {:.2}°, vs strip {:.2} % {:.2}°",
        idx.len(),
        band.0,
        band.1,
        100.0 * worst[0],
        worst[1],
        100.0 * worst[2],
        worst[3]
    );
    idx.len()
}

/// Frequency of the peak of the strip pitch RAO over the database.
fn pitch_resonance(db: &HydroDatabase) -> f64 {
    (0..db.len())
        .map(|i| (db.omega_e_rad_s[i], database_rao(db, i).unwrap()[1].norm()))
        .max_by(|x, y| x.1.total_cmp(&y.1))
        .unwrap()
        .0
}

/// The `auto` interaction mode on the WPC: the gap round trips within L/U are 2.80/U[m/s]
/// (d = 0.735 m, ω₁ = 4.64 rad/s), so 2 × demihull at Fn 0.4, Fn 0.5 and 3.7 m/s, the
/// coupled sections at 1 m/s and at rest; `true`/`false` are kept as given.
#[test]
fn wpc_auto_interaction_is_off_at_the_papers_speeds_and_on_at_low_speed() {
    for (speed, on, n) in [
        (r#"{"froude":0.4}"#, false, 1.133),
        (r#"{"froude":0.5}"#, false, 0.906),
        (r#"{"speed_mps":3.7}"#, false, 0.758),
        (r#"{"speed_mps":1.0}"#, true, 2.803),
    ] {
        let sc = wpc_scenario(speed, 180.0, r#""auto""#, "");
        let c = sc.hydro.interaction_criterion.expect("auto on a twin hull");
        assert_eq!(sc.hydro.interaction, on, "{speed}: {c:?}");
        assert_eq!(c.realised, on);
        assert!((c.round_trips - n).abs() < 2e-3, "{speed}: {c:?}");
    }
    let rest = wpc_scenario(r#"{"speed_mps":0.0}"#, 180.0, r#""auto""#, "");
    assert!(rest.hydro.interaction);
    for (v, on) in [("true", true), ("false", false)] {
        let sc = wpc_scenario(r#"{"speed_mps":3.7}"#, 180.0, v, "");
        assert_eq!(sc.hydro.interaction, on);
        assert!(sc.hydro.interaction_criterion.is_none());
    }
    // a misspelt mode is a parse error naming the value
    let bad = r#"{"name":"w","vessel":{"hull_file":"h.json"},"speed":{"froude":0.4},
        "heading_deg":180,"water":{"rho_kg_m3":1025},"hydro":{"interaction":"sometimes"}}"#;
    assert!(serde_json::from_str::<ScenarioFile>(bad).is_err());
}

/// The fluid-memory plant of the WPC on `auto` (2 × demihull) sections at `speed`, head
/// seas: the scenario fit (R² ≥ 0.999 target) passes §7.3 and is stable, the 0.99 floor fit
/// too, the static stiffness stays positive (no Munk-type divergence), and item 4 holds over
/// `band`; the scenario plant has `states` states.
fn auto_head_case(speed: &str, extra: &str, band: (f64, f64), states: usize) {
    let sc = wpc_scenario(speed, 180.0, r#""auto""#, extra);
    assert!(!sc.hydro.interaction);
    let db = build_database(&sc.hydro_input(), &FrankSections::default()).unwrap();
    let (plant, rep) =
        fluid_memory_targeted(&db, &FitOptions::default(), PLANT_R2_TARGET, &[]).expect("fit");
    print_report(&rep);
    assert_fit_passes(&rep, PLANT_R2_TARGET);
    assert_eq!(rep.options.r2_min, PLANT_R2_TARGET);
    assert_eq!(rep.n_states, states);
    // the acceptance floor alone: fewer states, stable too
    let (_, floor) = fluid_memory(&db, &FitOptions::default(), &[]).unwrap();
    assert_fit_passes(&floor, 0.99);
    println!(
        "  floor fit: {} states, max Re λ {:+.3e}",
        floor.n_states, floor.max_pole_real_rad_s
    );
    let k = static_stiffness(&plant);
    println!(
        "  static stiffness {k:?} (C33 {:.1}, C55 {:.1})",
        db.c33, db.c55
    );
    assert!(k[0] > 0.0 && k[3] > 0.0 && k[0] * k[3] - k[1] * k[2] > 0.0);
    let wn = pitch_resonance(&db);
    assert!(assert_item4(&plant, &db, band, wn) >= 20);
}

/// Fn 0.4 head seas (wpc_regular_fn04_*): item 4 over the whole database, ω_e 2.3-20.5
/// rad/s (λ/L 6 to 0.3).
#[test]
fn wpc_fn04_head_seas_fluid_memory_on_demihull_sections_is_stable_and_matches_strip_raos() {
    auto_head_case(
        r#"{"froude":0.4}"#,
        r#","frequencies":40"#,
        (0.0, f64::INFINITY),
        29,
    );
}

/// Fn 0.5 head seas (wpc_regular_fn05_*): item 4 over the whole database, ω_e 2.45-23.9
/// rad/s.
#[test]
fn wpc_fn05_head_seas_fluid_memory_on_demihull_sections_is_stable_and_matches_strip_raos() {
    auto_head_case(
        r#"{"froude":0.5}"#,
        r#","frequencies":40"#,
        (0.0, f64::INFINITY),
        29,
    );
}

/// 3.7 m/s head seas, the database of the irregular scenarios (wpc_sea_state5_*.json, 48
/// wave frequencies up to 14 rad/s): item 4 for ω_e ≤ 30 rad/s (wave ω ≤ 7.7 rad/s, λ/L ≥
/// 0.27). Above it (ω_e 33.6-41.6 rad/s) the heave steady state is 2.1-2.7 % off the strip
/// RAO, on amplitudes below 0.2 % of the wave's (|η3|/ζ ≤ 0.0016): the fit's residual
/// error in the mass-dominated tail, measured and left out of the band, not widened.
#[test]
fn wpc_sea_state5_speed_head_seas_fluid_memory_on_demihull_sections_is_stable_and_matches_strip_raos(
) {
    auto_head_case(
        r#"{"speed_mps":3.7}"#,
        r#","frequencies":48,"omega_max_rad_s":14.0"#,
        (0.0, 30.0),
        30,
    );
}

/// The coupled twin sections at 3.7 m/s (the irregular scenarios with `"interaction":
/// true`): the scenario plant is refused with its unstable eigenvalues and causes, the
/// near-trapped-wave radiation mode near 12.6 rad/s (Re λ ≈ +0.096 1/s) and the static pitch
/// divergence (real λ ≈ +0.030 1/s).
#[test]
fn wpc_coupled_sections_at_speed_give_an_unstable_plant_that_is_refused_with_its_causes() {
    let sc = wpc_scenario(
        r#"{"speed_mps":3.7}"#,
        180.0,
        "true",
        r#","frequencies":48,"omega_max_rad_s":14.0"#,
    );
    let db = build_database(&sc.hydro_input(), &FrankSections::default()).unwrap();
    let (plant, rep) = fluid_memory(&db, &FitOptions::default(), &[]).unwrap();
    assert!(
        rep.max_pole_real_rad_s > 0.09,
        "{}",
        rep.max_pole_real_rad_s
    );
    let modes = diagnose_instability(&plant);
    for m in &modes {
        println!(
            "  λ {:+.4e} {:+.3}i, {:.0} % radiation, {}: {}",
            m.re_rad_s,
            m.im_rad_s,
            100.0 * m.radiation_share,
            m.dominant_state,
            m.cause
        );
    }
    let gap = modes
        .iter()
        .find(|m| (m.im_rad_s - 12.6).abs() < 0.1)
        .expect("gap-resonance mode");
    assert!((gap.re_rad_s - 0.096).abs() < 0.005 && gap.radiation_share > 0.9);
    assert!(gap.cause.contains("lightly damped radiation mode"));
    let stat = modes
        .iter()
        .find(|m| m.im_rad_s == 0.0)
        .expect("static divergence");
    assert!((stat.re_rad_s - 0.030).abs() < 0.003);
    assert!(stat.cause.contains("static divergence"), "{}", stat.cause);
    let k = static_stiffness(&plant);
    assert!(k[0] * k[3] - k[1] * k[2] < 0.0 && k[3] < 0.0, "{k:?}");
    // the error the scenario pipeline (`run`, `model`) gives
    let e = ModelError::Unstable {
        speed_mps: db.speed_mps,
        modes,
    }
    .to_string();
    assert!(e.contains("unstable") && e.contains("+9.6"), "{e}");
}

/// Following seas at 3.7 m/s on `auto` sections (heavier: ignored by default): the plant is
/// stable, but only just (the radiation grid reaches 0.05·min|ω_e| ≈ 1e-3 rad/s, whose
/// low-frequency strip added mass the kernels follow with slow poles: max Re λ ≈ −9e-5 1/s,
/// a time constant of ~3 h, neutral over any run), and item 4 holds for 1 ≤ |ω_e| ≤ 25 rad/s.
/// Below 1 rad/s (encounter periods beyond 6 s model scale, 30 s full scale, where strip
/// theory's high-frequency assumption fails) the pitch is 2.5 % off at ω_e 0.41 rad/s.
#[test]
#[ignore]
fn wpc_following_seas_fluid_memory_on_demihull_sections_is_stable() {
    let sc = wpc_scenario(
        r#"{"speed_mps":3.7}"#,
        0.0,
        r#""auto""#,
        r#","frequencies":48,"omega_max_rad_s":14.0"#,
    );
    let db = build_database(&sc.hydro_input(), &FrankSections::default()).unwrap();
    let (plant, rep) =
        fluid_memory_targeted(&db, &FitOptions::default(), PLANT_R2_TARGET, &[]).unwrap();
    print_report(&rep);
    assert_fit_passes(&rep, PLANT_R2_TARGET);
    let wn = pitch_resonance(&db);
    assert!(assert_item4(&plant, &db, (1.0, 25.0), wn) >= 20);
}

/// The limit of the treatment: route 2 of the task (the ω → 0 limit of the U²A⁰ terms) is
/// not implemented. On 2 × demihull sections the net static pitch stiffness k55 of the
/// scenario plant falls with speed (C55 9208 N m/rad; k55 6473 at Fn 0.4, 4976 at Fn 0.5,
/// 3160 at 3.7 m/s, 1474 at 4.2 m/s) because the Munk-type U²·A⁰(ω → 0) uses the 2-D
/// low-frequency strip added mass (405 kg at 0.13 rad/s against A∞ = 47 kg, growing without
/// bound as ω → 0, where strip theory is not valid); at 5 m/s (Fn 0.81) it is negative and
/// the plant diverges statically (k55 −1653, λ = +0.040 1/s). The diagnosis says so.
#[test]
fn wpc_demihull_plant_diverges_statically_above_about_4_5_m_s() {
    let sc = wpc_scenario(
        r#"{"speed_mps":5.0}"#,
        180.0,
        r#""auto""#,
        r#","frequencies":48,"omega_max_rad_s":14.0"#,
    );
    let db = build_database(&sc.hydro_input(), &FrankSections::default()).unwrap();
    let (plant, rep) =
        fluid_memory_targeted(&db, &FitOptions::default(), PLANT_R2_TARGET, &[]).unwrap();
    assert_eq!(rep.options.r2_min, PLANT_R2_TARGET);
    assert!(rep.max_pole_real_rad_s > 0.0);
    let k = static_stiffness(&plant);
    assert!(k[3] < 0.0, "{k:?}");
    let modes = diagnose_instability(&plant);
    assert!(!modes.is_empty());
    assert!(
        modes
            .iter()
            .all(|m| m.im_rad_s == 0.0 && m.cause.contains("static divergence")),
        "{modes:?}"
    );
}

/// The sea-state-5 database (3.7 m/s, head seas, `auto` sections) of `speed`.
fn wpc_auto_database(speed_mps: f64) -> HydroDatabase {
    let sc = wpc_scenario(
        &format!(r#"{{"speed_mps":{speed_mps}}}"#),
        180.0,
        r#""auto""#,
        r#","frequencies":48,"omega_max_rad_s":14.0"#,
    );
    build_database(&sc.hydro_input(), &FrankSections::default()).unwrap()
}

fn print_at_speed(rep: &FitReport) {
    print_report(rep);
    let at = rep.at_speed.as_ref().expect("at-speed report");
    println!(
        "  order {}, G55 {:.1} (data at ω_min {:.1}), C + G {:?} (det {:.4e}), kernel \
         passivity {:+.2e} (data {:+.2e}, whole data operator {:+.2e}), B∞ sym {:+.2e}, \
         transfer error {:.2e} at {:.2} rad/s",
        at.order,
        at.added_restoring[1][1],
        at.added_restoring_lowest_data[1][1],
        at.static_stiffness,
        at.static_stiffness_det,
        at.kernel_passivity_min_eig,
        at.data_kernel_passivity_min_eig,
        at.data_radiation_passivity_min_eig,
        at.b_infinite_symmetric_min_eig,
        at.max_relative_transfer_error,
        at.max_relative_transfer_error_at_rad_s
    );
}

/// The WPC strip data at 3.7 m/s in the form a speed-dependent provider writes (STF Table 1 at
/// speed on the zero-speed radiation grid, `HydroDatabase::to_at_speed`, with the exact STF
/// limits A∞, B∞ from the section solver's rigid-free-surface added mass) fitted directly,
/// without the speed maps: the plant is stable, and item 4 holds against the strip RAOs for
/// ω_e ≤ 25 rad/s. The band is narrower than the strip-theory plant's (30 rad/s): at ω_e =
/// 26.45 rad/s the heave steady state is 2.17 % off the strip RAO on an amplitude of 0.27 % of
/// the wave's (|η3|/ζ = 0.0027), in the mass-dominated tail, where the fit's first-order
/// transfer error (1 % accepted at R² = 0.999) is spent; measured and left out, not widened.
///
/// Findings (asserted): the data's own kernel is not passive (the STF transom terms, see
/// src/model/fit_speed/mod.rs, Limits), so the fit is held to the data's bound (no less
/// passive than the data, strict where they are) rather than strict passivity, with which the
/// fit reached only the 0.99 floor here and no fit at all at 3.0 and 6.0 m/s; the whole
/// radiation operator of the data, ½(Y + Yᴴ), is indefinite at low frequency (the circulatory
/// U² a_A/ω² of A35 only), which is why only the kernel is held to a bound.
#[test]
fn wpc_sea_state5_strip_data_fitted_directly_at_speed_match_the_strip_raos() {
    let db = wpc_auto_database(3.7);
    let at = db.to_at_speed();
    assert!(at.radiation.is_empty() && at.radiation_at_speed.len() == db.radiation.len());
    assert!(at.a_infinite_at_speed.is_some() && at.b_infinite_at_speed.is_some());
    let (plant, rep) =
        fluid_memory_targeted(&at, &FitOptions::default(), PLANT_R2_TARGET, &[]).unwrap();
    print_at_speed(&rep);
    assert_eq!(plant.kind, PlantKind::FluidMemoryAtSpeed);
    let a = rep.at_speed.as_ref().unwrap();
    assert!(a.data_kernel_passivity_min_eig < 0.0 && a.data_radiation_passivity_min_eig < 0.0);
    assert!(a.kernel_passivity_bound.contains("not passive"));
    assert!(a.kernel_passivity_min_eig >= a.data_kernel_passivity_min_eig - 1e-6);
    assert!(rep.max_pole_real_rad_s < 0.0);
    assert!(a.static_stiffness_positive_definite && a.static_stiffness_det > 0.0);
    let wn = pitch_resonance(&db);
    assert!(assert_item4(&plant, &db, (0.0, 25.0), wn) >= 20);
}

/// Net static pitch stiffness k55 (H(0)⁻¹) of the strip-theory plant (exact speed maps) and of
/// the direct at-speed fit of the same strip data, and their stability.
fn both_plants(speed_mps: f64) -> ([f64; 2], [bool; 2], HydroDatabase, FitReport) {
    let db = wpc_auto_database(speed_mps);
    let at = db.to_at_speed();
    let (p_map, _) =
        fluid_memory_targeted(&db, &FitOptions::default(), PLANT_R2_TARGET, &[]).unwrap();
    let (p_at, rep_at) =
        fluid_memory_targeted(&at, &FitOptions::default(), PLANT_R2_TARGET, &[]).unwrap();
    let (s_map, s_at) = (
        plant_stability(speed_mps, &p_map),
        plant_stability(speed_mps, &p_at),
    );
    for (name, s) in [("STF maps", &s_map), ("at speed", &s_at)] {
        println!(
            "U {speed_mps}: {name}: stable {:?}, max Re λ {:+.3e}, k55 {:.1}",
            s.stable,
            s.max_pole_real_rad_s,
            s.static_stiffness.unwrap()[1][1]
        );
        for m in &s.unstable_modes {
            assert!(
                m.im_rad_s == 0.0 && m.cause.contains("static divergence"),
                "{m:?}"
            );
        }
    }
    (
        [
            s_map.static_stiffness.unwrap()[1][1],
            s_at.static_stiffness.unwrap()[1][1],
        ],
        [s_map.stable == Some(true), s_at.stable == Some(true)],
        at,
        rep_at,
    )
}

/// The static divergence of the WPC plant above about 4.5 m/s (see
/// `wpc_demihull_plant_diverges_statically_above_about_4_5_m_s`) is a property of the strip
/// data, not of the speed maps: the direct at-speed fit of the same data, which has no map,
/// is stable at 4.0 m/s and diverges statically at 5.0 m/s too, with the net static pitch
/// stiffness within 5 % of C55 of the strip-theory plant's (4.0 m/s: 2161 N m/rad, 5.0 m/s:
/// −1653; the bisected boundaries are in `wpc_stable_speed_range_for_both_plants`). What sets
/// it is the low-frequency end of the data: there the 2-D
/// added mass still grows like ln(1/ω), and any fit accurate near the lowest grid frequency
/// extrapolates that growth below it (G55 ≈ 1.5 × the data's −ω_min²A55(ω_min)); with the
/// data's own value at ω_min = 0.148 rad/s the pitch stiffness at 5.0 m/s would still be
/// positive (C55 − ω_min²A55 = 2125 N m/rad).
#[test]
fn wpc_static_divergence_above_4_5_m_s_is_a_property_of_the_strip_data_not_of_the_maps() {
    let c55 = wpc_auto_database(3.7).c55;
    for (u, stable) in [(4.0, true), (5.0, false)] {
        let (k55, st, at, rep) = both_plants(u);
        print_at_speed(&rep);
        assert_eq!(st, [stable, stable], "U = {u}: {k55:?}");
        assert!((k55[0] - k55[1]).abs() <= 0.05 * c55, "U = {u}: {k55:?}");
        let a = rep.at_speed.as_ref().unwrap();
        let r0 = &at.radiation_at_speed[0];
        let k_data = at.c55 - r0.omega_e_rad_s.powi(2) * r0.a55;
        println!(
            "  C55 − ω_min²A55(ω_min) = {k_data:.1} at ω_min {:.3}",
            r0.omega_e_rad_s
        );
        assert!(k_data > 0.0);
        assert!(a.added_restoring[1][1] < 1.3 * a.added_restoring_lowest_data[1][1]);
    }
}

/// The stable speed range of the WPC plant (head seas, `auto` sections) for the strip-theory
/// plant and for the direct at-speed fit of the same data, from 1.5 to 6.5 m/s with the
/// boundaries bisected to 0.05 m/s (heavier, about 3 minutes: ignored by default). Measured:
/// both stable from 1.5 m/s to a static divergence, the strip-theory plant between 4.5625 and
/// 4.594 m/s, the direct fit between 4.469 and 4.5 m/s (its net static pitch stiffness at 4.0
/// m/s 2054 against 2161 N m/rad). Below 1.4 m/s `auto` keeps the coupled 2-D twin sections
/// (≥ 2 gap round trips within L/U), whose near-trapped-wave resonances make the
/// strip-theory plant unstable at 1.0 m/s (Re λ = +2.4e-3 1/s, 85 states) and leave no fit at
/// 1.25 m/s: that is the twin-hull problem of
/// `wpc_coupled_sections_at_speed_give_an_unstable_plant_that_is_refused_with_its_causes`,
/// not a speed limit, so the sweep starts above it.
#[test]
#[ignore]
fn wpc_stable_speed_range_for_both_plants() {
    let speeds: Vec<f64> = (3..=13).map(|i| 0.5 * i as f64).collect();
    let mut edges = Vec::new();
    for direct in [false, true] {
        let report = stable_speed_range(&speeds, 0.05, |u| {
            let db = wpc_auto_database(u);
            let db = if direct { db.to_at_speed() } else { db };
            fluid_memory_targeted(&db, &FitOptions::default(), PLANT_R2_TARGET, &[]).map(|(p, _)| p)
        });
        println!("direct at-speed fit: {direct}");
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
            "  stable ranges {:?}, boundaries {:?}",
            report.stable_ranges_mps, report.boundaries
        );
        assert!(report.points.iter().all(|p| p.error.is_none()));
        assert_eq!(report.stable_ranges_mps.len(), 1);
        assert_eq!(report.stable_ranges_mps[0][0], 1.5);
        assert_eq!(report.boundaries.len(), 1);
        let b = &report.boundaries[0];
        assert!(
            b.static_divergence && b.stable_mps >= 4.4 && b.unstable_mps <= 4.65,
            "{b:?}"
        );
        edges.push(0.5 * (b.stable_mps + b.unstable_mps));
    }
    assert!((edges[0] - edges[1]).abs() <= 0.15, "{edges:?}");
}
