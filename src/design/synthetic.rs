//! # A synthetic model-scale wave-piercing catamaran database
//!
//! A plausible [`HydroDatabase`] for tests and examples while the strip solver is not wired
//! in: the model-scale WPC of Zhu & Ma (2020) in its main particulars (waterline length
//! 3.9 m, 66.7 kg, draught 0.12 m, fresh water) with a made-up demihull form and made-up
//! sectional coefficients. **It is not a strip-theory result**; only its orders of magnitude
//! and the structure of its speed terms are meant to be realistic.
//!
//! Form: two demihulls, parallel-bodied aft with a full-width transom, the waterline beam
//! tapering parabolically over the forward 35 % of the length to a fine bow; uniform draught
//! T = 0.12 m, sectional area coefficient 0.6; the beam is scaled so that the displaced
//! volume carries the mass; the origin is put at the centre of buoyancy (= LCG).
//!
//! Sectional heave coefficients of one demihull (equivalent semicircle radius
//! `R = √(2S/π)`, `ν = ω²R/g`): `a = ρπR²/2 · (1 + 0.6 e^{−2ν})`,
//! `b = ρωπR²/2 · 4ν e^{−1.5ν}` (positive, vanishing at both ends of the band, heave damping
//! ratio ≈ 0.15-0.2). Speed and transom terms by STF 1970 Table 1
//! ([`crate::hydro::stf::stf_coefficients`]). Restoring from the waterplane
//! (`C33 = ρgA_w`, `C35 = C53 = −ρg∫x b dx`, `C55 = ρg∫x² b dx`), k_yy = 0.25 L. Excitation:
//! Froude-Krylov only, head-seas phase, for completeness (the stability analysis does not use
//! it).

use crate::hydro::stf::stf_coefficients;
use crate::hydro::{HydroDatabase, StripIntegrals, CONVENTIONS, DATABASE_FORMAT_VERSION};
use num_complex::Complex64;

/// Waterline length of the model \[m\].
pub const MODEL_LENGTH_M: f64 = 3.9;
/// Mass of the model \[kg\].
pub const MODEL_MASS_KG: f64 = 66.7;
/// Draught of the model \[m\].
pub const MODEL_DRAUGHT_M: f64 = 0.12;

const N_STATIONS: usize = 201;

struct Form {
    x: Vec<f64>,
    /// Waterline beam of one demihull \[m\].
    beam: Vec<f64>,
    /// Equivalent semicircle radius of one demihull section \[m\].
    radius: Vec<f64>,
}

fn simpson(x: &[f64], f: &[f64]) -> f64 {
    // Composite Simpson on an odd number of equally spaced points.
    let n = x.len();
    let h = (x[n - 1] - x[0]) / (n - 1) as f64;
    let mut s = f[0] + f[n - 1];
    for (i, fi) in f.iter().enumerate().take(n - 1).skip(1) {
        s += if i % 2 == 1 { 4.0 * fi } else { 2.0 * fi };
    }
    s * h / 3.0
}

fn form(rho: f64) -> Form {
    let l = MODEL_LENGTH_M;
    let t = MODEL_DRAUGHT_M;
    let xi: Vec<f64> = (0..N_STATIONS)
        .map(|i| -1.0 + 2.0 * i as f64 / (N_STATIONS - 1) as f64)
        .collect();
    let shape: Vec<f64> = xi
        .iter()
        .map(|&s| {
            if s <= 0.3 {
                1.0
            } else {
                1.0 - ((s - 0.3) / 0.7).powi(2)
            }
        })
        .collect();
    let x0: Vec<f64> = xi.iter().map(|s| s * l / 2.0).collect();
    let volume = MODEL_MASS_KG / rho;
    let int_shape = simpson(&x0, &shape);
    let bmax = volume / (2.0 * 0.6 * t * int_shape);
    let area: Vec<f64> = shape.iter().map(|w| 0.6 * bmax * w * t).collect();
    // Origin at the centre of buoyancy.
    let xb = simpson(
        &x0,
        &x0.iter().zip(&area).map(|(x, a)| x * a).collect::<Vec<_>>(),
    ) / simpson(&x0, &area);
    Form {
        x: x0.iter().map(|x| x - xb).collect(),
        beam: shape.iter().map(|w| bmax * w).collect(),
        radius: area
            .iter()
            .map(|s| (2.0 * s / std::f64::consts::PI).sqrt())
            .collect(),
    }
}

fn sectional(rho: f64, g: f64, r: f64, omega: f64) -> (f64, f64) {
    let half = rho * std::f64::consts::PI * r * r / 2.0;
    let nu = omega * omega * r / g;
    let a = half * (1.0 + 0.6 * (-2.0 * nu).exp());
    let b = half * omega * 4.0 * nu * (-1.5 * nu).exp();
    (a, b)
}

fn integrals(f: &Form, rho: f64, g: f64, omega: f64) -> StripIntegrals {
    let ab: Vec<(f64, f64)> = f
        .radius
        .iter()
        .map(|&r| {
            let (a, b) = sectional(rho, g, r, omega);
            (2.0 * a, 2.0 * b) // both demihulls
        })
        .collect();
    let a: Vec<f64> = ab.iter().map(|p| p.0).collect();
    let b: Vec<f64> = ab.iter().map(|p| p.1).collect();
    let xa: Vec<f64> = f.x.iter().zip(&a).map(|(x, v)| x * v).collect();
    let xxa: Vec<f64> = f.x.iter().zip(&a).map(|(x, v)| x * x * v).collect();
    let xb: Vec<f64> = f.x.iter().zip(&b).map(|(x, v)| x * v).collect();
    let xxb: Vec<f64> = f.x.iter().zip(&b).map(|(x, v)| x * x * v).collect();
    StripIntegrals {
        omega_rad_s: omega,
        a0: simpson(&f.x, &a),
        a1: simpson(&f.x, &xa),
        a2: simpson(&f.x, &xxa),
        b0: simpson(&f.x, &b),
        b1: simpson(&f.x, &xb),
        b2: simpson(&f.x, &xxb),
        a_transom: a[0],
        b_transom: b[0],
    }
}

/// The synthetic model-scale WPC in head seas at Froude number `froude` (on the waterline
/// length), fresh water, g = 9.81; 60 wave frequencies 0.8..10 rad/s.
pub fn model_wpc_database(froude: f64) -> HydroDatabase {
    let rho = crate::units::RHO_FRESHWATER_KG_M3;
    let g = crate::units::G_M_S2;
    let l = MODEL_LENGTH_M;
    let u = crate::units::speed_from_froude(froude, l, g);
    let f = form(rho);
    let beta = std::f64::consts::PI;
    let bw: Vec<f64> = f.beam.iter().map(|b| 2.0 * b).collect();
    let xbw: Vec<f64> = f.x.iter().zip(&bw).map(|(x, b)| x * b).collect();
    let xxbw: Vec<f64> = f.x.iter().zip(&bw).map(|(x, b)| x * x * b).collect();
    let c33 = rho * g * simpson(&f.x, &bw);
    let c35 = -rho * g * simpson(&f.x, &xbw);
    let c55 = rho * g * simpson(&f.x, &xxbw);
    let x_transom = f.x[0];
    let n = 60;
    let omega: Vec<f64> = (0..n)
        .map(|i| 0.8 + (10.0 - 0.8) * i as f64 / (n - 1) as f64)
        .collect();
    let omega_e: Vec<f64> = omega
        .iter()
        .map(|&w| w - w * w / g * u * beta.cos())
        .collect();
    let mut db = HydroDatabase {
        format_version: DATABASE_FORMAT_VERSION,
        conventions: CONVENTIONS.to_string(),
        vessel: format!("synthetic model-scale WPC (L {l} m, {MODEL_MASS_KG} kg), Fn {froude}"),
        rho_kg_m3: rho,
        g_m_s2: g,
        speed_mps: u,
        heading_rad: beta,
        length_m: l,
        mass_kg: MODEL_MASS_KG,
        i55_kg_m2: MODEL_MASS_KG * (0.25 * l).powi(2),
        x_transom_m: x_transom,
        c33,
        c35,
        c53: c35,
        c55,
        omega_rad_s: omega.clone(),
        omega_e_rad_s: omega_e.clone(),
        a33: vec![],
        a35: vec![],
        a53: vec![],
        a55: vec![],
        b33: vec![],
        b35: vec![],
        b53: vec![],
        b55: vec![],
        f3: vec![],
        f5: vec![],
        radiation: vec![],
        a_infinite: None,
        a_infinite_transom: None,
        radiation_at_speed: vec![],
        a_infinite_at_speed: None,
        b_infinite_at_speed: None,
        warnings: vec![
            "synthetic database: made-up sectional coefficients, not a strip-theory result".into(),
        ],
        method: None,
        method_reason: None,
        warning_summary: vec![],
    };
    for (&w, &we) in omega.iter().zip(&omega_e) {
        let si = integrals(&f, rho, g, we.abs());
        let c = stf_coefficients(&si, u, x_transom);
        db.push_coefficients(&c);
        // Froude-Krylov, head seas: elevation ζa e^{i(ω_e t + k x)} at x (crest at the origin).
        let k = w * w / g;
        let att = (-k * MODEL_DRAUGHT_M * 0.6).exp();
        let (mut f3, mut f5) = (Complex64::new(0.0, 0.0), Complex64::new(0.0, 0.0));
        let h = f.x[1] - f.x[0];
        for (i, (&x, &b)) in f.x.iter().zip(&bw).enumerate() {
            let wgt = if i == 0 || i + 1 == f.x.len() {
                0.5
            } else {
                1.0
            };
            let p = Complex64::from_polar(rho * g * b * att * h * wgt, k * x);
            f3 += p;
            f5 -= p * x;
        }
        db.f3.push(f3);
        db.f5.push(f5);
        db.radiation.push(si);
    }
    db.radiation
        .sort_by(|a, b| a.omega_rad_s.total_cmp(&b.omega_rad_s));
    db
}

/// A database with frequency-independent coefficients (two frequencies, same values): for
/// known-answer tests. Matrices are `[[x33, x35], [x53, x55]]` in the crate convention;
/// length 3.9 m, transom at −1.9 m, fresh water, `speed_mps` forward, head seas.
pub fn constant_coefficient_database(
    mass_kg: f64,
    i55_kg_m2: f64,
    added_mass: [[f64; 2]; 2],
    damping: [[f64; 2]; 2],
    restoring: [[f64; 2]; 2],
    speed_mps: f64,
) -> HydroDatabase {
    let omega = vec![0.5, 50.0];
    let n = omega.len();
    HydroDatabase {
        format_version: DATABASE_FORMAT_VERSION,
        conventions: CONVENTIONS.to_string(),
        vessel: "constant-coefficient test vessel".into(),
        rho_kg_m3: crate::units::RHO_FRESHWATER_KG_M3,
        g_m_s2: crate::units::G_M_S2,
        speed_mps,
        heading_rad: std::f64::consts::PI,
        length_m: MODEL_LENGTH_M,
        mass_kg,
        i55_kg_m2,
        x_transom_m: -1.9,
        c33: restoring[0][0],
        c35: restoring[0][1],
        c53: restoring[1][0],
        c55: restoring[1][1],
        omega_e_rad_s: omega.clone(),
        omega_rad_s: omega,
        a33: vec![added_mass[0][0]; n],
        a35: vec![added_mass[0][1]; n],
        a53: vec![added_mass[1][0]; n],
        a55: vec![added_mass[1][1]; n],
        b33: vec![damping[0][0]; n],
        b35: vec![damping[0][1]; n],
        b53: vec![damping[1][0]; n],
        b55: vec![damping[1][1]; n],
        f3: vec![Complex64::new(0.0, 0.0); n],
        f5: vec![Complex64::new(0.0, 0.0); n],
        radiation: vec![],
        a_infinite: None,
        a_infinite_transom: None,
        radiation_at_speed: vec![],
        a_infinite_at_speed: None,
        b_infinite_at_speed: None,
        warnings: vec![],
        method: None,
        method_reason: None,
        warning_summary: vec![],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn synthetic_database_is_consistent_and_plausible() {
        let db = model_wpc_database(0.5);
        db.check_consistency().unwrap();
        // Displacement carried: C33 of a slender twin hull, a few kN/m.
        assert!(db.c33 > 5e3 && db.c33 < 2e4, "c33 {}", db.c33);
        // Transom aft of the LCG, bow forward within the length.
        assert!(db.x_transom_m < -1.5 && db.x_transom_m > -2.2);
        assert!(db.a33.iter().all(|&a| a > 0.0));
        assert!(db.b33.iter().all(|&b| b > 0.0));
    }
}
