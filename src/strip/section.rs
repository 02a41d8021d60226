//! # Frank close-fit section solver (heave radiation, beam-sea diffraction check)
//!
//! W. Frank, "Oscillation of cylinders in or below the free surface of deep fluids", NSRDC
//! Report 2375 (1967); hydro.md §2.1-2.3. Internally the harmonic factor is **e^{−iωt}**
//! (the Green function's); everything returned to callers is either real (a33, b33) or
//! converted to the crate's **e^{+iωt}** by complex conjugation (documented per item).
//!
//! Method: constant source strength σ on each straight panel, collocation at panel midpoints,
//! `σ(p)/2 + (1/2π) ∫ σ ∂G/∂n_p dl = V_n(p)` (n out of the body into the fluid; the self term
//! +1/2 is set exactly). The free-surface Green function is [`super::green`]. All contours of
//! a group are solved in one system (hull interaction); with `interaction = false` each
//! contour is its own group and the results are summed.
//!
//! Irregular frequencies (hydro.md §2.2) are removed with an interior lid (Ohmatsu 1975):
//! source panels on z = 0 between the waterline ends of every contour, with the condition that
//! the interior vertical velocity vanishes there, `∂φ/∂z(0⁻) = ν φ − σ_lid = 0` (on z = 0 every
//! source's `G_z = νG` except the lid panel's own jump `−σ`). The interior problem then has a
//! Dirichlet condition on the contour and a Neumann condition on the lid, with no eigenvalues.
//!
//! Every solve runs two checks and flags failures ([`SolveFlag`]):
//! - energy: pressure damping `b33 = −ρω Im ∫ψ3 n_z dl` against the far-field damping
//!   `(ρω/2)(|H+|² + |H−|²)`, `H± = ∫σ e^{νζ} e^{∓iνη} dl`;
//! - Haskind: the direct beam-sea (β = +90°) Froude-Krylov + diffraction heave force
//!   `−iωρ ∫(φ0 + φD) n_z dl` against the 2-D Haskind force `−ρ g H−` (Green's second
//!   identity between ψ3 and the incident wave, closed at y = ±∞);
//! - excitation: the same direct force against the near-field Haskind form
//!   `f_FK + ρgk∫ψ3(n_z + i n_y)e^{kz+iky}dl` of [`HeaveSolution::excitation`], the form the
//!   strip-theory database uses. The far-field H− converges slowly (first order, large
//!   constant at short waves: Wigley III sections at 16 panels per side fail the 1 % Haskind
//!   check from ω ≈ 6 rad/s, up to 2.7 % at 8 rad/s, while the near-field form agrees with
//!   the scattering solve within 0.8 % there), so this is the check of the values used.

use super::contour::{signed_area, validate_contours, Contour};
use super::green::{
    cexp, exp_linear_integral, panel_log_integrals, remainder_from, remainder_taylor_from,
    wave_values, QuadPoint, TaylorPanel, WaveValues, GAUSS2, GAUSS4,
};
use super::linalg::Lu;
use super::StripError;
use num_complex::Complex64;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;
use std::sync::Arc;

/// Options of the section solver.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SectionOptions {
    /// Interior Ohmatsu lid against irregular frequencies (default on; switch off only to
    /// demonstrate the spurious spikes).
    pub lid: bool,
    /// Solve all contours together, with hydrodynamic interaction (default on). Off: every
    /// contour is solved alone and the coefficients and forces are summed (n × demihull).
    pub interaction: bool,
    /// Lid panels per contour; `None` chooses half the waterline breadth over the mean panel
    /// length of the contour (at least 2): a finer lid does not make the solution more
    /// accurate (the lid's error is set by the body panels), it only costs time.
    pub lid_panels: Option<usize>,
    /// Relative tolerance of the energy, Haskind and excitation checks (default 0.01).
    pub check_tolerance: f64,
}

impl Default for SectionOptions {
    fn default() -> Self {
        Self {
            lid: true,
            interaction: true,
            lid_panels: None,
            check_tolerance: 0.01,
        }
    }
}

/// A failed self-check of one solve. A flagged frequency must not be used silently.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "check", rename_all = "snake_case")]
pub enum SolveFlag {
    /// Pressure damping and far-field damping disagree (typical of an irregular frequency).
    EnergyMismatch {
        /// The residual, see [`HeaveSolution::energy_residual`].
        residual: f64,
    },
    /// The direct beam-sea heave force and the 2-D Haskind force disagree.
    HaskindMismatch {
        /// The residual, see [`HeaveSolution::haskind_residual`].
        residual: f64,
    },
    /// The direct beam-sea heave force and the near-field (ψ3) excitation that strip theory
    /// uses disagree.
    ExcitationMismatch {
        /// The residual, see [`HeaveSolution::excitation_residual`].
        residual: f64,
    },
}

/// Sectional heave wave excitation per unit length and unit wave amplitude [N/m²], in the
/// crate's **e^{+iωt}** convention: the force is `Re{(froude_krylov + diffraction) ζa e^{iωt}}`
/// for the incident elevation `ζa cos(ω0 t − k(x cos β + y sin β))` evaluated at x = 0
/// (the strip-theory caller multiplies by `e^{−ik x cos β}`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SectionExcitation {
    /// Froude-Krylov part `−ρ g ∫ n_z e^{kz − iky sin β} dl` [N/m²].
    pub froude_krylov: Complex64,
    /// Diffraction part in Haskind form (STF 1970), with ψ3 at the solve frequency [N/m²].
    pub diffraction: Complex64,
}

impl SectionExcitation {
    /// Froude-Krylov + diffraction [N/m²].
    pub fn total(&self) -> Complex64 {
        self.froude_krylov + self.diffraction
    }
}

/// One panel of a group.
#[derive(Debug, Clone, Copy)]
struct Panel {
    a: [f64; 2],
    mid: [f64; 2],
    /// Unit tangent from `a` to the other end.
    t: [f64; 2],
    /// Unit normal out of the body into the fluid (lid: +z, unused).
    n: [f64; 2],
    len: f64,
}

/// Contours solved together, with all frequency-independent data.
///
/// When the panel set is mirror-symmetric about y = 0 (a symmetric monohull section, or a
/// catamaran pair), only the representative panels (midpoint y ≥ 0) carry unknowns and
/// rows: heave radiation is symmetric, and the heave force of the beam-sea check only sees
/// the symmetric part of the scattering problem.
#[derive(Debug)]
struct Group {
    panels: Vec<Panel>,
    /// Body panels first, then lid panels.
    n_body: usize,
    /// Panel indices of the rows/unknowns (all panels, or the representatives).
    rows: Vec<usize>,
    /// For every panel: its column in the reduced system.
    col_of: Vec<usize>,
    /// For every panel: its mirror image (itself when not symmetric or self-mirrored).
    mirror: Vec<usize>,
    /// Per pair (row r, panel j; index r·n + j): ∫_j ln r dl and ∫_j ln r1 dl at p_i.
    log_r: Vec<f64>,
    log_r1: Vec<f64>,
    /// n_i · ∫_j ∇ ln r dl and n_i · ∫_j ∇ ln r1 dl (self: principal value).
    dn_log_r: Vec<f64>,
    dn_log_r1: Vec<f64>,
    /// Quadrature points per pair: a 4-point Gauss rule, followed for distant panels (beyond 3
    /// panel lengths from the field point's image) by a 2-point rule, used when
    /// 0.25 ≤ ν L < 0.5; `gauss_start` has rows·n + 1 offsets.
    gauss: Vec<QuadPoint>,
    gauss_start: Vec<usize>,
    /// Per pair: the one-point Taylor rule of a distant panel (used when ν L < 0.25), when the
    /// panel does not straddle the field point's y.
    taylor: Vec<Option<TaylorPanel>>,
    /// Per pair: an earlier pair (smaller index) whose Taylor midpoint evaluation is the same
    /// point pair seen from the other side, or `usize::MAX`. `W` depends on the two points
    /// only through `w = ν(z + ζ + i|y − η|)`, symmetric in them: the pair (i, j) shares with
    /// (j, i) and, in a mirror-symmetric group, (i, mirror j) with (j, mirror i).
    taylor_partner: Vec<usize>,
}

/// Frequency-independent part of the section solver for a set of contours: geometry,
/// panels, lids and the Rankine (`ln r`, `ln r1`) panel integrals. Build once per section,
/// then call [`SectionSolver::solve`] per frequency. `Send + Sync`; `solve` takes `&self`,
/// so stations and frequencies can be solved in parallel.
#[derive(Debug, Clone)]
pub struct SectionSolver {
    groups: Arc<Vec<Group>>,
    /// Body panels of all groups, in group order (for the excitation integrals).
    body: Arc<Vec<Panel>>,
    opts: SectionOptions,
    area_m2: f64,
    breadth_m: f64,
}

/// Result of one heave solve at one frequency, for the whole section (all contours).
#[derive(Debug, Clone)]
pub struct HeaveSolution {
    /// Radian frequency of the solve [rad/s] (the encounter frequency in strip theory).
    pub omega_rad_s: f64,
    /// Water density used [kg/m³].
    pub rho_kg_m3: f64,
    /// Gravity used [m/s²].
    pub g_m_s2: f64,
    /// Heave added mass per unit length [kg/m].
    pub a33: f64,
    /// Heave damping per unit length from the body pressure [kg/(m·s)].
    pub b33: f64,
    /// Heave damping per unit length from the radiated wave energy [kg/(m·s)].
    pub b33_far_field: f64,
    /// `|b33 − b33_far_field| / max(|b33|, b33_far_field, 0.01 ρ ω A)`, A = submerged area.
    pub energy_residual: f64,
    /// Direct beam-sea (β = +90°, e^{+iωt}) heave force per unit length and wave amplitude,
    /// Froude-Krylov + diffraction from a scattering solve [N/m²].
    pub beam_force_direct: Complex64,
    /// The same force from the 2-D Haskind relation, conj(−ρ g H−) [N/m²].
    pub beam_force_haskind: Complex64,
    /// `|direct − haskind| / max(|direct|, |haskind|, 0.01 ρ g B)`, B = total waterline breadth.
    /// The far-field amplitude H− converges to first order in the panel length with a large
    /// constant at short waves, so this residual is mainly a measure of H−, which only the
    /// energy check's far-field damping uses.
    pub haskind_residual: f64,
    /// The same beam-sea force from the near-field Haskind relation strip theory uses,
    /// [`HeaveSolution::excitation`] at β = +90° and ω0 = ω (Froude-Krylov + ρgk∫ψ3(...)dl)
    /// [N/m²].
    pub beam_force_near_field: Complex64,
    /// `|direct − near_field| / max(|direct|, |near_field|, 0.01 ρ g B)`: the check of the
    /// excitation the strip-theory database uses against an independent boundary-value
    /// problem (the scattering solve).
    pub excitation_residual: f64,
    /// Failed checks (empty when every residual is within `check_tolerance`).
    pub flags: Vec<SolveFlag>,
    body: Arc<Vec<Panel>>,
    /// ψ3 per body panel (per unit heave velocity, internal e^{−iωt}).
    psi3: Vec<Complex64>,
}

impl HeaveSolution {
    /// True when no check failed.
    pub fn is_ok(&self) -> bool {
        self.flags.is_empty()
    }

    /// Sectional heave excitation per unit length per unit wave amplitude, e^{+iωt}, for an
    /// incident deep-water wave of absolute frequency `omega0_rad_s` (k = ω0²/g) and heading
    /// `beta_rad` (π = head seas; the wave travels along (cos β, sin β)). Each panel carries
    /// its own `e^{−iky sin β}` phase (so the two demihulls of a catamaran differ); the
    /// longitudinal factor `e^{−ikx cos β}` is **not** included. ψ3 is the one of this solve
    /// (the encounter frequency in strip theory).
    ///
    /// Internally (e^{−iωt}, n out of the body; hydro.md §1.4):
    /// `f_FK = −ρg ∫ n_z e^{kz + iky sin β} dl`, `f_D = ρgk ∫ ψ3 (n_z + i n_y sin β)
    /// e^{kz + iky sin β} dl`; both are returned complex-conjugated.
    ///
    /// At forward speed: `diffraction` keeps this zero-speed normalisation ρ g k = ρ ω0². The
    /// STF 1970 sectional diffraction force (their `h3`, the U ∂x part of the pressure going
    /// into the transom term) is ρ ω0 ω ∫ψ3(...) dl, i.e. `diffraction × ω/ω0`.
    pub fn excitation(&self, omega0_rad_s: f64, beta_rad: f64) -> SectionExcitation {
        let k = omega0_rad_s * omega0_rad_s / self.g_m_s2;
        let sb = beta_rad.sin();
        let mut fk = Complex64::new(0.0, 0.0);
        let mut fd = Complex64::new(0.0, 0.0);
        for (p, &psi) in self.body.iter().zip(&self.psi3) {
            let c0 = Complex64::new(k * p.a[1], k * p.a[0] * sb);
            let c1 = Complex64::new(k * p.t[1], k * p.t[0] * sb);
            let e = exp_linear_integral(c0, c1, p.len);
            fk += p.n[1] * e;
            fd += psi * Complex64::new(p.n[1], p.n[0] * sb) * e;
        }
        let rg = self.rho_kg_m3 * self.g_m_s2;
        SectionExcitation {
            froude_krylov: (-rg * fk).conj(),
            diffraction: (rg * k * fd).conj(),
        }
    }

    /// Heave radiation potential ψ3 per unit heave velocity at each body panel midpoint, in
    /// the crate's e^{+iωt} convention, with the midpoints `(y, z)` \[m\] (panels of all
    /// contours in order).
    pub fn psi3(&self) -> Vec<([f64; 2], Complex64)> {
        self.body
            .iter()
            .zip(&self.psi3)
            .map(|(p, v)| (p.mid, v.conj()))
            .collect()
    }
}

impl SectionSolver {
    /// Validate the contours and precompute everything that does not depend on frequency.
    pub fn new(contours: &[Contour], opts: &SectionOptions) -> Result<Self, StripError> {
        validate_contours(contours)?;
        if !(opts.check_tolerance.is_finite() && opts.check_tolerance > 0.0) {
            return Err(StripError::InvalidParameter {
                name: "check_tolerance",
                value: opts.check_tolerance,
                expected: "a finite number > 0",
            });
        }
        if opts.lid_panels == Some(0) {
            return Err(StripError::InvalidParameter {
                name: "lid_panels",
                value: 0.0,
                expected: "at least 1",
            });
        }
        let sets: Vec<Vec<&Contour>> = if opts.interaction {
            vec![contours.iter().collect()]
        } else {
            contours.iter().map(|c| vec![c]).collect()
        };
        let groups: Vec<Group> = sets.iter().map(|s| Group::new(s, opts)).collect();
        let body = groups
            .iter()
            .flat_map(|g| g.panels[..g.n_body].iter().copied())
            .collect();
        Ok(Self {
            groups: Arc::new(groups),
            body: Arc::new(body),
            opts: *opts,
            area_m2: contours.iter().map(Contour::area).sum(),
            breadth_m: contours.iter().map(Contour::waterline_breadth).sum(),
        })
    }

    /// The options this solver was built with.
    pub fn options(&self) -> &SectionOptions {
        &self.opts
    }

    /// Total submerged area of the contours \[m²\].
    pub fn area_m2(&self) -> f64 {
        self.area_m2
    }

    /// Total waterline breadth of the contours \[m\].
    pub fn waterline_breadth_m(&self) -> f64 {
        self.breadth_m
    }

    /// Number of unknowns (body + lid panels) of the largest group.
    pub fn unknowns(&self) -> usize {
        self.groups
            .iter()
            .map(|g| g.panels.len())
            .max()
            .unwrap_or(0)
    }

    /// Infinite-frequency heave added mass per unit length [kg/m]: the same panels with the
    /// rigid-free-surface limit `G = ln r − ln r1` (φ = 0 on z = 0; no lid needed, no
    /// irregular frequencies).
    pub fn a33_infinite(&self, rho_kg_m3: f64) -> Result<f64, StripError> {
        let mut total = 0.0;
        for g in self.groups.iter() {
            total += g.a33_infinite(rho_kg_m3)?;
        }
        Ok(total)
    }

    /// Solve heave radiation (and the beam-sea scattering check) at `omega_rad_s` > 0.
    pub fn solve(
        &self,
        omega_rad_s: f64,
        rho_kg_m3: f64,
        g_m_s2: f64,
    ) -> Result<HeaveSolution, StripError> {
        if !(omega_rad_s.is_finite() && omega_rad_s > 0.0) {
            return Err(StripError::InvalidFrequency { omega_rad_s });
        }
        for (name, v) in [("rho_kg_m3", rho_kg_m3), ("g_m_s2", g_m_s2)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(StripError::InvalidParameter {
                    name,
                    value: v,
                    expected: "a finite number > 0",
                });
            }
        }
        let omega = omega_rad_s;
        let nu = omega * omega / g_m_s2;
        let mut x = Complex64::new(0.0, 0.0);
        let mut h_sq = 0.0;
        let mut direct = Complex64::new(0.0, 0.0);
        let mut haskind = Complex64::new(0.0, 0.0);
        let mut psi3 = Vec::with_capacity(self.body.len());
        for grp in self.groups.iter() {
            let r = grp.solve(omega, nu, g_m_s2)?;
            x += r.x;
            h_sq += r.h_plus.norm_sqr() + r.h_minus.norm_sqr();
            direct += -Complex64::i() * omega * rho_kg_m3 * r.phi_nz;
            haskind += -rho_kg_m3 * g_m_s2 * r.h_minus;
            psi3.extend(r.psi3);
        }
        let a33 = -rho_kg_m3 * x.re;
        let b33 = -rho_kg_m3 * omega * x.im;
        let b33_far_field = 0.5 * rho_kg_m3 * omega * h_sq;
        let e_scale = b33
            .abs()
            .max(b33_far_field)
            .max(0.01 * rho_kg_m3 * omega * self.area_m2);
        let energy_residual = (b33 - b33_far_field).abs() / e_scale;
        let h_scale = direct
            .norm()
            .max(haskind.norm())
            .max(0.01 * rho_kg_m3 * g_m_s2 * self.breadth_m);
        let haskind_residual = (direct - haskind).norm() / h_scale;
        let mut flags = Vec::new();
        // NaN residuals count as failures.
        if energy_residual.is_nan() || energy_residual > self.opts.check_tolerance {
            flags.push(SolveFlag::EnergyMismatch {
                residual: energy_residual,
            });
        }
        if haskind_residual.is_nan() || haskind_residual > self.opts.check_tolerance {
            flags.push(SolveFlag::HaskindMismatch {
                residual: haskind_residual,
            });
        }
        let mut sol = HeaveSolution {
            omega_rad_s,
            rho_kg_m3,
            g_m_s2,
            a33,
            b33,
            b33_far_field,
            energy_residual,
            beam_force_direct: direct.conj(),
            beam_force_haskind: haskind.conj(),
            haskind_residual,
            beam_force_near_field: Complex64::new(0.0, 0.0),
            excitation_residual: 0.0,
            flags,
            body: Arc::clone(&self.body),
            psi3,
        };
        let near = sol.excitation(omega, 0.5 * PI).total();
        let x_scale = sol
            .beam_force_direct
            .norm()
            .max(near.norm())
            .max(0.01 * rho_kg_m3 * g_m_s2 * self.breadth_m);
        let excitation_residual = (sol.beam_force_direct - near).norm() / x_scale;
        if excitation_residual.is_nan() || excitation_residual > self.opts.check_tolerance {
            sol.flags.push(SolveFlag::ExcitationMismatch {
                residual: excitation_residual,
            });
        }
        sol.beam_force_near_field = near;
        sol.excitation_residual = excitation_residual;
        Ok(sol)
    }

    /// [`SectionSolver::solve`] at several frequencies, in parallel (rayon); results in the
    /// order of `omegas_rad_s`.
    pub fn solve_all(
        &self,
        omegas_rad_s: &[f64],
        rho_kg_m3: f64,
        g_m_s2: f64,
    ) -> Result<Vec<HeaveSolution>, StripError> {
        omegas_rad_s
            .par_iter()
            .map(|&w| self.solve(w, rho_kg_m3, g_m_s2))
            .collect()
    }
}

/// Solve heave radiation for `contours` at one frequency: a one-shot
/// [`SectionSolver::new`] + [`SectionSolver::solve`] (build the solver once when solving
/// many frequencies).
pub fn solve_heave(
    contours: &[Contour],
    omega_rad_s: f64,
    rho_kg_m3: f64,
    g_m_s2: f64,
    opts: &SectionOptions,
) -> Result<HeaveSolution, StripError> {
    SectionSolver::new(contours, opts)?.solve(omega_rad_s, rho_kg_m3, g_m_s2)
}

/// The quadrature rule of one panel pair at one frequency.
enum Rule<'a> {
    /// One evaluation at the midpoint with the curvature correction (distant, short panel),
    /// with the index of its [`WaveValues`].
    Taylor(&'a TaylorPanel, usize),
    /// Gauss points (4, or 2 for a distant panel with ν L < 0.5), with the index of the
    /// first point's [`WaveValues`].
    Gauss(&'a [QuadPoint], usize),
}

/// Per-group results of one frequency (internal convention e^{−iωt}).
struct GroupResult {
    /// X = ∫ψ3 n_z dl.
    x: Complex64,
    h_plus: Complex64,
    h_minus: Complex64,
    /// ∫(φ0 + φD) n_z dl for the beam-sea wave of unit amplitude.
    phi_nz: Complex64,
    psi3: Vec<Complex64>,
}

fn make_panel(a: [f64; 2], b: [f64; 2], ccw: bool) -> Panel {
    let (dy, dz) = (b[0] - a[0], b[1] - a[1]);
    let len = (dy * dy + dz * dz).sqrt();
    let t = [dy / len, dz / len];
    // Counter-clockwise polygon: outward normal to the right of travel.
    let n = if ccw { [t[1], -t[0]] } else { [-t[1], t[0]] };
    Panel {
        a,
        mid: [0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])],
        t,
        n,
        len,
    }
}

impl Group {
    fn new(contours: &[&Contour], opts: &SectionOptions) -> Group {
        let mut panels = Vec::new();
        let mut size: f64 = 0.0;
        for c in contours {
            size = size.max(c.size());
            let ccw = signed_area(&c.points) > 0.0;
            for w in c.points.windows(2) {
                panels.push(make_panel(w[0], w[1], ccw));
            }
        }
        let n_body = panels.len();
        if opts.lid {
            for c in contours {
                let mean_len: f64 = c
                    .points
                    .windows(2)
                    .map(|w| ((w[1][0] - w[0][0]).powi(2) + (w[1][1] - w[0][1]).powi(2)).sqrt())
                    .sum::<f64>()
                    / c.panels() as f64;
                let (y0, y1) = c.waterline_ends();
                let m = opts.lid_panels.unwrap_or_else(|| {
                    (0.5 * (y1 - y0).abs() / mean_len).round().max(2.0) as usize
                });
                for k in 0..m {
                    let ya = y0 + (y1 - y0) * k as f64 / m as f64;
                    let yb = y0 + (y1 - y0) * (k + 1) as f64 / m as f64;
                    let mut p = make_panel([ya, 0.0], [yb, 0.0], true);
                    p.n = [0.0, 1.0];
                    panels.push(p);
                }
            }
        }
        let n = panels.len();
        // Mirror images about the centre line y = c of the group (c = 0 for a symmetric
        // catamaran pair, the demihull's own centre line when it is solved alone).
        let (ymin, ymax) =
            panels[..n_body]
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                    let yb = p.a[0] + p.len * p.t[0];
                    (lo.min(p.a[0]).min(yb), hi.max(p.a[0]).max(yb))
                });
        let yc = 0.5 * (ymin + ymax);
        let tol = 1e-9 * size.max(f64::MIN_POSITIVE);
        let mut mirror: Vec<usize> = (0..n).collect();
        let mut symmetric = true;
        for i in 0..n {
            let p = &panels[i];
            let found = (0..n).find(|&j| {
                let q = &panels[j];
                (q.mid[0] - yc + p.mid[0] - yc).abs() <= tol
                    && (q.mid[1] - p.mid[1]).abs() <= tol
                    && (q.len - p.len).abs() <= tol
                    && ((i < n_body) == (j < n_body))
            });
            match found {
                Some(j) => mirror[i] = j,
                None => {
                    symmetric = false;
                    break;
                }
            }
        }
        if !symmetric {
            mirror = (0..n).collect();
        }
        let rows: Vec<usize> = (0..n)
            .filter(|&i| {
                let d = panels[i].mid[0] - yc;
                !symmetric || d > tol || (d >= -tol && mirror[i] >= i)
            })
            .collect();
        let mut col_of = vec![usize::MAX; n];
        for (r, &i) in rows.iter().enumerate() {
            col_of[i] = r;
        }
        for j in 0..n {
            if col_of[j] == usize::MAX {
                col_of[j] = col_of[mirror[j]];
            }
        }
        let nr = rows.len();
        let mut log_r = vec![0.0; nr * n];
        let mut log_r1 = vec![0.0; nr * n];
        let mut dn_log_r = vec![0.0; nr * n];
        let mut dn_log_r1 = vec![0.0; nr * n];
        let mut gauss = Vec::with_capacity(nr * n * 3);
        let mut gauss_start = Vec::with_capacity(nr * n + 1);
        let mut taylor = Vec::with_capacity(nr * n);
        for (r, &i) in rows.iter().enumerate() {
            let p = panels[i].mid;
            let ni = panels[i].n;
            for (j, q) in panels.iter().enumerate() {
                let b = [q.a[0] + q.len * q.t[0], q.a[1] + q.len * q.t[1]];
                let same = i == j;
                let lr = panel_log_integrals(p, q.a, b, same);
                // Image panel (η, −ζ); for a lid on z = 0 it is the panel itself.
                let on_image = same && i >= n_body;
                let lr1 = panel_log_integrals(p, [q.a[0], -q.a[1]], [b[0], -b[1]], on_image);
                let k = r * n + j;
                log_r[k] = lr.value;
                log_r1[k] = lr1.value;
                dn_log_r[k] = if same {
                    0.0
                } else {
                    ni[0] * lr.grad_y + ni[1] * lr.grad_z
                };
                dn_log_r1[k] = ni[0] * lr1.grad_y + ni[1] * lr1.grad_z;
                gauss_start.push(gauss.len());
                // 4-point rule always; panels far from the field point's image (beyond 3
                // panel lengths, with a margin so that exact ties on uniform panels all fall
                // on the same side) also get a 2-point rule, used when ν L < 0.5.
                let (dy, dz) = (p[0] - q.mid[0], p[1] + q.mid[1]);
                let d = (dy * dy + dz * dz).sqrt();
                let far = d > 3.0 * (1.0 + 1e-6) * q.len;
                let (y_a, y_b) = (p[0] - q.a[0], p[0] - b[0]);
                taylor.push(if far && y_a * y_b > 0.0 {
                    Some(TaylorPanel {
                        mid: QuadPoint::new(p[1] + q.mid[1], p[0] - q.mid[0], q.len),
                        dz_du: q.t[1],
                        dy_du: -q.t[0],
                    })
                } else {
                    None
                });
                let rules: &[&[(f64, f64)]] = if far { &[&GAUSS4, &GAUSS2] } else { &[&GAUSS4] };
                for rule in rules {
                    for &(xg, wg) in rule.iter() {
                        let u = 0.5 * (xg + 1.0) * q.len;
                        let (eta, zeta) = (q.a[0] + u * q.t[0], q.a[1] + u * q.t[1]);
                        gauss.push(QuadPoint::new(p[1] + zeta, p[0] - eta, 0.5 * wg * q.len));
                    }
                }
            }
        }
        gauss_start.push(gauss.len());
        let mut taylor_partner = vec![usize::MAX; nr * n];
        for (r, &i) in rows.iter().enumerate() {
            for j in 0..n {
                let k = r * n + j;
                let Some(tp) = &taylor[k] else { continue };
                // the partner pair: field point at j (or at the representative of j's mirror
                // image), source panel i (or i's mirror image)
                let (i2, j2) = if rows[col_of[j]] == j {
                    (j, i)
                } else {
                    (mirror[j], mirror[i])
                };
                let k2 = col_of[i2] * n + j2;
                if k2 >= k {
                    continue;
                }
                if let Some(tp2) = &taylor[k2] {
                    // the same point pair up to rounding (a mirror image is symmetric only to
                    // rounding of its coordinates)
                    let (a, b) = (&tp.mid, &tp2.mid);
                    let tol_pair = 1e-12 * size;
                    if (a.zz - b.zz).abs() <= tol_pair
                        && (a.dy.abs() - b.dy.abs()).abs() <= tol_pair
                    {
                        taylor_partner[k] = k2;
                    }
                }
            }
        }
        Group {
            panels,
            n_body,
            rows,
            col_of,
            mirror,
            log_r,
            log_r1,
            dn_log_r,
            dn_log_r1,
            gauss,
            gauss_start,
            taylor,
            taylor_partner,
        }
    }

    /// Body rows only (lid unused at infinite frequency). Rows are in panel order, body panels
    /// first, so the reduced columns of the body panels are the first `body_rows.len()`.
    fn a33_infinite(&self, rho: f64) -> Result<f64, StripError> {
        let n = self.panels.len();
        let body_rows: Vec<usize> = (0..self.rows.len())
            .filter(|&r| self.rows[r] < self.n_body)
            .collect();
        let nr = body_rows.len();
        let mut a = vec![Complex64::new(0.0, 0.0); nr * nr];
        for (ri, &r) in body_rows.iter().enumerate() {
            let i = self.rows[r];
            for j in 0..self.n_body {
                let k = r * n + j;
                let kij = (self.dn_log_r[k] - self.dn_log_r1[k]) / (2.0 * PI);
                a[ri * nr + self.col_of[j]] += kij;
            }
            a[ri * nr + self.col_of[i]] += 0.5;
        }
        let lu = Lu::new(a, nr).ok_or(StripError::Singular {
            omega_rad_s: f64::INFINITY,
        })?;
        let mut s: Vec<Complex64> = body_rows
            .iter()
            .map(|&r| Complex64::new(self.panels[self.rows[r]].n[1], 0.0))
            .collect();
        lu.solve(&mut s);
        let mut x = 0.0;
        for &r in &body_rows {
            let i = self.rows[r];
            let mut psi = 0.0;
            for j in 0..self.n_body {
                psi += (self.log_r[r * n + j] - self.log_r1[r * n + j]) * s[self.col_of[j]].re;
            }
            let weight = if self.mirror[i] != i { 2.0 } else { 1.0 };
            x += weight * psi / (2.0 * PI) * self.panels[i].n[1] * self.panels[i].len;
        }
        Ok(-rho * x)
    }

    fn solve(&self, omega: f64, nu: f64, g: f64) -> Result<GroupResult, StripError> {
        let n = self.panels.len();
        let nb = self.n_body;
        let nr = self.rows.len();
        let ln_nu = nu.ln();
        let inv2pi = 1.0 / (2.0 * PI);
        let zero = Complex64::new(0.0, 0.0);
        let mut a = vec![zero; nr * nr];
        // Potential influence on the body rows: ψ_i = Σ_c gpot[r, c] σ_c (reduced columns).
        let mut gpot = vec![zero; nr * nr];
        // First the quadrature rule of every pair and all E1 evaluations of the group in one
        // loop (independent, so they overlap in the pipeline; a Taylor pair whose mirror
        // partner was evaluated reuses its values), then the sums row by row.
        let mut rules: Vec<Rule> = Vec::with_capacity(nr * n);
        let mut pts: Vec<&QuadPoint> = Vec::with_capacity(3 * nr * n);
        let mut val_of = vec![usize::MAX; nr * n];
        for r in 0..nr {
            for j in 0..n {
                let k = r * n + j;
                let nu_len = nu * self.panels[j].len;
                match &self.taylor[k] {
                    Some(tp) if nu_len < 0.25 => {
                        let k2 = self.taylor_partner[k];
                        // the partner pair took its Taylor rule too (ν L of its panel < 0.25)
                        let shared = k2 != usize::MAX
                            && self.taylor[k2]
                                .as_ref()
                                .is_some_and(|t2| nu * t2.mid.weight < 0.25);
                        if shared {
                            rules.push(Rule::Taylor(tp, val_of[k2]));
                        } else {
                            val_of[k] = pts.len();
                            rules.push(Rule::Taylor(tp, pts.len()));
                            pts.push(&tp.mid);
                        }
                    }
                    _ => {
                        let (g0, g1) = (self.gauss_start[k], self.gauss_start[k + 1]);
                        let points = if g1 - g0 == 6 && nu_len < 0.5 {
                            &self.gauss[g0 + 4..g1]
                        } else {
                            &self.gauss[g0..g0 + 4]
                        };
                        rules.push(Rule::Gauss(points, pts.len()));
                        pts.extend(points.iter());
                    }
                }
            }
        }
        let vals: Vec<WaveValues> = pts.iter().map(|qp| wave_values(qp, nu, ln_nu)).collect();
        for (r, &i) in self.rows.iter().enumerate() {
            let pi = &self.panels[i];
            let body_row = i < nb;
            let arow = &mut a[r * nr..(r + 1) * nr];
            let grow = &mut gpot[r * nr..(r + 1) * nr];
            for (j, rl) in rules[r * n..(r + 1) * n].iter().enumerate() {
                let k = r * n + j;
                let mut sw = zero;
                let mut swy = zero;
                let mut swz = zero;
                match *rl {
                    Rule::Taylor(tp, v) => {
                        (sw, swy, swz) = remainder_taylor_from(tp, &vals[v], nu, ln_nu);
                    }
                    Rule::Gauss(points, v0) => {
                        for (gp, v) in points.iter().zip(&vals[v0..v0 + points.len()]) {
                            let (w, wy, wz) = remainder_from(gp, v, nu, ln_nu);
                            sw += gp.weight * w;
                            swy += gp.weight * wy;
                            swz += gp.weight * wz;
                        }
                    }
                }
                let gint = sw + (self.log_r[k] + self.log_r1[k]);
                let c = self.col_of[j];
                grow[c] += gint * inv2pi;
                if body_row {
                    let lj = self.panels[j].len;
                    let dwz = swz + 2.0 * nu * (lj * ln_nu + self.log_r1[k]);
                    let kij =
                        pi.n[0] * swy + pi.n[1] * dwz + (self.dn_log_r[k] + self.dn_log_r1[k]);
                    arow[c] += kij * inv2pi;
                } else {
                    arow[c] += nu * gint * inv2pi;
                }
            }
            let c = self.col_of[i];
            // Exact jumps: +σ/2 on the body (fluid side), −σ on a lid on z = 0.
            arow[c] += if body_row { 0.5 } else { -1.0 };
        }
        let lu = Lu::new(a, nr).ok_or(StripError::Singular { omega_rad_s: omega })?;
        // Radiation: V = n_z on the body, 0 on the lid.
        let mut sig: Vec<Complex64> = self
            .rows
            .iter()
            .map(|&i| Complex64::new(if i < nb { self.panels[i].n[1] } else { 0.0 }, 0.0))
            .collect();
        lu.solve(&mut sig);
        // Beam-sea scattering (β = +90°, k = ν), e^{−iωt}: φ0 = −(ig/ω) e^{νz + iνy};
        // V = −∂φ0/∂n = (ig/ω) ν (n_z + i n_y) e^{νz + iνy}; with symmetry its symmetric part.
        let i_unit = Complex64::i();
        let v_d = |i: usize| -> Complex64 {
            let p = &self.panels[i];
            let e = cexp(Complex64::new(nu * p.mid[1], nu * p.mid[0]));
            i_unit * (g / omega) * nu * Complex64::new(p.n[1], p.n[0]) * e
        };
        let mut sig_d: Vec<Complex64> = self
            .rows
            .iter()
            .map(|&i| {
                if i >= nb {
                    zero
                } else if self.is_symmetric() {
                    0.5 * (v_d(i) + v_d(self.mirror[i]))
                } else {
                    v_d(i)
                }
            })
            .collect();
        lu.solve(&mut sig_d);
        let mut x = zero;
        let mut phi_nz = zero;
        let mut psi_rows = vec![zero; nr];
        let mut phid_rows = vec![zero; nr];
        for (r, &i) in self.rows.iter().enumerate() {
            if i >= nb {
                continue;
            }
            let row = &gpot[r * nr..(r + 1) * nr];
            let mut psi = zero;
            let mut phid = zero;
            for c in 0..nr {
                psi += row[c] * sig[c];
                phid += row[c] * sig_d[c];
            }
            psi_rows[r] = psi;
            phid_rows[r] = phid;
        }
        let mut psi3 = Vec::with_capacity(nb);
        for i in 0..nb {
            let c = self.col_of[i];
            let p = &self.panels[i];
            x += psi_rows[c] * p.n[1] * p.len;
            // ∫φ0 n_z over the panel exactly, plus the scattered potential at the midpoint.
            let c0 = Complex64::new(nu * p.a[1], nu * p.a[0]);
            let c1 = Complex64::new(nu * p.t[1], nu * p.t[0]);
            let phi0 = -i_unit * (g / omega) * exp_linear_integral(c0, c1, p.len);
            phi_nz += p.n[1] * (phi0 + phid_rows[c] * p.len);
            psi3.push(psi_rows[c]);
        }
        // Far-field amplitudes H± = Σ σ_j ∫ e^{νζ ∓ iνη} dl.
        let mut h_plus = zero;
        let mut h_minus = zero;
        for (j, p) in self.panels.iter().enumerate() {
            let s = sig[self.col_of[j]];
            let ep = exp_linear_integral(
                Complex64::new(nu * p.a[1], -nu * p.a[0]),
                Complex64::new(nu * p.t[1], -nu * p.t[0]),
                p.len,
            );
            let em = exp_linear_integral(
                Complex64::new(nu * p.a[1], nu * p.a[0]),
                Complex64::new(nu * p.t[1], nu * p.t[0]),
                p.len,
            );
            h_plus += s * ep;
            h_minus += s * em;
        }
        Ok(GroupResult {
            x,
            h_plus,
            h_minus,
            phi_nz,
            psi3,
        })
    }

    fn is_symmetric(&self) -> bool {
        self.rows.len() < self.panels.len()
    }
}
