//! Radiation-kernel quadrature and fits, and the fluid-memory plant's forward-speed maps,
//! on analytic data (timedomain.md §7 items 1 and 3; hydro.md §1.5).

use approx::assert_relative_eq;
use num_complex::Complex64;
use ridecontrol::model::fit::{dense_grid, fit_kernel, retardation_kernel};
use ridecontrol::model::stf::stf_coefficients;
use ridecontrol::model::synthetic::SyntheticHull;
use ridecontrol::model::{
    database_rao, fluid_memory, FitError, FitOptions, FitReport, MeasurePoint, ModelError, Plant,
    OUT_HEAVE, OUT_PITCH,
};
use std::f64::consts::PI;

fn log_grid(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| (lo.ln() + (hi / lo).ln() * i as f64 / (n - 1) as f64).exp())
        .collect()
}

/// K(s) = k s/(s² + 2ζω0 s + ω0²) at s = jω.
fn k_analytic(k: f64, zeta: f64, w0: f64, w: f64) -> Complex64 {
    let s = Complex64::new(0.0, w);
    k * s / (s * s + 2.0 * zeta * w0 * s + w0 * w0)
}

#[test]
fn kernel_quadrature_matches_closed_form_impulse_response() {
    // timedomain.md §7.1: Δω = ω0/100, ω_max = 20 ω0.
    let (k, zeta, w0) = (2.0e5, 0.3, 1.5);
    let omega: Vec<f64> = (1..=2000).map(|i| i as f64 * w0 / 100.0).collect();
    let b: Vec<f64> = omega
        .iter()
        .map(|&w| k_analytic(k, zeta, w0, w).re)
        .collect();
    let sigma = zeta * w0;
    let wd = w0 * (1.0 - zeta * zeta).sqrt();
    let exact = |t: f64| k * (-sigma * t).exp() * ((wd * t).cos() - sigma / wd * (wd * t).sin());
    let k0 = retardation_kernel(&omega, &b, 0.0);
    assert!(
        (k0 - k).abs() <= 0.005 * k,
        "K(0) = (2/π)∫B dω = {k0}, expected {k} within 0.5 %"
    );
    let mut worst = 0.0f64;
    for i in 0..=600 {
        let t = i as f64 * 0.05;
        worst = worst.max((retardation_kernel(&omega, &b, t) - exact(t)).abs());
    }
    assert!(
        worst <= 0.01 * k,
        "max |K_num − K_exact| = {worst:e} > 1 % of K(0)"
    );
}

#[test]
fn single_second_order_kernel_is_recovered_exactly() {
    let (k, zeta, w0, a_inf) = (3.0e4, 0.4, 2.0, 1.2e4);
    let omega = log_grid(0.1, 15.0, 80);
    let a: Vec<f64> = omega
        .iter()
        .map(|&w| a_inf + k_analytic(k, zeta, w0, w).im / w)
        .collect();
    let b: Vec<f64> = omega
        .iter()
        .map(|&w| k_analytic(k, zeta, w0, w).re)
        .collect();
    let (kern, rep) = fit_kernel("test", &omega, &a, &b, true, &FitOptions::default()).unwrap();
    assert_eq!(rep.order, 2);
    assert_relative_eq!(kern.a_inf, a_inf, max_relative = 1e-8);
    let re_p = -zeta * w0;
    for p in &kern.poles {
        assert_relative_eq!(p[0], re_p, max_relative = 1e-7);
    }
    assert!(rep.r2_a > 1.0 - 1e-12 && rep.r2_b > 1.0 - 1e-12);
}

#[test]
fn three_mode_kernel_fit_meets_every_acceptance_condition() {
    // Sum of three well separated modes: needs order ≥ 4; §7.3 conditions.
    let modes = [(1.0e4, 0.5, 0.8), (2.0e4, 0.3, 2.5), (0.8e4, 0.6, 6.0)];
    let a_inf = 5.0e3;
    let omega = log_grid(0.05, 20.0, 150);
    let kk = |w: f64| -> Complex64 {
        modes
            .iter()
            .map(|&(k, z, w0)| k_analytic(k, z, w0, w))
            .sum()
    };
    let a: Vec<f64> = omega.iter().map(|&w| a_inf + kk(w).im / w).collect();
    let b: Vec<f64> = omega.iter().map(|&w| kk(w).re).collect();
    let opts = FitOptions::default();
    let (kern, rep) = fit_kernel("three modes", &omega, &a, &b, true, &opts).unwrap();
    assert!(rep.order >= 3, "order {}", rep.order);
    assert!(rep.r2_a >= 0.99 && rep.r2_b >= 0.99, "{rep:?}");
    assert!(kern.poles.iter().all(|p| p[0] < -1e-3), "{:?}", kern.poles);
    // D = 0 and relative degree 1: ω K̂(jω) tends to a finite non-zero value.
    let hi = kern.k(1e5).norm() * 1e5;
    let hi2 = kern.k(1e6).norm() * 1e6;
    assert_relative_eq!(hi, hi2, max_relative = 1e-3);
    assert!(kern.k(1e6).norm() < 1e-3 * b.iter().fold(0.0f64, |m, v| m.max(*v)));
    // Passive on a dense grid up to 10 ω_max; zero at the origin.
    let max_b = b.iter().fold(0.0f64, |m, v| m.max(*v));
    for w in dense_grid(0.05, 20.0, 5000) {
        assert!(
            kern.k(w).re >= -1e-6 * max_b,
            "Re K({w}) = {}",
            kern.k(w).re
        );
    }
    assert!(
        rep.low_frequency_ratio <= 0.01,
        "{}",
        rep.low_frequency_ratio
    );
    assert_relative_eq!(kern.a_inf, a_inf, max_relative = 0.02);
}

#[test]
fn widely_spread_modes_need_a_higher_order_and_still_pass() {
    // Five modes from 0.4 to 8 rad/s (a hull with very different sections): the order rises
    // above 4 (6 at R² ≥ 0.99, 9 at R² ≥ 0.9999) and every §7.3 condition still holds.
    let modes = [
        (0.6e4, 0.7, 0.4),
        (1.0e4, 0.3, 1.1),
        (2.0e4, 0.5, 2.3),
        (1.2e4, 0.25, 4.0),
        (0.8e4, 0.6, 8.0),
    ];
    let omega = log_grid(0.05, 25.0, 200);
    let kk = |w: f64| -> Complex64 {
        modes
            .iter()
            .map(|&(k, z, w0)| k_analytic(k, z, w0, w))
            .sum()
    };
    let a: Vec<f64> = omega.iter().map(|&w| 3e3 + kk(w).im / w).collect();
    let b: Vec<f64> = omega.iter().map(|&w| kk(w).re).collect();
    let (kern, rep) = fit_kernel("spread", &omega, &a, &b, true, &FitOptions::default()).unwrap();
    assert!(rep.order > 4, "{rep:?}");
    assert!(rep.r2_a >= 0.99 && rep.r2_b >= 0.99, "{rep:?}");
    assert!(rep.min_re_k_over_max_b >= -1e-6, "{rep:?}");
    assert!(kern.poles.iter().all(|p| p[0] < -1e-3));
    // Tighter accuracy is reachable too, at a higher order.
    let tight = FitOptions {
        r2_min: 0.9999,
        ..FitOptions::default()
    };
    let (_, rep2) = fit_kernel("spread", &omega, &a, &b, true, &tight).unwrap();
    assert!(rep2.order > rep.order, "{} vs {}", rep2.order, rep.order);
    assert!(rep2.r2_a >= 0.9999 && rep2.r2_b >= 0.9999);
}

#[test]
fn two_dimensional_like_log_kernel_is_fitted() {
    // K(s) = κ[s ln(1 + ω0/s) − ω0 s/(s + ω0)]: causal, passive, relative degree 1, b ∝ ω and
    // a − a∞ ∝ ln(1/ω) at low frequency, like a 2-D heave section (not rational: the fit has
    // to approximate a branch cut).
    let (kappa, w0, a_inf) = (1.0e4, 3.0, 2.0e3);
    let kk = |w: f64| {
        let s = Complex64::new(0.0, w);
        kappa * (s * (1.0 + w0 / s).ln() - w0 * s / (s + w0))
    };
    let omega = log_grid(0.1, 15.0, 150);
    let a: Vec<f64> = omega.iter().map(|&w| a_inf + kk(w).im / w).collect();
    let b: Vec<f64> = omega.iter().map(|&w| kk(w).re).collect();
    let (kern, rep) = fit_kernel("2-D like", &omega, &a, &b, true, &FitOptions::default()).unwrap();
    assert!(rep.r2_a >= 0.99 && rep.r2_b >= 0.99, "{rep:?}");
    assert!(rep.min_re_k_over_max_b >= -1e-6, "{rep:?}");
    assert!(kern.poles.iter().all(|p| p[0] < -1e-3));
    // Order 3, a∞ 2.5 % low: the branch cut's slow 1/ω² tail leaks into the joint estimate.
    assert_relative_eq!(kern.a_inf, a_inf, max_relative = 0.05);
    // Finding: timedomain.md §7.3 asks |K̂(jω_min/10)| ≤ 1 % of its peak. That holds for
    // rational kernels (see above) but not for data with this 2-D behaviour, whose own
    // |K(j0.01)| is 4.6 % of its peak (the fit gives 3.7 %): the ratio is reported, not used
    // to refuse a fit.
    assert!(rep.low_frequency_ratio > 0.01 && rep.low_frequency_ratio < 0.06);
}

#[test]
fn a_non_passive_kernel_is_refused() {
    let omega = log_grid(0.1, 15.0, 80);
    let a: Vec<f64> = omega
        .iter()
        .map(|&w| 1e4 + k_analytic(3e4, 0.4, 2.0, w).im / w)
        .collect();
    let b: Vec<f64> = omega
        .iter()
        .map(|&w| -k_analytic(3e4, 0.4, 2.0, w).re)
        .collect();
    let opts = FitOptions {
        max_order: 6,
        ..FitOptions::default()
    };
    let err = fit_kernel("negative damping", &omega, &a, &b, true, &opts).unwrap_err();
    assert!(matches!(err, FitError::NotAccurate { .. }), "{err}");
    assert!(err.to_string().contains("negative damping"));
}

/// Structural equality of two JSON values with numbers equal to 1e-14 relative (serde_json's
/// default float parser may be off by one ulp).
fn json_close(a: &serde_json::Value, b: &serde_json::Value) -> bool {
    use serde_json::Value;
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => {
            let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
            (x - y).abs() <= 1e-14 * x.abs().max(y.abs())
        }
        (Value::Array(x), Value::Array(y)) => {
            x.len() == y.len() && x.iter().zip(y).all(|(p, q)| json_close(p, q))
        }
        (Value::Object(x), Value::Object(y)) => {
            x.len() == y.len()
                && x.iter()
                    .all(|(k, v)| y.get(k).is_some_and(|w| json_close(v, w)))
        }
        _ => a == b,
    }
}

fn head_sea_db(hull: &SyntheticHull, u: f64) -> ridecontrol::hydro::HydroDatabase {
    hull.database(u, PI, &log_grid(0.35, 1.45, 30), &log_grid(0.1, 15.0, 120))
}

fn check_report(rep: &FitReport) {
    for k in &rep.kernels {
        assert!(k.r2_a >= 0.99 && k.r2_b >= 0.99, "{k:?}");
        assert!(k.poles.iter().all(|p| p[0] < -1e-3), "{k:?}");
        if !k.name.starts_with("Z35") {
            assert!(k.min_re_k_over_max_b >= -1e-6, "{k:?}");
        }
        assert!(k.low_frequency_ratio <= 0.01, "{k:?}");
    }
    assert!(rep.matrix_passivity_min_eig >= -1e-6);
    assert!(rep.passive);
    assert!(
        rep.max_pole_real_rad_s < 0.0,
        "plant unstable: {}",
        rep.max_pole_real_rad_s
    );
}

#[test]
fn synthetic_hull_fits_pass_and_report_round_trips_through_json() {
    let hull = SyntheticHull::default();
    let db = head_sea_db(&hull, 10.0);
    let (plant, rep) = fluid_memory(&db, &FitOptions::default(), &[]).unwrap();
    check_report(&rep);
    assert_eq!(rep.kernels.len(), 4, "transom kernel fitted at speed");
    assert_eq!(rep.n_states, plant.n_states());
    let json = serde_json::to_value(&rep).unwrap();
    let back: FitReport = serde_json::from_value(json.clone()).unwrap();
    assert!(json_close(&serde_json::to_value(&back).unwrap(), &json));
    assert_eq!(back.kernels.len(), rep.kernels.len());
}

/// The 2×2 impedance implied by a plant: Z = H_η(jω)⁻¹ (H_η the heave/pitch rows).
fn plant_impedance(plant: &Plant, w: f64) -> [[Complex64; 2]; 2] {
    let h = plant.frequency_response(w).unwrap();
    let (a, b, c, d) = (
        h[(OUT_HEAVE, 0)],
        h[(OUT_HEAVE, 1)],
        h[(OUT_PITCH, 0)],
        h[(OUT_PITCH, 1)],
    );
    let det = a * d - b * c;
    [[d / det, -b / det], [-c / det, a / det]]
}

/// Compare the plant's implied A(ω), B(ω) with STF from the exact strip integrals; returns
/// the worst error relative to each coefficient's largest magnitude over the band.
fn worst_stf_error(hull: &SyntheticHull, plant: &Plant, u: f64, band: &[f64]) -> f64 {
    let (m, i55) = hull.mass();
    let (c33, c35, c55) = hull.restoring();
    let mut errs = [0.0f64; 8];
    let mut scale = [0.0f64; 8];
    for &w in band {
        let z = plant_impedance(plant, w);
        let c = stf_coefficients(&hull.strip_integrals(w), u, hull.x_transom_m);
        let mass = [[m, 0.0], [0.0, i55]];
        let rest = [[c33, c35], [c35, c55]];
        let want_a = [[c.a33, c.a35], [c.a53, c.a55]];
        let want_b = [[c.b33, c.b35], [c.b53, c.b55]];
        for i in 0..2 {
            for j in 0..2 {
                let got_a = -(z[i][j].re - rest[i][j]) / (w * w) - mass[i][j];
                let got_b = z[i][j].im / w;
                let ka = 2 * i + j;
                errs[ka] = errs[ka].max((got_a - want_a[i][j]).abs());
                scale[ka] = scale[ka].max(want_a[i][j].abs());
                errs[4 + ka] = errs[4 + ka].max((got_b - want_b[i][j]).abs());
                scale[4 + ka] = scale[4 + ka].max(want_b[i][j].abs());
            }
        }
    }
    errs.iter()
        .zip(&scale)
        .map(|(e, s)| e / s)
        .fold(0.0, f64::max)
}

#[test]
fn speed_maps_reproduce_stf_table_to_round_off_with_exact_kernels() {
    // Every section shares ω_x, so each strip integral is an exact order-2 kernel: the fit is
    // exact and any residual would be an error in the operator-form speed maps.
    let hull = SyntheticHull {
        section_omega_rad_s: Some(2.2),
        ..SyntheticHull::default()
    };
    for u in [0.0, 5.0, 12.0] {
        let db = head_sea_db(&hull, u);
        let (plant, rep) = fluid_memory(&db, &FitOptions::default(), &[]).unwrap();
        assert!(rep.kernels.iter().all(|k| k.order <= 2), "{rep:?}");
        let err = worst_stf_error(&hull, &plant, u, &log_grid(0.3, 8.0, 40));
        assert!(err < 1e-7, "U = {u}: worst relative STF error {err:e}");
    }
}

#[test]
fn fitted_plant_reproduces_database_stf_coefficients_at_speed() {
    let hull = SyntheticHull::default();
    let u = 10.0;
    let db = head_sea_db(&hull, u);
    let (plant, _) = fluid_memory(&db, &FitOptions::default(), &[]).unwrap();
    let band: Vec<f64> = db.omega_e_rad_s.iter().map(|w| w.abs()).collect();
    let err = worst_stf_error(&hull, &plant, u, &band);
    // R² ≥ 0.99 fits: a few per cent of the coefficient's range.
    assert!(err < 0.03, "worst relative STF error {err:e}");
    // Finding: with the default R² ≥ 0.99 the order-2 fit of the 35 coupling (R²(B) = 0.994)
    // leaves a 2.1 % heave RAO error at ω_e = 3.3 rad/s, where the response is inertia
    // dominated. The 2 % RAO target needs R² ≥ 0.999, which this test asks for.
    let opts = FitOptions {
        r2_min: 0.999,
        ..FitOptions::default()
    };
    let (plant, _) = fluid_memory(&db, &opts, &[]).unwrap();
    // And the RAOs (database 2×2 impedance) to within 2 %.
    for i in 0..db.len() {
        let want = database_rao(&db, i).unwrap();
        let got = plant
            .wave_response(db.omega_e_rad_s[i], db.f3[i], db.f5[i])
            .unwrap();
        for (g, w) in [got[OUT_HEAVE], got[OUT_PITCH]].iter().zip(want) {
            assert!(
                (g - w).norm() <= 0.02 * w.norm(),
                "ω_e {}: {g} vs {w}",
                db.omega_e_rad_s[i]
            );
        }
    }
}

#[test]
fn constant_coefficient_matches_database_rao_at_its_frequency() {
    use ridecontrol::model::{constant_coefficient, FrozenFrequency};
    let hull = SyntheticHull::default();
    let db = head_sea_db(&hull, 10.0);
    let i = 12;
    let we = db.omega_e_rad_s[i];
    let plant = constant_coefficient(&db, &FrozenFrequency::Given(we), &[]).unwrap();
    assert_eq!(plant.n_states(), 4);
    let got = plant.wave_response(we, db.f3[i], db.f5[i]).unwrap();
    let want = database_rao(&db, i).unwrap();
    assert!((got[OUT_HEAVE] - want[0]).norm() < 1e-9 * want[0].norm());
    assert!((got[OUT_PITCH] - want[1]).norm() < 1e-9 * want[1].norm());
    // The spectrum-peak choice picks the same frequency.
    let spectrum: Vec<(f64, f64)> = db
        .omega_e_rad_s
        .iter()
        .enumerate()
        .map(|(j, &w)| (w, if j == i { 2.0 } else { 1.0 }))
        .collect();
    let p2 = constant_coefficient(&db, &FrozenFrequency::SpectrumPeak(spectrum), &[]).unwrap();
    assert_eq!(p2, plant);
    // Outside the database: refused.
    let e = constant_coefficient(&db, &FrozenFrequency::Given(50.0), &[]).unwrap_err();
    assert!(matches!(e, ModelError::FrequencyOutOfRange { .. }), "{e}");
}

#[test]
fn export_round_trips_and_discrete_matrices_match_expm() {
    let hull = SyntheticHull::default();
    let db = head_sea_db(&hull, 10.0);
    let pts = [
        MeasurePoint::new("bow", 15.0),
        MeasurePoint::new("stern", -15.0),
    ];
    let (plant, _) = fluid_memory(&db, &FitOptions::default(), &pts).unwrap();
    let ex = plant.export(0.01).unwrap();
    let n = plant.n_states();
    assert_eq!(ex.continuous.a.len(), n);
    assert_eq!(ex.discrete.b[0].len(), 2);
    assert_eq!(ex.output_names.len(), plant.n_outputs());
    assert_eq!(ex.state_names.len(), n);
    let phi = ridecontrol::model::expm::expm(&(&plant.a * 0.01)).unwrap();
    for i in 0..n {
        for j in 0..n {
            assert_relative_eq!(ex.discrete.a[i][j], phi[(i, j)], epsilon = 1e-13);
        }
    }
    let text = serde_json::to_string(&ex).unwrap();
    let back: ridecontrol::model::PlantExport = serde_json::from_str(&text).unwrap();
    assert!(json_close(
        &serde_json::to_value(&back).unwrap(),
        &serde_json::to_value(&ex).unwrap()
    ));
}

#[test]
fn vertical_motion_at_a_point_follows_rigid_body_kinematics() {
    let hull = SyntheticHull::default();
    let db = head_sea_db(&hull, 10.0);
    let x = 15.0;
    let (plant, _) =
        fluid_memory(&db, &FitOptions::default(), &[MeasurePoint::new("bow", x)]).unwrap();
    let w = 1.3;
    let y = plant.wave_response(w, db.f3[5], db.f5[5]).unwrap();
    let iw = Complex64::new(0.0, w);
    let vel = plant.output_index("vel_z_bow_mps").unwrap();
    let acc = plant.output_index("acc_z_bow_mps2").unwrap();
    let s = y[OUT_HEAVE] - x * y[OUT_PITCH];
    assert!((y[vel] - iw * s).norm() < 1e-9 * (iw * s).norm());
    assert!((y[acc] - iw * iw * s).norm() < 1e-9 * (iw * iw * s).norm());
}

/// A strip database of implausible magnitude (a 3e9 m Wigley hull, tests/data/pathological/)
/// on which the kernel fit once ran for more than 5 minutes in an unbounded Schur iteration:
/// every eigenvalue and SVD call of the fit is now bounded, so the plant builder returns an
/// error. The 120 s guard only turns a hang into a failure (it is not a speed target).
#[test]
fn a_database_of_implausible_magnitude_is_refused_instead_of_hanging() {
    let path = format!(
        "{}/tests/data/pathological/wigley3_length_3e9m.hydro.json",
        env!("CARGO_MANIFEST_DIR")
    );
    let db: ridecontrol::hydro::HydroDatabase =
        serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    assert!(db.length_m > 1e9);
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let r = ridecontrol::model::fluid_memory_targeted(
            &db,
            &FitOptions::default(),
            ridecontrol::model::PLANT_R2_TARGET,
            &[],
        );
        let _ = tx.send(r.map(|(_, rep)| rep.n_states));
    });
    let r = rx
        .recv_timeout(std::time::Duration::from_secs(120))
        .expect("the fit did not return within 120 s");
    let e = r.expect_err("a plant from a 3e9 m hull");
    println!("{e}");
    assert!(
        matches!(e, ModelError::Fit(_) | ModelError::NotPassive { .. }),
        "{e}"
    );
}

#[test]
fn bounded_eigenvalues_match_nalgebra_bit_for_bit() {
    // the bounded Schur iteration is the same arithmetic as complex_eigenvalues()
    let m = nalgebra::DMatrix::<f64>::from_fn(9, 9, |i, j| {
        ((i * 7 + j * 3) % 11) as f64 - 5.0 + if i == j { 0.5 } else { 0.0 }
    });
    let plant_like = ridecontrol::model::Plant {
        kind: ridecontrol::model::PlantKind::FluidMemory,
        a: m.clone(),
        b: nalgebra::DMatrix::zeros(9, 2),
        c: nalgebra::DMatrix::zeros(1, 9),
        d: nalgebra::DMatrix::zeros(1, 2),
        state_names: vec![],
        input_names: vec![],
        output_names: vec![],
        points: vec![],
        speed_mps: 0.0,
        mass_matrix: [[1.0, 0.0], [0.0, 1.0]],
        restoring: [[1.0, 0.0], [0.0, 1.0]],
    };
    let want: Vec<Complex64> = m.complex_eigenvalues().iter().copied().collect();
    let got = plant_like.try_poles().unwrap();
    assert_eq!(want.len(), got.len());
    for (w, g) in want.iter().zip(&got) {
        assert_eq!(w.re.to_bits(), g.re.to_bits());
        assert_eq!(w.im.to_bits(), g.im.to_bits());
    }
    // a non-finite matrix is refused, and counts as unstable
    let mut bad = plant_like.clone();
    bad.a[(2, 3)] = f64::NAN;
    assert!(bad.try_poles().is_none());
    assert_eq!(bad.max_pole_real(), f64::INFINITY);
}
