//! The interface to 2-D section solvers, and the sectional Froude-Krylov force.
//!
//! A [`SectionModel`] returns, for the contours of one station (one per demihull, solved
//! together so the hulls interact), the 2-D heave added mass `a33` and damping `b33` per unit
//! length at a frequency `ω > 0`, and, when a wave is given, the sectional **diffraction**
//! force per unit wave amplitude in `e^{+iωt}` without the longitudinal factor
//! `e^{−ikx cos β}`. The Froude-Krylov force is purely geometric and is integrated here by
//! [`froude_krylov_section`], exactly per straight panel.
//!
//! The production solver is the Frank close-fit method of `strip/`; tests
//! use closed-form synthetic sections.

use num_complex::Complex64;

/// Incident wave seen by a section: wave number and heading.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SectionWave {
    /// Wave number k = ω0²/g \[rad/m\].
    pub k_rad_m: f64,
    /// Heading β \[rad\] (π = head seas); the wave travels along (cos β, sin β).
    pub heading_rad: f64,
    /// Absolute wave frequency ω0 \[rad/s\].
    pub omega0_rad_s: f64,
}

/// 2-D results of one station at one frequency (whole section: both demihulls).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SectionResult {
    /// Heave added mass per unit length \[kg/m\].
    pub a33: f64,
    /// Heave damping per unit length [kg/(m·s)].
    pub b33: f64,
    /// Sectional heave diffraction force per unit wave amplitude and length, `e^{+iωt}`,
    /// without `e^{−ikx cos β}` \[N/m²\], in **STF's normalisation** `ρ ω0 ω ∫ψ3(...)dl` with
    /// ψ3 per unit heave velocity at the solve frequency ω (STF's potentials are per unit
    /// displacement, `∂ψ/∂n = iωN`, and their `h3` carries one factor ω0). In the long-wave
    /// limit of a section in head seas it tends to `−ω0 ω (a33 − i b33/ω)`. Zero when no wave
    /// was given.
    pub f_diffraction: Complex64,
    /// True when the radiation solution failed its energy check (pressure damping ≠
    /// far-field damping, typically an irregular frequency): the values must not be used.
    pub flagged: bool,
    /// True when the check of the wave excitation failed although the energy check passed
    /// (the Frank solver's near-field Haskind excitation against its direct beam-sea
    /// scattering solve, which fails first on short waves over coarse panels): the values are
    /// used, with a warning.
    pub suspect: bool,
}

/// A 2-D section solver: prepare the contours of one station once, then solve at many
/// frequencies. Implementations must be deterministic (the database is the same for any
/// thread count) and thread-safe.
pub trait SectionModel: Sync {
    /// Frequency-independent data of one station.
    type Prepared: Send + Sync;

    /// Prepare the contours of one station (`[y, z]` points, each from its port waterline
    /// around the keel to its starboard waterline, z ≤ 0); `interaction` solves the
    /// contours together (false: each alone, results summed).
    fn prepare(
        &self,
        contours: &[Vec<[f64; 2]>],
        interaction: bool,
    ) -> Result<Self::Prepared, String>;

    /// Solve at `omega_rad_s > 0` with water `rho_kg_m3`, `g_m_s2`; with `wave`, also the
    /// diffraction force.
    fn solve(
        &self,
        prepared: &Self::Prepared,
        omega_rad_s: f64,
        wave: Option<&SectionWave>,
        rho_kg_m3: f64,
        g_m_s2: f64,
    ) -> Result<SectionResult, String>;

    /// Infinite-frequency heave added mass per unit length \[kg/m\], if the solver has it.
    fn a33_infinite(&self, _prepared: &Self::Prepared, _rho_kg_m3: f64) -> Option<f64> {
        None
    }
}

/// `(e^c − 1)/c`, with its series near 0.
fn expm1_over(c: Complex64) -> Complex64 {
    if c.norm() < 1e-4 {
        Complex64::new(1.0, 0.0) + c * 0.5 + c * c / 6.0
    } else {
        (c.exp() - 1.0) / c
    }
}

/// Sectional Froude-Krylov heave force per unit wave amplitude and length, `e^{+iωt}`,
/// without `e^{−ikx cos β}`:
/// `f_FK = −ρg Σ_contours ∫ n_z e^{kz} e^{−iky sin β} dl` (hydro.md §1.4, conjugated to
/// `e^{+iωt}`; n out of the body). On a straight panel from (y1, z1) to (y2, z2),
/// `n_z dl = dy`, and the integral is exact: `dy e^{c0} (e^{c1} − 1)/c1`.
pub fn froude_krylov_section(
    contours: &[Vec<[f64; 2]>],
    k: f64,
    heading_rad: f64,
    rho_kg_m3: f64,
    g_m_s2: f64,
) -> Complex64 {
    let s = heading_rad.sin();
    let mut sum = Complex64::new(0.0, 0.0);
    for c in contours {
        for p in c.windows(2) {
            let (y1, z1) = (p[0][0], p[0][1]);
            let (dy, dz) = (p[1][0] - y1, p[1][1] - z1);
            let c0 = Complex64::new(k * z1, -k * s * y1);
            let c1 = Complex64::new(k * dz, -k * s * dy);
            sum += c0.exp() * expm1_over(c1) * dy;
        }
    }
    sum * (-rho_kg_m3 * g_m_s2)
}

/// Closed-form synthetic sections for tests: Lewis-like `a33 = ρ(π/8)b²(1 + 1/(1 + ν b))`,
/// `b33 = ρ ω b² e^{−νT}/2` (b waterline breadth of the contours, T draught, ν = ω²/g) and a
/// diffraction force `f_D = −ω0 ω (a33 − i b33/ω) e^{−kT}` (the long-wave form of the Haskind
/// force for ψ3 per unit velocity, so the long-wave limits hold). Never flagged unless
/// `flag_above_rad_s` is exceeded.
#[derive(Debug, Clone, Copy, Default)]
pub struct SyntheticSections {
    /// Flag every solve at a frequency strictly inside `(lo, hi)` (tests of the flag
    /// handling).
    pub flag_between_rad_s: Option<(f64, f64)>,
}

impl SectionModel for SyntheticSections {
    type Prepared = Vec<Vec<[f64; 2]>>;

    fn prepare(
        &self,
        contours: &[Vec<[f64; 2]>],
        _interaction: bool,
    ) -> Result<Self::Prepared, String> {
        Ok(contours.to_vec())
    }

    fn solve(
        &self,
        contours: &Self::Prepared,
        omega_rad_s: f64,
        wave: Option<&SectionWave>,
        rho_kg_m3: f64,
        g_m_s2: f64,
    ) -> Result<SectionResult, String> {
        let mut a33 = 0.0;
        let mut b33 = 0.0;
        let mut fd = Complex64::new(0.0, 0.0);
        let nu = omega_rad_s * omega_rad_s / g_m_s2;
        for c in contours {
            let (first, last) = match (c.first(), c.last()) {
                (Some(f), Some(l)) => (f, l),
                _ => continue,
            };
            let b = (first[0] - last[0]).abs();
            let t = -c.iter().map(|p| p[1]).fold(0.0, f64::min);
            let a = rho_kg_m3 * std::f64::consts::PI / 8.0 * b * b * (1.0 + 1.0 / (1.0 + nu * b));
            let d = 0.5 * rho_kg_m3 * omega_rad_s * b * b * (-nu * t).exp();
            a33 += a;
            b33 += d;
            if let Some(w) = wave {
                let yc = 0.5 * (first[0] + last[0]);
                let phase = Complex64::new(0.0, -w.k_rad_m * yc * w.heading_rad.sin()).exp();
                // long-wave form of the Haskind diffraction force, f_D = −ω0 ω c e^{−kT},
                // c = a − ib/ω (consistent with a, b, so the long-wave limits hold)
                let c = Complex64::new(a, -d / omega_rad_s);
                fd += -c * (w.omega0_rad_s * omega_rad_s) * (-w.k_rad_m * t).exp() * phase;
            }
        }
        Ok(SectionResult {
            a33,
            b33,
            f_diffraction: fd,
            flagged: self
                .flag_between_rad_s
                .is_some_and(|(lo, hi)| omega_rad_s > lo && omega_rad_s < hi),
            suspect: false,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn froude_krylov_long_wave_limit_is_rho_g_breadth() {
        let c = vec![vec![[0.6, 0.0], [0.5, -0.2], [0.4, 0.0]]];
        let f = froude_krylov_section(&c, 1e-9, 2.0, 1000.0, 9.81);
        assert_relative_eq!(f.re, 1000.0 * 9.81 * 0.2, max_relative = 1e-6);
        assert!(f.im.abs() < 1e-3);
    }

    /// Rectangle B × T in head seas: f = ρg B e^{−kT} exactly (only the bottom has n_z).
    #[test]
    fn froude_krylov_rectangle_is_exact() {
        let (b, t, k) = (0.4, 0.15, 3.0);
        let c = vec![vec![
            [b / 2.0, 0.0],
            [b / 2.0, -t],
            [-b / 2.0, -t],
            [-b / 2.0, 0.0],
        ]];
        let f = froude_krylov_section(&c, k, std::f64::consts::PI, 1025.0, 9.81);
        assert_relative_eq!(
            f.re,
            1025.0 * 9.81 * b * (-k * t).exp(),
            max_relative = 1e-12
        );
        // beam seas: ∫ e^{−iky} dy over the bottom = B sinc
        let fb = froude_krylov_section(&c, k, 0.5 * std::f64::consts::PI, 1025.0, 9.81);
        let exact = 1025.0 * 9.81 * (-k * t).exp() * 2.0 * (k * b / 2.0).sin() / k;
        assert_relative_eq!(fb.re, exact, max_relative = 1e-12);
        assert!(fb.im.abs() < 1e-9 * exact);
    }
}
