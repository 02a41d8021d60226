//! Heave and pitch response amplitude operators of the naked hull from the 2×2 impedance.
//!
//! `Σ_k [−ω_e²(M_jk + A_jk) + iω_e B_jk + C_jk] η_k = F_j`, j, k ∈ {3, 5}, with
//! `M = diag(m, I55)` about the origin at the LCG (so `M35 = M53 = 0`), coefficients and
//! excitation per unit wave amplitude from the [`HydroDatabase`] (`e^{+iω_e t}`, pitch
//! bow-down positive). RAOs: heave `|η3|/ζa`, pitch `|η5|/(kζa)` (Zhu & Ma 2020).

use super::HydroDatabase;
use num_complex::Complex64;

/// The motion response at one wave frequency.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RaoPoint {
    /// Wave frequency ω \[rad/s\].
    pub omega_rad_s: f64,
    /// Encounter frequency ω_e \[rad/s\].
    pub omega_e_rad_s: f64,
    /// Wavelength over waterline length λ/L.
    pub wavelength_over_length: f64,
    /// Complex heave per unit wave amplitude η3/ζa \[m/m\].
    pub heave: Complex64,
    /// Complex pitch per unit wave amplitude η5/ζa, bow down positive \[rad/m\].
    pub pitch: Complex64,
    /// Heave RAO |η3|/ζa.
    pub heave_amplitude: f64,
    /// Pitch RAO |η5|/(kζa).
    pub pitch_amplitude: f64,
}

/// Solve the 2×2 system at database frequency index `j`: `(η3, η5)` per unit wave amplitude.
pub fn motion(db: &HydroDatabase, j: usize) -> (Complex64, Complex64) {
    let we = db.omega_e_rad_s[j];
    let w2 = we * we;
    let iw = Complex64::new(0.0, we);
    let z33 = Complex64::from(-w2 * (db.mass_kg + db.a33[j]) + db.c33) + iw * db.b33[j];
    let z35 = Complex64::from(-w2 * db.a35[j] + db.c35) + iw * db.b35[j];
    let z53 = Complex64::from(-w2 * db.a53[j] + db.c53) + iw * db.b53[j];
    let z55 = Complex64::from(-w2 * (db.i55_kg_m2 + db.a55[j]) + db.c55) + iw * db.b55[j];
    let det = z33 * z55 - z35 * z53;
    let (f3, f5) = (db.f3[j], db.f5[j]);
    ((z55 * f3 - z35 * f5) / det, (z33 * f5 - z53 * f3) / det)
}

/// RAOs at every frequency of the database, in its order.
pub fn raos(db: &HydroDatabase) -> Vec<RaoPoint> {
    (0..db.len())
        .map(|j| {
            let om = db.omega_rad_s[j];
            let k = om * om / db.g_m_s2;
            let (h, p) = motion(db, j);
            RaoPoint {
                omega_rad_s: om,
                omega_e_rad_s: db.omega_e_rad_s[j],
                wavelength_over_length: 2.0 * std::f64::consts::PI / k / db.length_m,
                heave: h,
                pitch: p,
                heave_amplitude: h.norm(),
                pitch_amplitude: p.norm() / k,
            }
        })
        .collect()
}

/// Deep-water wave frequency ω \[rad/s\] of the wave whose length is `ratio` times the
/// waterline length `length_m`: ω = sqrt(2π g / (ratio · L)) (dispersion relation ω² = g k).
pub fn omega_from_wavelength_ratio(ratio: f64, length_m: f64, g: f64) -> f64 {
    (2.0 * std::f64::consts::PI * g / (ratio * length_m)).sqrt()
}

/// λ/L range of the default RAO grid ([`default_rao_omegas`]).
pub const DEFAULT_RAO_LAMBDA_OVER_L: (f64, f64) = (0.5, 3.0);

/// Points of the default RAO grid ([`default_rao_omegas`]).
pub const DEFAULT_RAO_POINTS: usize = 81;

/// The default RAO grid of a hull of waterline length `length_m`: [`DEFAULT_RAO_POINTS`]
/// wave frequencies uniform in ω from λ/L 0.5 to 3.0 (λ/L increasing). Uniform in ω rather
/// than in λ/L, so that the encounter frequency steps evenly across the heave and pitch
/// peaks (26 points uniform in λ/L stepped ω_e by 1.7 rad/s there on Wigley III).
pub fn default_rao_omegas(length_m: f64, g: f64) -> Vec<f64> {
    let (r_lo, r_hi) = DEFAULT_RAO_LAMBDA_OVER_L;
    let hi = omega_from_wavelength_ratio(r_lo, length_m, g);
    let lo = omega_from_wavelength_ratio(r_hi, length_m, g);
    (0..DEFAULT_RAO_POINTS)
        .map(|i| hi + (lo - hi) * i as f64 / (DEFAULT_RAO_POINTS - 1) as f64)
        .collect()
}

/// Wave frequency ω giving encounter frequency `omega_e` at speed `u`, heading `beta`:
/// the root of `ω − ω²U cos β/g = ω_e` that tends to ω_e as U → 0. `None` when no wave
/// frequency gives that ω_e (following seas beyond the maximum `g/(4U cos β)`).
pub fn omega_from_encounter(omega_e: f64, u: f64, beta: f64, g: f64) -> Option<f64> {
    let a = u * beta.cos() / g;
    if a.abs() < 1e-15 {
        return (omega_e > 0.0).then_some(omega_e);
    }
    let disc = 1.0 - 4.0 * a * omega_e;
    if disc < 0.0 {
        return None;
    }
    let w = 2.0 * omega_e / (1.0 + disc.sqrt());
    (w > 0.0).then_some(w)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn encounter_inversion_round_trips() {
        for &(we, u, beta) in &[
            (2.0, 3.0, std::f64::consts::PI),
            (1.0, 0.0, 1.0),
            (0.5, 2.0, 0.3),
        ] {
            let w = omega_from_encounter(we, u, beta, 9.81).unwrap();
            assert_relative_eq!(
                w - w * w * u * f64::cos(beta) / 9.81,
                we,
                max_relative = 1e-12
            );
        }
        assert!(omega_from_encounter(10.0, 5.0, 0.0, 9.81).is_none());
    }
}
