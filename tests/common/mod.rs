//! What several integration tests share: the regular-wave steady state of a plant and the
//! least-squares harmonic fit it is measured with (timedomain.md §7.5). Each test crate uses
//! a part of it.
#![allow(dead_code)]

use num_complex::Complex64;
use ridecontrol::hydro::HydroDatabase;
use ridecontrol::model::Plant;
use ridecontrol::sim::{SimConfig, Simulation, VecObserver, WaveComponent};
use std::f64::consts::PI;

/// Complex amplitude Y of y ≈ c0 + Re{Y e^{iωt}} by least squares on the samples given.
pub fn harmonic(t: &[f64], y: &[f64], w: f64) -> Complex64 {
    let mut m = nalgebra::Matrix3::<f64>::zeros();
    let mut r = nalgebra::Vector3::<f64>::zeros();
    for (&ti, &yi) in t.iter().zip(y) {
        let v = nalgebra::Vector3::new(1.0, (w * ti).cos(), (w * ti).sin());
        m += v * v.transpose();
        r += v * yi;
    }
    let c = m.lu().solve(&r).expect("regular normal equations");
    Complex64::new(c[1], -c[2])
}

/// Phase difference of `a` and `b` \[deg\], in [0, 180].
pub fn phase_deg(a: Complex64, b: Complex64) -> f64 {
    (a / b).arg().abs().to_degrees()
}

/// Heave and pitch amplitudes of `plant` in the regular wave of database index `i`, run at
/// step `dt_s` for `duration_s` with the wave ramped in over `ramp_s`, fitted on the last 10
/// periods.
pub fn regular_wave_response(
    plant: &Plant,
    db: &HydroDatabase,
    i: usize,
    dt_s: f64,
    duration_s: f64,
    ramp_s: f64,
) -> [Complex64; 2] {
    let we = db.omega_e_rad_s[i];
    let period = 2.0 * PI / we.abs();
    let wave = WaveComponent {
        omega_e_rad_s: we,
        f3_n: db.f3[i],
        f5_nm: db.f5[i],
        phase_rad: 0.0,
    };
    let cfg = SimConfig {
        dt_s,
        duration_s,
        ramp_s,
        ..SimConfig::default()
    };
    let mut sim = Simulation::new(plant.clone(), &[wave], cfg).unwrap();
    let mut obs = VecObserver::default();
    sim.run(&mut obs).unwrap();
    let t_end = obs.samples.last().unwrap().t_s;
    let tail: Vec<_> = obs
        .samples
        .iter()
        .filter(|s| s.t_s >= t_end - 10.0 * period)
        .collect();
    let t: Vec<f64> = tail.iter().map(|s| s.t_s).collect();
    let heave: Vec<f64> = tail.iter().map(|s| s.heave_m).collect();
    let pitch: Vec<f64> = tail.iter().map(|s| s.pitch_rad).collect();
    [harmonic(&t, &heave, we), harmonic(&t, &pitch, we)]
}

/// Steady-state heave and pitch of `plant` in the regular wave of database index `i`: ramp
/// over 5 periods, run 45 periods at 200 steps a period (at most 0.01 s), fit amplitude and
/// phase on the last 10.
pub fn steady_state(plant: &Plant, db: &HydroDatabase, i: usize) -> [Complex64; 2] {
    let period = 2.0 * PI / db.omega_e_rad_s[i].abs();
    regular_wave_response(
        plant,
        db,
        i,
        (period / 200.0).min(0.01),
        45.0 * period,
        5.0 * period,
    )
}
