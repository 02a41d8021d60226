//! Uncontrolled time-domain acceptance tests on the analytic hull (timedomain.md §7 items 5, 6,
//! 8; determinism): regular-wave steady state, free decay with energy bookkeeping, irregular
//! RMS against the discrete spectral sum.

mod common;

use common::{phase_deg, regular_wave_response};
use num_complex::Complex64;
use ridecontrol::hydro::HydroDatabase;
use ridecontrol::model::stf::stf_coefficients;
use ridecontrol::model::synthetic::{HullShape, SyntheticHull};
use ridecontrol::model::{
    database_rao, fluid_memory, FitOptions, MeasurePoint, Plant, OUT_HEAVE, OUT_PITCH, OUT_POINTS,
};
use ridecontrol::rng::Rng;
use ridecontrol::sim::{Method, Sample, SimConfig, Simulation, VecObserver, WaveComponent};
use std::f64::consts::PI;

fn log_grid(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| (lo.ln() + (hi / lo).ln() * i as f64 / (n - 1) as f64).exp())
        .collect()
}

fn radiation_grid() -> Vec<f64> {
    log_grid(0.1, 15.0, 120)
}

fn points() -> Vec<MeasurePoint> {
    vec![
        MeasurePoint::new("bow", 18.0),
        MeasurePoint::new("cg", 0.0),
        MeasurePoint::new("stern", -17.0),
    ]
}

fn slowest_decay_rate(plant: &Plant) -> f64 {
    plant
        .a
        .complex_eigenvalues()
        .iter()
        .map(|l| -l.re)
        .fold(f64::INFINITY, f64::min)
}

/// Undamped natural frequency of one mode from ω²(M + A(ω)) = C (bisection on [0.2, 10]).
fn natural_frequency(hull: &SyntheticHull, u: f64, heave: bool) -> f64 {
    let (m, i55) = hull.mass();
    let (c33, _, c55) = hull.restoring();
    let f = |w: f64| {
        let c = stf_coefficients(&hull.strip_integrals(w), u, hull.x_transom_m);
        if heave {
            w * w * (m + c.a33) - c33
        } else {
            w * w * (i55 + c.a55) - c55
        }
    };
    let (mut lo, mut hi) = (0.2, 10.0);
    assert!(f(lo) < 0.0 && f(hi) > 0.0, "no natural frequency bracketed");
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if f(mid) < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

fn regular_wave_check(db: &HydroDatabase, hull: &SyntheticHull, label: &str) {
    // Finding: R² ≥ 0.99 leaves ~2 % RAO errors at the top of the band (see model_fit.rs);
    // the 2 % raw-RAO target needs the fit at R² ≥ 0.999.
    let opts = FitOptions {
        r2_min: 0.999,
        ..FitOptions::default()
    };
    let (plant, _) = fluid_memory(db, &opts, &points()).unwrap();
    let decay = slowest_decay_rate(&plant);
    let wn = [
        natural_frequency(hull, db.speed_mps, true),
        natural_frequency(hull, db.speed_mps, false),
    ];
    let dt = 0.02;
    for i in 0..db.len() {
        let we = db.omega_e_rad_s[i];
        let period = 2.0 * PI / we.abs();
        let ramp = 5.0 * period;
        let duration = (45.0 * period).max(ramp + 30.0 / decay + 10.0 * period);
        let got = regular_wave_response(&plant, db, i, dt, duration, ramp);
        // Against the plant's own frequency response: the integrator only.
        let fr = plant.wave_response(we, db.f3[i], db.f5[i]).unwrap();
        let own = [fr[OUT_HEAVE], fr[OUT_PITCH]];
        // Against the database's 2×2 impedance: fit + integrator.
        let raw = database_rao(db, i).unwrap();
        let near = wn.iter().any(|w| (we.abs() / w - 1.0).abs() <= 0.1);
        let raw_tol = if near { 0.05 } else { 0.02 };
        for k in 0..2 {
            let name = ["heave", "pitch"][k];
            let amp = (got[k].norm() / own[k].norm() - 1.0).abs();
            assert!(
                amp <= 0.005 && phase_deg(got[k], own[k]) <= 1.0,
                "{label} ω_e = {we:.3}: {name} {} vs own FRF {}",
                got[k],
                own[k]
            );
            let amp = (got[k].norm() / raw[k].norm() - 1.0).abs();
            assert!(
                amp <= raw_tol && phase_deg(got[k], raw[k]) <= 3.0,
                "{label} ω_e = {we:.3} (near resonance: {near}): {name} {} vs database RAO {} \
                 (amplitude error {amp:.4})",
                got[k],
                raw[k]
            );
        }
    }
}

#[test]
fn regular_head_seas_steady_state_matches_raos() {
    let hull = SyntheticHull::default();
    let db = hull.database(10.0, PI, &log_grid(0.35, 1.45, 20), &radiation_grid());
    regular_wave_check(&db, &hull, "head seas");
}

#[test]
fn regular_following_seas_steady_state_matches_raos() {
    // ω beyond the fold g/(2U): negative encounter frequencies −0.42 … −2.7 rad/s.
    let hull = SyntheticHull::default();
    let db = hull.database(10.0, 0.0, &log_grid(1.3, 2.2, 20), &radiation_grid());
    assert!(db.omega_e_rad_s.iter().all(|w| *w < -0.3));
    regular_wave_check(&db, &hull, "following seas");
}

/// Upward zero crossings (linearly interpolated) and the successive positive peaks.
fn crossings_and_peaks(s: &[Sample], f: impl Fn(&Sample) -> f64) -> (Vec<f64>, Vec<f64>) {
    let mut ups = vec![];
    let mut peaks = vec![];
    for w in s.windows(3) {
        let (a, b, c) = (f(&w[0]), f(&w[1]), f(&w[2]));
        if a < 0.0 && b >= 0.0 {
            ups.push(w[0].t_s + (w[1].t_s - w[0].t_s) * (-a) / (b - a));
        }
        if b > a && b >= c && b > 0.0 {
            peaks.push(b);
        }
    }
    (ups, peaks)
}

#[test]
fn free_decay_period_damping_and_energy() {
    // Fore-aft symmetric hull at zero speed: heave and pitch decouple.
    let hull = SyntheticHull {
        shape: HullShape::Symmetric,
        x_bow_m: 20.0,
        x_transom_m: -20.0,
        ..SyntheticHull::default()
    };
    let db = hull.database(0.0, PI, &log_grid(0.35, 1.45, 10), &radiation_grid());
    let (plant, rep) = fluid_memory(&db, &FitOptions::default(), &points()).unwrap();
    assert_eq!(rep.kernels[1].order, 0, "symmetric hull: no 35 coupling");
    let (m, i55) = hull.mass();
    for (heave, x0) in [(true, [0.2, 0.0]), (false, [0.0, 0.02])] {
        let mut init = vec![0.0; plant.n_states()];
        init[0] = x0[0];
        init[1] = x0[1];
        let dt = 0.01;
        let cfg = SimConfig {
            dt_s: dt,
            duration_s: 120.0,
            initial_state: init,
            ..SimConfig::default()
        };
        let mut sim = Simulation::new(plant.clone(), &[], cfg).unwrap();
        let mut obs = VecObserver::default();
        sim.run(&mut obs).unwrap();
        let pick = |s: &Sample| if heave { s.heave_m } else { s.pitch_rad };
        // Frequency-domain prediction. The textbook estimate (ω_n from ω²(M + A(ω)) = C,
        // ζ = B/(2ω_n(M + A))) assumes A and B vary slowly near ω_n; on this hull (section
        // kernels with ω_x ≈ ω_n, ζ_x = 0.6) it predicts a damped period 6 % short in heave and 2 % in pitch, while the
        // simulated period is within 0.2 % of the exact root below (finding). The exact FD
        // prediction is the root of the impedance continued into the complex plane,
        // s²(M + c(s)) + C = 0 with c(s) = a∞ + K(s)/s from the analytic strip operators.
        let wn = natural_frequency(&hull, 0.0, heave);
        let (c33, _, c55) = hull.restoring();
        let (mass, cr, k) = if heave { (m, c33, 0) } else { (i55, c55, 2) };
        let z = |s: Complex64| s * s * (mass + hull.strip_operators(s)[k]) + cr;
        let mut s = Complex64::new(-0.1 * wn, wn);
        for _ in 0..100 {
            let d = 1e-7 * s.norm();
            let dz = (z(s + d) - z(s - d)) / (2.0 * d);
            let step = z(s) / dz;
            s -= step;
            if step.norm() < 1e-14 * s.norm() {
                break;
            }
        }
        let td_pred = 2.0 * PI / s.im;
        let delta_pred = 2.0 * PI * (-s.re) / s.im;
        let (ups, peaks) = crossings_and_peaks(&obs.samples, pick);
        assert!(ups.len() >= 7 && peaks.len() >= 6, "too few cycles");
        // Skip the first two cycles (the radiation poles' own transients).
        let td = (ups[6] - ups[2]) / 4.0;
        let label = if heave { "heave" } else { "pitch" };
        assert!(
            (td / td_pred - 1.0).abs() <= 0.02,
            "{label}: damped period {td:.4} s vs FD root {td_pred:.4} s (s = {s})"
        );
        let delta = (peaks[2] / peaks[5]).ln() / 3.0;
        assert!(
            (delta / delta_pred - 1.0).abs() <= 0.10,
            "{label}: log decrement {delta:.4} vs {delta_pred:.4}"
        );
        // Returns to rest.
        let last = pick(obs.samples.last().unwrap());
        assert!(
            last.abs() < 1e-4 * (x0[0] + x0[1]),
            "{label}: not at rest: {last:e}"
        );
        // Energy: E = ½vᵀ(M + A∞)v + ½ηᵀCη never exceeds E(0); the work done on the fluid
        // (−∫v·F_rad dt) is never negative; E(t) − E(0) = ∫v·F_rad dt (trapezoid).
        let mm = plant.mass_matrix;
        let cc = plant.restoring;
        let energy = |s: &Sample| {
            let v = [s.heave_vel_mps, s.pitch_rate_rad_s];
            let e = [s.heave_m, s.pitch_rad];
            let mut t = 0.0;
            for i in 0..2 {
                for j in 0..2 {
                    t += 0.5 * v[i] * mm[i][j] * v[j] + 0.5 * e[i] * cc[i][j] * e[j];
                }
            }
            t
        };
        let power = |s: &Sample| {
            s.heave_vel_mps * s.radiation_force_n + s.pitch_rate_rad_s * s.radiation_moment_nm
        };
        let e0 = energy(&obs.samples[0]);
        let mut work = 0.0;
        for w in obs.samples.windows(2) {
            work += 0.5 * dt * (power(&w[0]) + power(&w[1]));
            let e = energy(&w[1]);
            assert!(
                e <= e0 * (1.0 + 1e-6),
                "{label}: energy grew at t = {}",
                w[1].t_s
            );
            assert!(
                work <= 1e-6 * e0,
                "{label}: radiation returned net energy at t = {}",
                w[1].t_s
            );
            assert!(
                (e - e0 - work).abs() <= 1e-3 * e0,
                "{label}: energy balance off by {:e} at t = {}",
                (e - e0 - work) / e0,
                w[1].t_s
            );
        }
    }
}

/// Irregular head sea: equally spaced encounter frequencies ω_e,i = iΔω, Δω = 2π/128 s⁻¹, so
/// one 128 s record is an exact repeat period and the cross terms vanish.
fn irregular_components(hull: &SyntheticHull, u: f64, seed: u64) -> Vec<WaveComponent> {
    let g = hull.g_m_s2;
    let dwe = 2.0 * PI / 128.0;
    let hs: f64 = 2.0;
    let mut rng = Rng::new(seed);
    (11..=71)
        .map(|i| {
            let we = i as f64 * dwe;
            // Head seas: ω_e = ω + ω²U/g.
            let w = (-1.0 + (1.0 + 4.0 * u * we / g).sqrt()) * g / (2.0 * u);
            let dw = dwe / (1.0 + 2.0 * w * u / g);
            let s = 8.1e-3 * g * g / w.powi(5) * (-3.11 / (hs * hs * w.powi(4))).exp();
            let a = (2.0 * s * dw).sqrt();
            let (f3, f5) = hull.excitation(w, PI);
            WaveComponent {
                omega_e_rad_s: we,
                f3_n: f3 * a,
                f5_nm: f5 * a,
                phase_rad: rng.uniform_in(0.0, 2.0 * PI),
            }
        })
        .collect()
}

/// A signal picked from a sample.
type Pick<'a> = &'a dyn Fn(&Sample) -> f64;

fn irregular_run(plant: &Plant, waves: &[WaveComponent], method: Method) -> Vec<Sample> {
    let cfg = SimConfig {
        dt_s: 0.01,
        duration_s: 384.0,
        ramp_s: 20.0,
        method,
        ..SimConfig::default()
    };
    let mut sim = Simulation::new(plant.clone(), waves, cfg).unwrap();
    let mut obs = VecObserver::default();
    sim.run(&mut obs).unwrap();
    obs.samples
}

#[test]
fn irregular_rms_equals_discrete_spectral_sum_and_runs_are_deterministic() {
    let hull = SyntheticHull::default();
    let u = 10.0;
    let db = hull.database(u, PI, &log_grid(0.35, 1.45, 10), &radiation_grid());
    let (plant, _) = fluid_memory(&db, &FitOptions::default(), &points()).unwrap();
    let waves = irregular_components(&hull, u, 2024);
    let samples = irregular_run(&plant, &waves, Method::Exact);
    let window: Vec<&Sample> = samples
        .iter()
        .filter(|s| s.step >= 25_600 && s.step < 38_400)
        .collect();
    assert_eq!(window.len(), 12_800);
    let bow = OUT_POINTS + 1; // acceleration at the first point ("bow")
    let predicted = |out: usize| -> f64 {
        waves
            .iter()
            .map(|w| {
                let q = w.amplitudes();
                let y = plant.wave_response(w.omega_e_rad_s, q[0], q[1]).unwrap();
                0.5 * y[out].norm_sqr()
            })
            .sum()
    };
    let variance = |f: &dyn Fn(&Sample) -> f64| -> f64 {
        let n = window.len() as f64;
        let mean = window.iter().map(|s| f(s)).sum::<f64>() / n;
        window.iter().map(|s| (f(s) - mean).powi(2)).sum::<f64>() / n
    };
    let cases: [(&str, usize, Pick); 3] = [
        ("heave", OUT_HEAVE, &|s: &Sample| s.heave_m),
        ("pitch", OUT_PITCH, &|s: &Sample| s.pitch_rad),
        ("bow acceleration", bow, &|s: &Sample| s.accel_bow_mps2),
    ];
    for (name, out, f) in cases {
        let (sim, pred) = (variance(f), predicted(out));
        assert!(
            (sim / pred - 1.0).abs() <= 0.01,
            "{name}: variance {sim:e} vs Σ|H|²a²/2 = {pred:e}"
        );
    }
    // Determinism: same inputs, bitwise identical outputs (exact and RK4).
    let again = irregular_run(&plant, &waves, Method::Exact);
    assert_eq!(samples.len(), again.len());
    for (a, b) in samples.iter().zip(&again) {
        for (x, y) in [
            (a.heave_m, b.heave_m),
            (a.pitch_rad, b.pitch_rad),
            (a.accel_bow_mps2, b.accel_bow_mps2),
            (a.wave_force_n, b.wave_force_n),
            (a.radiation_moment_nm, b.radiation_moment_nm),
        ] {
            assert_eq!(x.to_bits(), y.to_bits(), "step {}", a.step);
        }
    }
    let rk = irregular_run(&plant, &waves, Method::Rk4);
    let rk2 = irregular_run(&plant, &waves, Method::Rk4);
    assert!(rk
        .iter()
        .zip(&rk2)
        .all(|(a, b)| a.heave_m.to_bits() == b.heave_m.to_bits()));
    // RK4 at h = 0.01 s agrees with the exact stepper to well below the test tolerances.
    let scale = variance(&|s: &Sample| s.heave_m).sqrt();
    let worst = samples
        .iter()
        .zip(&rk)
        .map(|(a, b)| (a.heave_m - b.heave_m).abs())
        .fold(0.0, f64::max);
    assert!(
        worst < 1e-6 * scale.max(1e-12) * 1e3,
        "exact vs RK4: {worst:e} (σ = {scale:e})"
    );
}
