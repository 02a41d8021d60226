//! # Salvesen-Tuck-Faltinsen strip theory for heave and pitch
//!
//! Speed-dependent heave-pitch coefficients and wave excitation from sectional 2-D data,
//! harmonic factor `e^{+iωt}` (ω the encounter frequency), pitch bow-down positive, x forward
//! from the origin (LCG), transom at `x_A` (the aft-most station, index 0).
//!
//! Radiation (STF 1970 Table 1 with the transom terms; hydro.md §1.2), from the zero-speed
//! strip integrals `A⁰ = ∫a dx`, `A¹ = ∫x a dx`, `A² = ∫x² a dx` (same for b) and the
//! transom values `a_A`, `b_A`:
//!
//! | coeff | strip | speed | transom |
//! |---|---|---|---|
//! | A33 | A⁰ | — | −(U/ω²) b_A |
//! | B33 | B⁰ | — | + U a_A |
//! | A35 | −A¹ | −(U/ω²) B⁰ | + (U/ω²) x_A b_A − (U²/ω²) a_A |
//! | B35 | −B¹ | + U A⁰ | − U x_A a_A − (U²/ω²) b_A |
//! | A53 | −A¹ | + (U/ω²) B⁰ | + (U/ω²) x_A b_A |
//! | B53 | −B¹ | − U A⁰ | − U x_A a_A |
//! | A55 | A² | + (U²/ω²) A⁰ | − (U/ω²) x_A² b_A + (U²/ω²) x_A a_A |
//! | B55 | B² | + (U²/ω²) B⁰ | + U x_A² a_A + (U²/ω²) x_A b_A |
//!
//! [`stf_table`] evaluates this table (the crate's one implementation of it; [`stf_coefficients`]
//! is the same at the strip integrals' own frequency); [`stf_operator`] derives the same coefficients from
//! the relative-motion operator `f(x) = −(iω − U∂x)[c(x)(iω − U∂x)s(x)]`, `c = a − ib/ω`,
//! `s = η3 − xη5`, `F3 = ∫f dx`, `F5 = −∫x f dx`, integrated by parts once (the transom end
//! term; the bow section is assumed empty) and identified with `F = ω²A η − iωB η`. The two
//! agree to rounding (unit test): they are independent implementations of the same theory.
//!
//! Excitation (hydro.md §1.4 in `e^{+iωt}`), with `f_FK(x)`, `f_D(x)` the sectional
//! Froude-Krylov and diffraction forces *including* `e^{−ikx cos β}`:
//! `F3 = ∫(f_FK + f_D) dx + (U/iω) f_D(x_A)`,
//! `F5 = −∫x(f_FK + f_D) dx − (U/iω) ∫f_D dx − (U/iω) x_A f_D(x_A)`.
//!
//! The integrals use the trapezoidal rule over the stations, with the same weights in every
//! function, so the table and the operator form see identical quadrature.
//!
//! ## References
//!
//! 1. N. Salvesen, E. O. Tuck, O. Faltinsen, "Ship motions and sea loads", *Trans. SNAME* 78
//!    (1970) 250-287, Table 1 and the exciting-force equations.

use super::StripIntegrals;
use num_complex::Complex64;

/// Heave-pitch added mass and damping at one frequency and speed.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Coefficients {
    /// A33 \[kg\].
    pub a33: f64,
    /// A35 \[kg·m\].
    pub a35: f64,
    /// A53 \[kg·m\].
    pub a53: f64,
    /// A55 \[kg·m²\].
    pub a55: f64,
    /// B33 \[kg/s\].
    pub b33: f64,
    /// B35 \[kg·m/s\].
    pub b35: f64,
    /// B53 \[kg·m/s\].
    pub b53: f64,
    /// B55 \[kg·m²/s\].
    pub b55: f64,
}

impl Coefficients {
    /// The coefficients of the complex radiation forces `f_jk` (force in mode j per unit
    /// displacement of mode k, harmonic factor e^{+iωt}) at frequency `omega`:
    /// `f_jk = ω² A_jk − iω B_jk`, i.e. `A_jk = Re f_jk / ω²`, `B_jk = −Im f_jk / ω`.
    pub fn from_forces(
        f33: Complex64,
        f35: Complex64,
        f53: Complex64,
        f55: Complex64,
        omega: f64,
    ) -> Self {
        let w2 = omega * omega;
        Coefficients {
            a33: f33.re / w2,
            b33: -f33.im / omega,
            a35: f35.re / w2,
            b35: -f35.im / omega,
            a53: f53.re / w2,
            b53: -f53.im / omega,
            a55: f55.re / w2,
            b55: -f55.im / omega,
        }
    }
}

/// Trapezoidal weights for stations at `x` (increasing).
pub fn trapezoid_weights(x: &[f64]) -> Vec<f64> {
    let n = x.len();
    let mut w = vec![0.0; n];
    for i in 0..n.saturating_sub(1) {
        let h = 0.5 * (x[i + 1] - x[i]);
        w[i] += h;
        w[i + 1] += h;
    }
    w
}

/// Zero-speed strip integrals of sectional `a`, `b` at stations `x` (relative to the origin)
/// with quadrature weights `w`; the transom values are those of station 0.
pub fn strip_integrals(omega: f64, x: &[f64], w: &[f64], a: &[f64], b: &[f64]) -> StripIntegrals {
    let mut s = StripIntegrals {
        omega_rad_s: omega,
        a0: 0.0,
        a1: 0.0,
        a2: 0.0,
        b0: 0.0,
        b1: 0.0,
        b2: 0.0,
        a_transom: a.first().copied().unwrap_or(0.0),
        b_transom: b.first().copied().unwrap_or(0.0),
    };
    for i in 0..x.len() {
        let (xi, wi) = (x[i], w[i]);
        s.a0 += wi * a[i];
        s.a1 += wi * xi * a[i];
        s.a2 += wi * xi * xi * a[i];
        s.b0 += wi * b[i];
        s.b1 += wi * xi * b[i];
        s.b2 += wi * xi * xi * b[i];
    }
    s
}

/// STF Table 1 (transom terms included) at frequency `omega` (signed: the table holds for
/// ω < 0 with sectional values at |ω|), speed `u`, transom at `x_a`.
pub fn stf_table(s: &StripIntegrals, u: f64, omega: f64, x_a: f64) -> Coefficients {
    let w2 = omega * omega;
    let (a0, a1, a2, b0, b1, b2) = (s.a0, s.a1, s.a2, s.b0, s.b1, s.b2);
    let (aa, ba) = (s.a_transom, s.b_transom);
    Coefficients {
        a33: a0 - u / w2 * ba,
        b33: b0 + u * aa,
        a35: -a1 - u / w2 * b0 + u / w2 * x_a * ba - u * u / w2 * aa,
        b35: -b1 + u * a0 - u * x_a * aa - u * u / w2 * ba,
        a53: -a1 + u / w2 * b0 + u / w2 * x_a * ba,
        b53: -b1 - u * a0 - u * x_a * aa,
        a55: a2 + u * u / w2 * a0 - u / w2 * x_a * x_a * ba + u * u / w2 * x_a * aa,
        b55: b2 + u * u / w2 * b0 + u * x_a * x_a * aa + u * u / w2 * x_a * ba,
    }
}

/// [`stf_table`] at the frequency the strip integrals were taken at (`si.omega_rad_s` = |ω_e|;
/// the table depends on ω² only), speed `u_mps`, transom at `x_transom_m`: the form the plant
/// builders and the synthetic databases use.
pub fn stf_coefficients(si: &StripIntegrals, u_mps: f64, x_transom_m: f64) -> Coefficients {
    stf_table(si, u_mps, si.omega_rad_s, x_transom_m)
}

/// Radiation force `(F3, F5)` on the hull for a unit complex motion `(η3, η5)` from the
/// relative-motion operator form (see the module docs), stations `x` (index 0 = transom),
/// weights `w`, sectional `a`, `b` at |ω|.
#[allow(clippy::too_many_arguments)]
pub fn operator_force(
    x: &[f64],
    w: &[f64],
    a: &[f64],
    b: &[f64],
    u: f64,
    omega: f64,
    eta3: Complex64,
    eta5: Complex64,
) -> (Complex64, Complex64) {
    let iw = Complex64::new(0.0, omega);
    let mut sum_g = Complex64::new(0.0, 0.0);
    let mut sum_xg = Complex64::new(0.0, 0.0);
    let mut g0 = Complex64::new(0.0, 0.0);
    for i in 0..x.len() {
        let c = Complex64::new(a[i], -b[i] / omega);
        // g = c (iω − U∂x) s, s = η3 − x η5
        let g = c * (iw * (eta3 - eta5 * x[i]) + eta5 * u);
        if i == 0 {
            g0 = g;
        }
        sum_g += g * w[i];
        sum_xg += g * (w[i] * x[i]);
    }
    let x_a = x.first().copied().unwrap_or(0.0);
    // F3 = ∫ −(iω g − U g') dx = −iω∫g − U g(x_A)   (g(bow) = 0)
    let f3 = -iw * sum_g - g0 * u;
    // F5 = −∫x f dx = iω∫x g − U∫x g' = iω∫x g + U x_A g(x_A) + U∫g
    let f5 = iw * sum_xg + g0 * (u * x_a) + sum_g * u;
    (f3, f5)
}

/// The coefficients from [`operator_force`]: `F = ω²A η − iωB η`.
pub fn stf_operator(
    x: &[f64],
    w: &[f64],
    a: &[f64],
    b: &[f64],
    u: f64,
    omega: f64,
) -> Coefficients {
    let one = Complex64::new(1.0, 0.0);
    let zero = Complex64::new(0.0, 0.0);
    let (f33, f53) = operator_force(x, w, a, b, u, omega, one, zero);
    let (f35, f55) = operator_force(x, w, a, b, u, omega, zero, one);
    Coefficients::from_forces(f33, f35, f53, f55, omega)
}

/// Wave excitation `(F3, F5)` per unit wave amplitude from sectional forces that include the
/// longitudinal phase (`f_fk`, `f_d` at stations `x`, weights `w`, transom = station 0), at
/// encounter frequency `omega_e` and speed `u` (see the module docs).
pub fn stf_excitation(
    x: &[f64],
    w: &[f64],
    f_fk: &[Complex64],
    f_d: &[Complex64],
    u: f64,
    omega_e: f64,
) -> (Complex64, Complex64) {
    let mut int_f = Complex64::new(0.0, 0.0);
    let mut int_xf = Complex64::new(0.0, 0.0);
    let mut int_fd = Complex64::new(0.0, 0.0);
    for i in 0..x.len() {
        let f = f_fk[i] + f_d[i];
        int_f += f * w[i];
        int_xf += f * (w[i] * x[i]);
        int_fd += f_d[i] * w[i];
    }
    let fd_a = f_d.first().copied().unwrap_or_default();
    let x_a = x.first().copied().unwrap_or(0.0);
    let u_over_iw = Complex64::new(0.0, -u / omega_e);
    let f3 = int_f + u_over_iw * fd_a;
    let f5 = -int_xf - u_over_iw * int_fd - u_over_iw * fd_a * x_a;
    (f3, f5)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// Synthetic a(x), b(x) on a hull from x_A = −1.3 (transom) to the bow at 1.7.
    fn synthetic(n: usize) -> (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>) {
        let x: Vec<f64> = (0..n)
            .map(|i| -1.3 + 3.0 * i as f64 / (n - 1) as f64)
            .collect();
        let a: Vec<f64> = x
            .iter()
            .map(|&x| 40.0 * (1.7 - x) * (0.8 + 0.3 * (2.0 * x).sin()))
            .collect();
        let b: Vec<f64> = x
            .iter()
            .map(|&x| 25.0 * (1.7 - x) * (1.1 + 0.2 * x).powi(2))
            .collect();
        let w = trapezoid_weights(&x);
        (x, w, a, b)
    }

    fn assert_same(t: &Coefficients, o: &Coefficients) {
        let pairs = [
            (t.a33, o.a33),
            (t.a35, o.a35),
            (t.a53, o.a53),
            (t.a55, o.a55),
            (t.b33, o.b33),
            (t.b35, o.b35),
            (t.b53, o.b53),
            (t.b55, o.b55),
        ];
        for (p, q) in pairs {
            assert_relative_eq!(p, q, max_relative = 1e-12, epsilon = 1e-9);
        }
    }

    #[test]
    fn stf_table_equals_operator_form_with_transom() {
        let (x, w, a, b) = synthetic(41);
        for &(u, omega) in &[
            (0.0_f64, 3.0_f64),
            (1.5, 2.0),
            (2.7, 7.5),
            (2.0, 0.4),
            (1.0, -3.0),
        ] {
            let s = strip_integrals(omega.abs(), &x, &w, &a, &b);
            assert!(s.a_transom > 0.0 && s.b_transom > 0.0);
            let t = stf_table(&s, u, omega, x[0]);
            let o = stf_operator(&x, &w, &a, &b, u, omega);
            assert_same(&t, &o);
        }
    }

    #[test]
    fn zero_speed_gives_symmetric_coefficients() {
        let (x, w, a, b) = synthetic(31);
        let s = strip_integrals(2.0, &x, &w, &a, &b);
        let c = stf_table(&s, 0.0, 2.0, x[0]);
        assert_relative_eq!(c.a35, c.a53, max_relative = 1e-14);
        assert_relative_eq!(c.b35, c.b53, max_relative = 1e-14);
    }

    #[test]
    fn without_transom_heave_coefficients_do_not_depend_on_speed() {
        let (x, w, mut a, mut b) = synthetic(31);
        // pointed stern: zero section at station 0
        a[0] = 0.0;
        b[0] = 0.0;
        let s = strip_integrals(2.0, &x, &w, &a, &b);
        let c0 = stf_table(&s, 0.0, 2.0, x[0]);
        for u in [0.5, 2.0, 5.0] {
            let c = stf_table(&s, u, 2.0, x[0]);
            assert_relative_eq!(c.a33, c0.a33, max_relative = 1e-14);
            assert_relative_eq!(c.b33, c0.b33, max_relative = 1e-14);
            let o = stf_operator(&x, &w, &a, &b, u, 2.0);
            assert_relative_eq!(o.a33, c0.a33, max_relative = 1e-12);
            assert_relative_eq!(o.b33, c0.b33, max_relative = 1e-12);
        }
        // with the transom they do
        let (x, w, a, b) = synthetic(31);
        let s = strip_integrals(2.0, &x, &w, &a, &b);
        let c = stf_table(&s, 2.0, 2.0, x[0]);
        assert!((c.b33 - s.b0).abs() > 1e-3 * s.b0);
    }

    /// Excitation: the transom term of F3 equals the one the operator form gives a heave
    /// force whose sectional part is `f_D` (consistency of the two end terms).
    #[test]
    fn excitation_reduces_to_froude_krylov_plus_strip_at_zero_speed() {
        let (x, w, _, _) = synthetic(21);
        let fk: Vec<Complex64> = x
            .iter()
            .map(|&x| Complex64::new(1.0 + x, 0.5 * x))
            .collect();
        let fd: Vec<Complex64> = x
            .iter()
            .map(|&x| Complex64::new(0.2, 0.1 * x * x))
            .collect();
        let (f3, f5) = stf_excitation(&x, &w, &fk, &fd, 0.0, 2.0);
        let mut e3 = Complex64::new(0.0, 0.0);
        let mut e5 = Complex64::new(0.0, 0.0);
        for i in 0..x.len() {
            e3 += (fk[i] + fd[i]) * w[i];
            e5 -= (fk[i] + fd[i]) * (w[i] * x[i]);
        }
        assert_relative_eq!(f3.re, e3.re, max_relative = 1e-14);
        assert_relative_eq!(f5.im, e5.im, max_relative = 1e-14);
        let (g3, _) = stf_excitation(&x, &w, &fk, &fd, 1.0, 2.0);
        // + (U/iω) f_D(x_A) = −i (U/ω) f_D(x_A)
        let d = g3 - f3;
        assert_relative_eq!(d.re, 0.5 * fd[0].im, max_relative = 1e-12);
        assert_relative_eq!(d.im, -0.5 * fd[0].re, max_relative = 1e-12);
    }
}
