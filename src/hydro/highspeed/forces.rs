//! Force assembly: heave-pitch radiation coefficients and diffraction forces from the
//! sectional body integrals of the march, and the Froude-Krylov force and restoring terms
//! from the stations' contours.
//!
//! One route only, the form without φ_x (Ma, Duan & Song 2005, eqs. 32-34; highspeed.md §3):
//! with `p = −ρ(iω − U∂x)φ`, N into the hull, `N₃ = N_z`, `N₅ = −x N_z` (bow-down pitch),
//! `m₃ = 0`, `m₅ = N_z`, the slender-body integration by parts of the `U∂x` term gives
//!
//! ```text
//! F_j = −iωρ ∫∮ φ N_j dl dx + ρU ∫∮ φ m_j dl dx − ρU ∮_{C_A} φ N_j dl
//! ```
//!
//! (C_A the aft-end contour; the transom is dry: no pressure acts on it, and nothing acts
//! upstream of it). With `I(x) = ∮ φ N_z dl`:
//! `F₃ = −iωρ∫I dx − ρU I_A`, `F₅ = iωρ∫x I dx + ρU∫I dx + ρU x_A I_A`.
//! Radiation: `φ₃ = iω a`, `φ₅ = U a − iω b` from the two marches `∂a/∂N = N_z`,
//! `∂b/∂N = x N_z`, and `F_jk = ω² A_jk − iω B_jk` per unit η_k. Integrals along x use the
//! trapezoidal rule over the march stations ([`trapezoid_weights`]), transom first.
//!
//! With 2-D strip potentials inserted (`I_a = c/ρ`, `I_b = x c/ρ`, `c = a₃₃ − i b₃₃/ω`)
//! this reproduces the Salvesen-Tuck-Faltinsen table with its transom terms
//! ([`crate::hydro::stf::stf_table`]) term by term.

use crate::hydro::stf::{trapezoid_weights, Coefficients};
use num_complex::Complex64;

/// Heave-pitch radiation coefficients at encounter frequency `omega` (> 0) and speed `u`
/// from the body integrals `i_a = ∮ a N_z dl`, `i_b = ∮ b N_z dl` at stations `x` (from the
/// origin, increasing: index 0 is the transom), in water of density `rho`.
pub fn radiation_coefficients(
    x: &[f64],
    i_a: &[Complex64],
    i_b: &[Complex64],
    u: f64,
    omega: f64,
    rho: f64,
) -> Coefficients {
    let w = trapezoid_weights(x);
    let iw = Complex64::new(0.0, omega);
    let (mut ia, mut ixa, mut ib, mut ixb) = (
        Complex64::default(),
        Complex64::default(),
        Complex64::default(),
        Complex64::default(),
    );
    for i in 0..x.len() {
        ia += i_a[i] * w[i];
        ixa += i_a[i] * (w[i] * x[i]);
        ib += i_b[i] * w[i];
        ixb += i_b[i] * (w[i] * x[i]);
    }
    let (xa, ia_a, ib_a) = match (x.first(), i_a.first(), i_b.first()) {
        (Some(&x0), Some(&a), Some(&b)) => (x0, a, b),
        _ => (0.0, Complex64::default(), Complex64::default()),
    };
    // ∫∮φ_k N_z (I_k) and its moment, and the aft-end value, for φ3 = iω a, φ5 = U a − iω b
    let i3 = iw * ia;
    let ix3 = iw * ixa;
    let e3 = iw * ia_a;
    let i5 = ia * u - iw * ib;
    let ix5 = ixa * u - iw * ixb;
    let e5 = ia_a * u - iw * ib_a;
    let heave = |i: Complex64, e: Complex64| -(iw * i) * rho - e * (rho * u);
    let pitch = |i: Complex64, ix: Complex64, e: Complex64| {
        iw * ix * rho + i * (rho * u) + e * (rho * u * xa)
    };
    let f33 = heave(i3, e3);
    let f35 = heave(i5, e5);
    let f53 = pitch(i3, ix3, e3);
    let f55 = pitch(i5, ix5, e5);
    Coefficients::from_forces(f33, f35, f53, f55, omega)
}

/// Diffraction force `(F₃, F₅)` per unit wave amplitude from the body integrals
/// `i_7 = ∮ φ₇ N_z dl` (stations `x` as in [`radiation_coefficients`]) at encounter
/// frequency `omega_e`, speed `u`.
pub fn diffraction_force(
    x: &[f64],
    i_7: &[Complex64],
    u: f64,
    omega_e: f64,
    rho: f64,
) -> (Complex64, Complex64) {
    let w = trapezoid_weights(x);
    let iw = Complex64::new(0.0, omega_e);
    let mut i = Complex64::default();
    let mut ix = Complex64::default();
    for k in 0..x.len() {
        i += i_7[k] * w[k];
        ix += i_7[k] * (w[k] * x[k]);
    }
    let (xa, e) = match (x.first(), i_7.first()) {
        (Some(&x0), Some(&v)) => (x0, v),
        _ => (0.0, Complex64::default()),
    };
    let f3 = -(iw * i) * rho - e * (rho * u);
    let f5 = iw * ix * rho + i * (rho * u) + e * (rho * u * xa);
    (f3, f5)
}

/// Froude-Krylov force `(F₃, F₅)` per unit wave amplitude in head seas from sectional forces
/// `f_fk` (without the longitudinal phase) at stations `x`: the incident pressure
/// `−iρω₀φ₀ = ρg e^{kz} e^{ikx}` integrated over the mean wetted surface.
pub fn froude_krylov_force(x: &[f64], f_fk: &[Complex64], k: f64) -> (Complex64, Complex64) {
    let w = trapezoid_weights(x);
    let mut f3 = Complex64::default();
    let mut f5 = Complex64::default();
    for i in 0..x.len() {
        let f = f_fk[i] * Complex64::from_polar(1.0, k * x[i]) * w[i];
        f3 += f;
        f5 -= f * x[i];
    }
    (f3, f5)
}

/// Restoring `(C33, C35 = C53, C55)` from the total waterline breadth `b` at stations `x`
/// (trapezoidal, the same quadrature as the forces): `ρg∫b dx`, `−ρg∫x b dx`, `ρg∫x² b dx`.
pub fn restoring(x: &[f64], b: &[f64], rho: f64, g: f64) -> (f64, f64, f64) {
    let w = trapezoid_weights(x);
    let (mut m0, mut m1, mut m2) = (0.0, 0.0, 0.0);
    for i in 0..x.len() {
        m0 += w[i] * b[i];
        m1 += w[i] * x[i] * b[i];
        m2 += w[i] * x[i] * x[i] * b[i];
    }
    (rho * g * m0, -rho * g * m1, rho * g * m2)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hydro::stf::{stf_excitation, stf_table, strip_integrals};

    fn synthetic(n: usize) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let x: Vec<f64> = (0..n)
            .map(|i| -1.3 + 3.0 * i as f64 / (n - 1) as f64)
            .collect();
        let a = x
            .iter()
            .map(|&x| 40.0 * (1.7 - x) * (0.8 + 0.3 * (2.0 * x).sin()))
            .collect();
        let b = x
            .iter()
            .map(|&x| 25.0 * (1.7 - x) * (1.1 + 0.2 * x).powi(2))
            .collect();
        (x, a, b)
    }

    /// Strip potentials in the T+S+E assembly give the STF table, transom terms included,
    /// to round-off, at zero and forward speed.
    #[test]
    fn strip_potentials_reproduce_the_stf_table() {
        let (x, a, b) = synthetic(41);
        let rho = 1025.0;
        for &(u, omega) in &[(0.0, 3.0), (1.5, 2.0), (2.7, 7.5), (2.0, 0.4), (4.0, 12.0)] {
            let c: Vec<Complex64> = a
                .iter()
                .zip(&b)
                .map(|(&a, &b)| Complex64::new(a, -b / omega) / rho)
                .collect();
            let cb: Vec<Complex64> = c.iter().zip(&x).map(|(c, &x)| c * x).collect();
            let t = radiation_coefficients(&x, &c, &cb, u, omega, rho);
            let w = trapezoid_weights(&x);
            let s = strip_integrals(omega, &x, &w, &a, &b);
            let r = stf_table(&s, u, omega, x[0]);
            for (p, q) in [
                (t.a33, r.a33),
                (t.a35, r.a35),
                (t.a53, r.a53),
                (t.a55, r.a55),
                (t.b33, r.b33),
                (t.b35, r.b35),
                (t.b53, r.b53),
                (t.b55, r.b55),
            ] {
                assert!((p - q).abs() <= 1e-11 * (1.0 + q.abs()), "{p} vs {q}");
            }
        }
    }

    /// The diffraction part of the assembly equals STF's exciting-force terms for sectional
    /// diffraction forces `f_D = −iωρ I₇`.
    #[test]
    fn strip_diffraction_reproduces_stf_excitation() {
        let (x, _, _) = synthetic(31);
        let rho = 1000.0;
        let (u, omega) = (2.5, 6.0);
        let i7: Vec<Complex64> = x
            .iter()
            .map(|&x| Complex64::new(0.3 + 0.1 * x, -0.2 * x * x))
            .collect();
        let fd: Vec<Complex64> = i7
            .iter()
            .map(|i| Complex64::new(0.0, -omega * rho) * i)
            .collect();
        let zero = vec![Complex64::default(); x.len()];
        let w = trapezoid_weights(&x);
        let (s3, s5) = stf_excitation(&x, &w, &zero, &fd, u, omega);
        let (d3, d5) = diffraction_force(&x, &i7, u, omega, rho);
        assert!((s3 - d3).norm() <= 1e-11 * s3.norm());
        assert!((s5 - d5).norm() <= 1e-11 * s5.norm());
    }
}
