//! # An analytic test hull and its frequency-domain database
//!
//! A database whose every number is known in closed form, so the plant and the simulator can
//! be tested before (and independently of) the strip solver. Each section x carries a rational
//! 2-D heave radiation model
//!
//! $$ c(x, s) = a_\infty(x) + \frac{\kappa(x)}{s^2 + 2\zeta\omega_x s + \omega_x^2},\qquad
//!    K(x, s) = s\,[c(x,s) - a_\infty(x)] $$
//!
//! i.e. a(x, ω) − a∞(x) and b(x, ω) of a damped second-order kernel with a zero at s = 0 and
//! relative degree 1, with `a∞(x) = ρ (π/8) b_h(x)² · n_hulls` (half a circle of the demihull
//! breadth b_h), `ω_x = √(2g/b_h(x))` varying along the hull, `κ = 2ζ c_κ ω_x² a∞`. The strip
//! integrals a0..b2 are Gauss-Legendre sums over x, so they are sums of many second-order
//! kernels with different ω_x: a smooth, non-trivial fit target. A transom stern (non-zero
//! sectional values at x_A) makes all the STF transom terms active. The database's A(ω_e),
//! B(ω_e) follow from STF Table 1 ([`stf_coefficients`]) at |ω_e|; the excitation is
//! Froude-Krylov with a depth factor e^{−kT/2} (plausible, not accurate: the tests only need it
//! consistent).

use crate::hydro::stf::{stf_coefficients, strip_integrals};
use crate::hydro::{HydroDatabase, StripIntegrals, CONVENTIONS, DATABASE_FORMAT_VERSION};
use num_complex::Complex64;

/// Parameters of the analytic hull.
#[derive(Debug, Clone, PartialEq)]
pub struct SyntheticHull {
    /// Forward end of the waterline \[m\] (> 0).
    pub x_bow_m: f64,
    /// Transom position \[m\] (< 0).
    pub x_transom_m: f64,
    /// Maximum demihull waterline breadth \[m\].
    pub demihull_breadth_m: f64,
    /// Transom breadth as a fraction of the maximum (0 = pointed stern).
    pub transom_breadth_fraction: f64,
    /// Number of demihulls (2 for a catamaran).
    pub n_hulls: f64,
    /// Draught \[m\].
    pub draught_m: f64,
    /// Section damping ratio ζ of the rational radiation model.
    pub zeta: f64,
    /// Kernel strength c_κ (b at ω_x equals c_κ ω_x a∞).
    pub c_kappa: f64,
    /// Density \[kg/m³\].
    pub rho_kg_m3: f64,
    /// Gravity \[m/s²\].
    pub g_m_s2: f64,
    /// Mass as a fraction of ρ × (waterplane area × draught).
    pub block: f64,
    /// Radius of gyration in pitch as a fraction of the length.
    pub kyy_over_l: f64,
    /// Breadth distribution.
    pub shape: HullShape,
    /// If set, every section uses this ω_x \[rad/s\] instead of √(2g/b_h): then every strip
    /// integral is an exact second-order kernel (used to test the speed maps to round-off).
    pub section_omega_rad_s: Option<f64>,
}

/// Breadth distribution of the analytic hull.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum HullShape {
    /// Widest at 35 % of the length from the transom, parabolic to a point at the bow, a
    /// transom of `transom_breadth_fraction` × the maximum.
    Transom,
    /// Fore-aft symmetric parabola about the midpoint (zero 35 couplings when the midpoint is
    /// the origin; pointed ends, no transom terms).
    Symmetric,
}

impl Default for SyntheticHull {
    /// A 40 m-class catamaran-like hull with a wide transom.
    fn default() -> Self {
        Self {
            x_bow_m: 21.0,
            x_transom_m: -19.0,
            demihull_breadth_m: 3.0,
            transom_breadth_fraction: 0.7,
            n_hulls: 2.0,
            draught_m: 1.5,
            zeta: 0.6,
            c_kappa: 0.5,
            rho_kg_m3: 1025.0,
            g_m_s2: 9.81,
            block: 0.5,
            kyy_over_l: 0.26,
            shape: HullShape::Transom,
            section_omega_rad_s: None,
        }
    }
}

/// Gauss-Legendre nodes and weights on [-1, 1] (Newton on P_n), n points.
fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
    let mut out = Vec::with_capacity(n);
    for i in 0..n {
        let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 1.0;
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0, x);
            for k in 2..=n {
                let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
                p0 = p1;
                p1 = p2;
            }
            dp = n as f64 * (x * p1 - p0) / (x * x - 1.0);
            let dx = p1 / dp;
            x -= dx;
            if dx.abs() < 1e-15 {
                break;
            }
        }
        out.push((x, 2.0 / ((1.0 - x * x) * dp * dp)));
    }
    out
}

/// One section of the analytic hull.
#[derive(Debug, Clone, Copy)]
struct Section {
    x: f64,
    w: f64,
    breadth: f64,
    a_inf: f64,
    omega_x: f64,
    kappa: f64,
}

impl SyntheticHull {
    /// Length between transom and bow \[m\].
    pub fn length_m(&self) -> f64 {
        self.x_bow_m - self.x_transom_m
    }

    /// Demihull breadth at x (see [`HullShape`]).
    pub fn breadth_at(&self, x: f64) -> f64 {
        let xi = (x - self.x_transom_m) / self.length_m(); // 0 at transom, 1 at bow
        if self.shape == HullShape::Symmetric {
            return self.demihull_breadth_m * (1.0 - (2.0 * xi - 1.0).powi(2)).max(0.0);
        }
        let f = self.transom_breadth_fraction;
        // 1 at xi = 0.35, f at xi = 0, 0 at xi = 1 (piecewise smooth).
        let v = if xi < 0.35 {
            f + (1.0 - f) * (1.0 - ((0.35 - xi) / 0.35).powi(2))
        } else {
            1.0 - ((xi - 0.35) / 0.65).powi(2)
        };
        self.demihull_breadth_m * v.max(0.0)
    }

    fn section(&self, x: f64, w: f64) -> Section {
        let bh = self.breadth_at(x).max(1e-3 * self.demihull_breadth_m);
        let a_inf = self.rho_kg_m3 * std::f64::consts::PI / 8.0 * bh * bh * self.n_hulls;
        let omega_x = self
            .section_omega_rad_s
            .unwrap_or_else(|| (2.0 * self.g_m_s2 / bh).sqrt().min(12.0));
        let kappa = 2.0 * self.zeta * self.c_kappa * omega_x * omega_x * a_inf;
        Section {
            x,
            w,
            breadth: self.breadth_at(x) * self.n_hulls,
            a_inf,
            omega_x,
            kappa,
        }
    }

    fn sections(&self) -> Vec<Section> {
        let half = 0.5 * self.length_m();
        let mid = 0.5 * (self.x_bow_m + self.x_transom_m);
        gauss_legendre(48)
            .into_iter()
            .map(|(t, w)| self.section(mid + half * t, half * w))
            .collect()
    }

    /// Zero-speed strip integrals at ω (exact for the model, Gauss-Legendre in x).
    pub fn strip_integrals(&self, omega: f64) -> StripIntegrals {
        let sections = self.sections();
        let x: Vec<f64> = sections.iter().map(|s| s.x).collect();
        let w: Vec<f64> = sections.iter().map(|s| s.w).collect();
        let (a, b): (Vec<f64>, Vec<f64>) = sections
            .iter()
            .map(|s| Self::ab_zeta(s, omega, self.zeta))
            .unzip();
        let mut si = strip_integrals(omega, &x, &w, &a, &b);
        // The Gauss points do not include the transom: its values are set below, or zero.
        si.a_transom = 0.0;
        si.b_transom = 0.0;
        if self.transom_breadth_fraction > 0.0 && self.shape == HullShape::Transom {
            let t = self.section(self.x_transom_m, 0.0);
            let (a, b) = Self::ab_zeta(&t, omega, self.zeta);
            si.a_transom = a;
            si.b_transom = b;
        }
        si
    }

    /// Sectional (a, b) of the rational model at ω.
    fn ab_zeta(s: &Section, omega: f64, zeta: f64) -> (f64, f64) {
        let sc = Complex64::new(0.0, omega);
        let c = s.a_inf + s.kappa / (sc * sc + 2.0 * zeta * s.omega_x * sc + s.omega_x * s.omega_x);
        (c.re, -c.im * omega)
    }

    /// The zero-speed strip operators (c0, c1, c2) = ∫ x^k c(x, s) dx at a complex s, where
    /// c(x, s) = a∞(x) + κ(x)/(s² + 2ζω_x s + ω_x²) (so c(x, iω) = a − ib/ω): the analytic
    /// continuation used for exact free-decay roots s²(M + c0(s)) + C = 0.
    pub fn strip_operators(&self, s: Complex64) -> [Complex64; 3] {
        let mut c = [Complex64::new(0.0, 0.0); 3];
        for sec in self.sections() {
            let v = sec.a_inf
                + sec.kappa
                    / (s * s + 2.0 * self.zeta * sec.omega_x * s + sec.omega_x * sec.omega_x);
            c[0] += sec.w * v;
            c[1] += sec.w * sec.x * v;
            c[2] += sec.w * sec.x * sec.x * v;
        }
        c
    }

    /// Restoring (C33, C35, C55) = ρg (∫b, −∫x b, ∫x² b) with b the total waterline breadth.
    pub fn restoring(&self) -> (f64, f64, f64) {
        let rg = self.rho_kg_m3 * self.g_m_s2;
        let mut c = (0.0, 0.0, 0.0);
        for s in self.sections() {
            c.0 += rg * s.w * s.breadth;
            c.1 -= rg * s.w * s.x * s.breadth;
            c.2 += rg * s.w * s.x * s.x * s.breadth;
        }
        c
    }

    /// Mass \[kg\] and pitch inertia about the origin \[kg·m²\].
    pub fn mass(&self) -> (f64, f64) {
        let area: f64 = self.sections().iter().map(|s| s.w * s.breadth).sum();
        let m = self.rho_kg_m3 * area * self.draught_m * self.block;
        let r = self.kyy_over_l * self.length_m();
        (m, m * r * r)
    }

    /// Froude-Krylov excitation per unit wave amplitude at absolute frequency ω, heading β:
    /// F3 = ρg ∫ b(x) e^{−kT/2} e^{−ikx cos β} dx, F5 = −∫ x (…) dx.
    pub fn excitation(&self, omega: f64, heading_rad: f64) -> (Complex64, Complex64) {
        let k = omega * omega / self.g_m_s2;
        let rg = self.rho_kg_m3 * self.g_m_s2;
        let depth = (-0.5 * k * self.draught_m).exp();
        let mut f3 = Complex64::new(0.0, 0.0);
        let mut f5 = Complex64::new(0.0, 0.0);
        for s in self.sections() {
            let ph = Complex64::from_polar(1.0, -k * s.x * heading_rad.cos());
            let f = rg * s.w * s.breadth * depth * ph;
            f3 += f;
            f5 -= s.x * f;
        }
        (f3, f5)
    }

    /// Infinite-frequency strip integrals `[∫a∞, ∫x a∞, ∫x² a∞]` and the transom section's a∞
    /// (0 for a pointed stern) of the rational section model.
    pub fn infinite_frequency_added_mass(&self) -> ([f64; 3], f64) {
        let mut a = [0.0; 3];
        for s in self.sections() {
            a[0] += s.w * s.a_inf;
            a[1] += s.w * s.x * s.a_inf;
            a[2] += s.w * s.x * s.x * s.a_inf;
        }
        let transom = if self.transom_breadth_fraction > 0.0 && self.shape == HullShape::Transom {
            self.section(self.x_transom_m, 0.0).a_inf
        } else {
            0.0
        };
        (a, transom)
    }

    /// [`database`](Self::database) in the form a speed-dependent provider writes
    /// ([`HydroDatabase::to_at_speed`]): STF coefficients at `u_mps` on the
    /// `radiation_omega_rad_s` grid as `radiation_at_speed`, no zero-speed `radiation`, and
    /// the exact STF limits `a_infinite_at_speed = [A⁰∞, −A¹∞, −A¹∞, A²∞]` and
    /// `b_infinite_at_speed = [U a_A∞, U A⁰∞ − U x_A a_A∞, −U A⁰∞ − U x_A a_A∞, U x_A² a_A∞]`
    /// (STF Table 1 as ω → ∞, where b → 0 and a → a∞).
    pub fn database_at_speed(
        &self,
        u_mps: f64,
        heading_rad: f64,
        omega_rad_s: &[f64],
        radiation_omega_rad_s: &[f64],
    ) -> HydroDatabase {
        let mut db = self
            .database(u_mps, heading_rad, omega_rad_s, radiation_omega_rad_s)
            .to_at_speed();
        let (a, aa) = self.infinite_frequency_added_mass();
        let (u, xa) = (u_mps, self.x_transom_m);
        db.a_infinite_at_speed = Some([a[0], -a[1], -a[1], a[2]]);
        db.b_infinite_at_speed = Some([
            u * aa,
            u * a[0] - u * xa * aa,
            -u * a[0] - u * xa * aa,
            u * xa * xa * aa,
        ]);
        db
    }

    /// The full database at speed `u_mps` and heading `heading_rad` on the wave grid
    /// `omega_rad_s`, with the radiation (fit) grid `radiation_omega_rad_s` (increasing).
    /// Panics never; coefficients are evaluated at |ω_e| (which must not be 0 on the grid).
    pub fn database(
        &self,
        u_mps: f64,
        heading_rad: f64,
        omega_rad_s: &[f64],
        radiation_omega_rad_s: &[f64],
    ) -> HydroDatabase {
        let (c33, c35, c55) = self.restoring();
        let (m, i55) = self.mass();
        let mut db = HydroDatabase {
            format_version: DATABASE_FORMAT_VERSION,
            conventions: CONVENTIONS.to_string(),
            vessel: "synthetic analytic hull".into(),
            rho_kg_m3: self.rho_kg_m3,
            g_m_s2: self.g_m_s2,
            speed_mps: u_mps,
            heading_rad,
            length_m: self.length_m(),
            mass_kg: m,
            i55_kg_m2: i55,
            x_transom_m: self.x_transom_m,
            c33,
            c35,
            c53: c35,
            c55,
            omega_rad_s: vec![],
            omega_e_rad_s: vec![],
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
            radiation: radiation_omega_rad_s
                .iter()
                .map(|&w| self.strip_integrals(w))
                .collect(),
            a_infinite: None,
            a_infinite_transom: None,
            radiation_at_speed: vec![],
            a_infinite_at_speed: None,
            b_infinite_at_speed: None,
            warnings: vec![],
            method: None,
            method_reason: None,
            warning_summary: vec![],
        };
        for &w in omega_rad_s {
            let k = w * w / self.g_m_s2;
            let we = w - k * u_mps * heading_rad.cos();
            let si = self.strip_integrals(we.abs());
            let c = stf_coefficients(&si, u_mps, self.x_transom_m);
            let (f3, f5) = self.excitation(w, heading_rad);
            db.omega_rad_s.push(w);
            db.omega_e_rad_s.push(we);
            db.push_coefficients(&c);
            db.f3.push(f3);
            db.f5.push(f5);
        }
        db
    }
}
