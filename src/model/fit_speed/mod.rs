//! # Fluid-memory fit of at-speed (encounter-frequency) radiation coefficients
//!
//! Builds the Cummins plant from heave-pitch coefficients A(ω_e), B(ω_e) that exist only at
//! the run's speed U (the database's `radiation_at_speed`, written by a 2.5-D high-speed
//! provider), without zero-speed strip integrals to map. [`fluid_memory`](super::fluid_memory)
//! comes here when the database has `radiation_at_speed` and no zero-speed `radiation`.
//!
//! ## Decomposition
//!
//! With the radiation force `F = −Y(s) η̇` (harmonic factor e^{iω_e t}, s = iω_e), the
//! velocity impedance of the data is `Y(iω) = B(ω) + iω A(ω)` (2×2, rows 3, 5). At forward
//! speed it has two parts a zero-speed kernel does not have: added-mass terms that behave like
//! ω⁻² (STF: `(U/ω²)B⁰`, `(U²/ω²)A⁰`; they are a speed-dependent **added restoring**, an
//! integrator in Y) and a damping that tends to a constant as ω → ∞ (STF: `B35 → U A33(∞)`).
//! Both are separated analytically, never fitted:
//!
//! ```text
//! Y(s) = s A∞ + B∞ + G/s + K(s)
//! A(ω) = A∞ − G/ω² + Im K(iω)/ω,     B(ω) = B∞ + Re K(iω)
//! A∞ = lim_{ω→∞} A(ω)          infinite-frequency added mass at U
//! B∞ = lim_{ω→∞} B(ω)          infinite-frequency damping at U (≠ 0 at speed)
//! G  = −lim_{ω→0} ω² A(ω)      added restoring at U (Munk-type U²A terms, circulatory U B terms)
//! K(s) = Σ_l R_l/(s − λ_l)     memory kernel: strictly proper (relative degree ≥ 1, D = 0),
//!                              stable poles, passive (K + Kᴴ ⪰ 0 on the jω axis)
//! ```
//!
//! so that the equations of motion are
//! `(M + A∞) η̈ + B∞ η̇ + (C + G) η + ∫₀ᵗ K(t − τ) η̇(τ) dτ = F`, and the **static stiffness** is
//! `C + G = C − lim ω²A(ω)` (K(0) need not vanish at speed: it enters the damping, not the
//! stiffness). `det(C + G) < 0` means a real positive eigenvalue (static divergence: the
//! characteristic polynomial is positive at s → ∞ and has the sign of det(C + G) at s = 0).
//!
//! The fit works on the **memory impedance**
//! `W(iω) = −ω²[A(ω) − A∞] + iω[B(ω) − B∞] = G + iω K(iω)`, which is bounded at both ends
//! (W(0) = G, W(∞) = lim sK(s)): a proper rational function, so neither the ω⁻² terms nor the
//! constant damping are fitted. Its residual is the impedance error δZ = −ω²δA + iωδB, which
//! changes the data's force-to-motion transfer H = Z⁻¹ (Z = C − ω²(M + A) + iωB) by
//! δH = −H δZ H to first order; the rows of entry kl are weighted by
//! `w_kl(ω) = max_{j,m} |H_jk| |H_lm| / |H_jm|`, the bound of the relative error it causes in any
//! transfer (a coupling |H_jm| floored at 0.3 √(|H_jj| |H_mm|)): what the RAOs and the actuator
//! responses feel (large near resonance and at low frequency, where C + G is set; small in
//! the inertia-dominated tail).
//!
//! 1. **A∞, B∞**: the database's `a_infinite_at_speed`, `b_infinite_at_speed` when given;
//!    otherwise identified jointly with the kernel: they enter Z = −ω²A∞ + iωB∞ + W linearly,
//!    as terms of the vector fit and of the residue least squares. (B∞ is then only as good as
//!    the decay of B − B∞ within the grid: providers should write it.)
//! 2. **Poles**: vector fitting (Gustavsen & Semlyen 1999) of the four weighted responses W33,
//!    W35, W53, W55 (with the free limit terms) with one common set of poles (pole relocation
//!    from pairs spread over the grid, zeros of the weight σ(s) by the bounded Schur
//!    iteration, unstable poles reflected, slow or lightly damped ones clipped by
//!    `min_pole_decay_rad_s`, `min_pole_damping_ratio`, and poles slower than half the lowest
//!    data frequency moved out to it: no dynamics are invented more than an octave below the
//!    data).
//! 3. **Residues and G**: with the poles fixed, `Ŵ(s) = G + s Σ_l R_l/(s − λ_l)` (plus the free
//!    A∞, B∞ columns) is linear: weighted least squares per entry.
//! 4. **Passivity** of the 2×2 kernel is enforced, not only checked: on the dense grid
//!    ω_min/10 … 10 ω_max the smallest eigenvalue λ(ω) of `D^{-1/2} ½(K̂ + K̂ᴴ) D^{-1/2}`
//!    (D = diag of the largest |B33|, |B55|) must be ≥ −`passivity_tol`; where it is not, the
//!    linear constraint `Re(vᴴ K̂(iω) v) ≥ 0` along its eigenvector v is added (cutting planes)
//!    and all four entries' residues are re-solved jointly by least squares with linear
//!    inequality constraints (Lawson & Hanson 1974). Where the data's own kernel
//!    K = (W − G)/(iω) is not passive (STF's transom terms make it so, see Limits), the bound is
//!    the data's figure there instead of 0 (the fit is then no less passive than the data, and
//!    strictly passive wherever they are); the report says which bound held.
//! 5. **Order**: n = `min_order`, … , `vf_max_order` common poles; the first order whose four
//!    entries reach a weighted R² ≥ `r2_min` for both Re W (the A part) and Im W (the B part),
//!    whose first-order relative transfer error max |(H δZ H)_jm|/|H_jm| over the grid is at
//!    most [`transfer_tolerance`]`(r2_min)` = 10 (1 − r2_min), and whose kernel is passive, is
//!    taken. (R² alone does not bound the worst frequency: on the analytic hull at 10 m/s the
//!    first order past R² = 0.999 left 2.5 % on the pitch RAO at the lowest encounter
//!    frequency, where pitch is small against heave.)
//!
//! The realisation: per input velocity η̇_k one modal filter bank ż_k = Λ z_k + b η̇_k
//! (2n states in all), K̂_jk η̇_k = c_jkᵀ z_k. Only the kernel is required to be passive: the
//! data at speed are not (the antisymmetric part of G, e.g. STF's transom `U² a_A/ω²` in A35
//! only, makes ½(Y + Yᴴ) indefinite at low frequency), which the report states with the data's
//! own figure; the plant's stability is checked by its eigenvalues and refused by `run` and
//! `model` when unstable.
//!
//! ## Limits
//!
//! - G is what the data say about ω → 0. For 2-D strip data it is not defined: the sectional
//!   added mass grows like ln(1/ω), so the U²A⁰ term of A55 keeps growing down to the grid's
//!   lowest frequency, and an accurate fit extrapolates that trend about an octave further (on
//!   the WPC at 3.7 m/s: −ω²A55 = −4000 N m/rad at 0.131 rad/s, G55 ≈ −6000 to −6400, as the
//!   zero-speed fit of the strip-theory plant implies: −6048). 2.5-D data are expected to
//!   settle.
//! - STF data with a transom have a kernel that is not passive at speed: the transom term
//!   U² a_A(ω)/ω² sits in A35 only, so its frequency-dependent part (a_A(ω) − a_A(0)) lands in
//!   the antisymmetric imaginary part of K, and B33 − B33∞ = B⁰ + U(a_A − a_A∞) is negative
//!   where the transom section's added mass dips below its infinite-frequency value. A strictly
//!   passive fit of the WPC strip data reached the 0.99 floor at some speeds and no fit at
//!   others (3.0 and 6.0 m/s); held to the data's own bound instead, it follows them (see the
//!   report's `data_kernel_passivity_min_eig`, `kernel_passivity_bound`). The plant's
//!   stability is then, as for the strip-theory plant with its non-passive speed maps, decided
//!   by its eigenvalues.
//!
//! ## References
//!
//! 1. W. E. Cummins, "The impulse response function and ship motions", *Schiffstechnik* 9
//!    (1962) 101-109.
//! 2. N. Salvesen, E. O. Tuck, O. Faltinsen, "Ship motions and sea loads", *Trans. SNAME* 78
//!    (1970) 250-287.
//! 3. T. Perez, T. I. Fossen, "A Matlab toolbox for parametric identification of radiation-force
//!    models of ships and offshore structures", *MIC* 30 (2009) 1-15 (the speed-dependent
//!    Cummins form with B∞(U); timedomain.md §1.3).
//! 4. B. Gustavsen, A. Semlyen, "Rational approximation of frequency domain responses by
//!    vector fitting", *IEEE Trans. Power Delivery* 14 (1999) 1052-1061.
//! 5. C. L. Lawson, R. J. Hanson, *Solving Least Squares Problems*, Prentice-Hall (1974),
//!    Ch. 23.

mod numerics;

use super::fit::{
    dense_grid, tail_a_inf, FitError, FitOptions, KernelFitReport, RadiationKernel, DENSE_POINTS,
};
use super::plant::{
    assemble, check_db, rigid_names, FitReport, MeasurePoint, ModelError, Plant, PlantKind,
};
use crate::hydro::HydroDatabase;
use nalgebra::{DMatrix, Matrix2};
use num_complex::Complex64;
use numerics::{
    data_kernel_passivity, enforce_passivity, entry_quality, herm_min, passivity_floor,
    passivity_of, prepare, scan_passivity, solve_free, transfer_error, vf_common, within_floor,
    EntrySol, Layout, Prepared,
};
use serde::{Deserialize, Serialize};

/// The four entries (row, column, name) in the order of the `[33, 35, 53, 55]` arrays.
const ENTRIES: [(usize, usize, &str); 4] = [(0, 0, "33"), (0, 1, "35"), (1, 0, "53"), (1, 1, "55")];

/// The fitted decomposition `Y(s) = s A∞ + B∞ + G/s + K̂(s)` of at-speed radiation data
/// (module docs). 2×2 arrays are row-major over (heave, pitch); the kernels are in the order
/// `[K33, K35, K53, K55]`, all on the same poles.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SpeedKernels {
    /// Infinite-frequency added mass A∞ at the run's speed [kg, kg·m; kg·m, kg·m²].
    pub a_inf: [[f64; 2]; 2],
    /// Infinite-frequency damping B∞ at the run's speed [kg/s, kg·m/s; kg·m/s, kg·m²/s].
    pub b_inf: [[f64; 2]; 2],
    /// Added restoring G = −lim_{ω→0} ω²A(ω) [N/m, N; N, N·m/rad] of the fit.
    pub g: [[f64; 2]; 2],
    /// K̂33, K̂35, K̂53, K̂55 (common poles; each kernel's `a_inf` is the entry of A∞).
    pub kernels: [RadiationKernel; 4],
}

impl SpeedKernels {
    /// K̂(iω) as a 2×2 complex matrix.
    pub fn k(&self, omega: f64) -> [[Complex64; 2]; 2] {
        let v: Vec<Complex64> = self.kernels.iter().map(|k| k.k(omega)).collect();
        [[v[0], v[1]], [v[2], v[3]]]
    }

    /// The reconstructed at-speed `(A, B)` of entry `q` (0..4 = 33, 35, 53, 55) at ω > 0:
    /// `A = A∞ − G/ω² + Im K̂/ω`, `B = B∞ + Re K̂`.
    pub fn ab(&self, q: usize, omega: f64) -> (f64, f64) {
        let (j, k, _) = ENTRIES[q];
        let kv = self.kernels[q].k(omega);
        (
            self.a_inf[j][k] - self.g[j][k] / (omega * omega) + kv.im / omega,
            self.b_inf[j][k] + kv.re,
        )
    }

    /// Number of common poles (each input velocity drives a filter bank of this order).
    pub fn order(&self) -> usize {
        self.kernels[0].order()
    }
}

/// What the at-speed fit found, beyond the per-entry [`KernelFitReport`]s: the decomposition,
/// the static stiffness and the passivity figures (see the module docs). Normalised
/// eigenvalues are those of `D^{-1/2} H D^{-1/2}`, D = diag(max|B33|, max|B55|) over the grid.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SpeedFitReport {
    /// Number of common poles n (2n radiation states).
    pub order: usize,
    /// A∞ used (row-major 2×2).
    pub a_infinite: [[f64; 2]; 2],
    /// Where A∞ came from (`database a_infinite_at_speed`, or identified jointly).
    pub a_infinite_source: String,
    /// B∞ used.
    pub b_infinite: [[f64; 2]; 2],
    /// Where B∞ came from.
    pub b_infinite_source: String,
    /// Smallest eigenvalue of the symmetric part of B∞, normalised (< 0: the constant
    /// high-frequency damping is not dissipative).
    pub b_infinite_symmetric_min_eig: f64,
    /// Added restoring G = Ŵ(0) = −lim ω²A of the fit.
    pub added_restoring: [[f64; 2]; 2],
    /// −ω_0²A(ω_0) of the data at the lowest grid frequency ω_0, for comparison with G: the
    /// data's own added restoring where they stop.
    pub added_restoring_lowest_data: [[f64; 2]; 2],
    /// Static stiffness C + G of the plant [N/m, N; N, N·m/rad].
    pub static_stiffness: [[f64; 2]; 2],
    /// det(C + G); < 0 means a static divergence (a real positive plant eigenvalue).
    pub static_stiffness_det: f64,
    /// Eigenvalues of C + G as (re, im).
    pub static_stiffness_eigenvalues: [[f64; 2]; 2],
    /// True when the symmetric part of C + G is positive definite.
    pub static_stiffness_positive_definite: bool,
    /// Smallest normalised eigenvalue of ½(K̂ + K̂ᴴ) over the dense grid (passive: ≥ −tol).
    pub kernel_passivity_min_eig: f64,
    /// Where it occurs \[rad/s\].
    pub kernel_passivity_at_rad_s: f64,
    /// The same for the data's own kernel K = (W − G)/(iω) at the grid frequencies (with the
    /// A∞, B∞, G of the unconstrained fit of the chosen order, from which the bound is made).
    pub data_kernel_passivity_min_eig: f64,
    /// Where \[rad/s\].
    pub data_kernel_passivity_at_rad_s: f64,
    /// The bound the fit was held to: strict passivity, or, where the data's own kernel is not
    /// passive, no less passive than the data (module docs).
    pub kernel_passivity_bound: String,
    /// Smallest normalised eigenvalue of ½(Y + Yᴴ) of the data over the grid: the whole
    /// radiation operator at speed (not required to be ≥ 0; the analytically separated G/s
    /// carries the non-passive circulatory part).
    pub data_radiation_passivity_min_eig: f64,
    /// True when the unconstrained residues broke passivity and were re-solved under
    /// constraints.
    pub passivity_enforced: bool,
    /// Largest weighted impedance error max_ω w_kl |Ẑ_kl − Z_kl| per entry over the grid (33,
    /// 35, 53, 55): its first-order share of the relative transfer error.
    pub max_weighted_impedance_error: [f64; 4],
    /// Largest first-order relative error of the force-to-motion transfer,
    /// max_{ω, j, m} |(H δZ H)_jm| / |H_jm| over the grid (H = Z⁻¹ of the data; accepted up to
    /// [`transfer_tolerance`]).
    pub max_relative_transfer_error: f64,
    /// Where \[rad/s\].
    pub max_relative_transfer_error_at_rad_s: f64,
    /// Fit grid \[rad/s\].
    pub omega_range_rad_s: [f64; 2],
}

/// A candidate of one order.
struct Candidate {
    n: usize,
    poles: Vec<Complex64>,
    sols: [EntrySol; 4],
    enforced: bool,
    passive: bool,
    worst_r2: f64,
    r2: [(f64, f64, f64); 4],
    passivity: (f64, f64),
    transfer: (f64, f64),
    /// The data kernel's normalised passivity at the grid frequencies (the bound's source).
    lam_data: Vec<f64>,
}

/// Largest first-order relative transfer error accepted with `r2_min`: 10 (1 − r2_min), 1 % at
/// the scenario target R² = 0.999 and 10 % at the 0.99 floor.
pub fn transfer_tolerance(r2_min: f64) -> f64 {
    10.0 * (1.0 - r2_min)
}

/// Fit the at-speed decomposition of `db.radiation_at_speed` (module docs): returns the
/// kernels, the per-entry reports and the at-speed report. Refused with
/// [`FitError::NotAccurate`] when no order reaches `r2_min` with a passive kernel (or
/// [`ModelError::NotPassive`] when only non-passive fits did), [`FitError::NoModel`] when no
/// order could be computed.
pub fn fit_at_speed(
    db: &HydroDatabase,
    opts: &FitOptions,
) -> Result<(SpeedKernels, Vec<KernelFitReport>, SpeedFitReport), ModelError> {
    opts.validate().map_err(ModelError::Options)?;
    let p = prepare(db)?;
    let m = p.omega.len();
    let tail_from = (3 * m) / 4;
    let tails_a: [f64; 4] = std::array::from_fn(|q| tail_a_inf(&p.omega, &p.a[q], tail_from));
    let tails_b: [f64; 4] = std::array::from_fn(|q| tail_a_inf(&p.omega, &p.b[q], tail_from));
    let lay0 = Layout {
        n: 0,
        free_a: db.a_infinite_at_speed.is_none(),
        free_b: db.b_infinite_at_speed.is_none(),
    };
    let a_fix = db.a_infinite_at_speed.unwrap_or(tails_a);
    let b_fix = db.b_infinite_at_speed.unwrap_or(tails_b);
    let dense = dense_grid(p.omega[0], p.omega[m - 1], DENSE_POINTS);
    let min_decay_hat = opts.min_pole_decay_rad_s / p.scale;
    let min_order = opts.min_order.max(2);
    let max_order = opts.vf_max_order.min(m - 2).max(min_order);
    // the data less the given limits (a free limit is fitted with the poles)
    let vf_data: [Vec<Complex64>; 4] = std::array::from_fn(|q| {
        p.w_data(
            q,
            if lay0.free_a { 0.0 } else { a_fix[q] },
            if lay0.free_b { 0.0 } else { b_fix[q] },
        )
    });
    let mut best: Option<Candidate> = None;
    let mut chosen: Option<Candidate> = None;
    for n in min_order..=max_order {
        let lay = Layout { n, ..lay0 };
        let Some(poles) = vf_common(
            &p,
            &vf_data,
            lay,
            opts.sk_iterations.max(1),
            min_decay_hat,
            opts.min_pole_damping_ratio,
        ) else {
            continue;
        };
        let Some(sols) = solve_free(&p, &poles, lay, &a_fix, &b_fix) else {
            continue;
        };
        let lam_data = data_kernel_passivity(&p, &sols);
        let floor = passivity_floor(&p, &lam_data, &dense);
        let (mut worst, mut at, vals) = scan_passivity(&p, &poles, &sols, &dense);
        let mut enforced = false;
        let mut passive = within_floor(&vals, &floor, opts.passivity_tol);
        let sols = if passive {
            sols
        } else {
            match enforce_passivity(
                &p,
                &poles,
                lay,
                &a_fix,
                &b_fix,
                sols.clone(),
                &dense,
                &floor,
                opts.passivity_tol,
            ) {
                Some(s) => {
                    enforced = true;
                    passive = true;
                    (worst, at, _) = scan_passivity(&p, &poles, &s, &dense);
                    s
                }
                None => sols,
            }
        };
        let r2: [(f64, f64, f64); 4] = std::array::from_fn(|q| {
            let wd = p.w_data(q, sols[q].a_inf, sols[q].b_inf);
            entry_quality(&p, q, &poles, &sols[q], &wd)
        });
        let worst_r2 = r2
            .iter()
            .map(|r| r.0.min(r.1))
            .fold(f64::INFINITY, f64::min);
        let finite = worst_r2.is_finite()
            && sols
                .iter()
                .all(|s| s.g.is_finite() && s.a_inf.is_finite() && s.b_inf.is_finite());
        let transfer = transfer_error(&p, &poles, &sols);
        let accurate = worst_r2 >= opts.r2_min && transfer.0 <= transfer_tolerance(opts.r2_min);
        let cand = Candidate {
            n,
            poles,
            sols,
            enforced,
            passive,
            worst_r2,
            r2,
            passivity: (worst, at),
            transfer,
            lam_data,
        };
        if finite && passive && accurate {
            chosen = Some(cand);
            break;
        }
        let better = |b: &Candidate| {
            (cand.passive && !b.passive) || (cand.passive == b.passive && worst_r2 > b.worst_r2)
        };
        if finite && best.as_ref().is_none_or(better) {
            best = Some(cand);
        }
    }
    let Some(c) = chosen else {
        return Err(match best {
            None => ModelError::Fit(FitError::NoModel {
                kernel: "at-speed K33, K35, K53, K55 (common poles)".into(),
                min_order,
                max_order,
            }),
            Some(b)
                if !b.passive
                    && b.worst_r2 >= opts.r2_min
                    && b.transfer.0 <= transfer_tolerance(opts.r2_min) =>
            {
                ModelError::NotPassive {
                    min_eig: b.passivity.0,
                    omega_rad_s: b.passivity.1,
                }
            }
            Some(b) => {
                let q = (0..4)
                    .min_by(|&x, &y| {
                        b.r2[x]
                            .0
                            .min(b.r2[x].1)
                            .total_cmp(&b.r2[y].0.min(b.r2[y].1))
                    })
                    .unwrap_or(0);
                ModelError::Fit(FitError::NotAccurate {
                    kernel: format!("at-speed K{} (common poles)", ENTRIES[q].2),
                    min_order,
                    max_order,
                    r2_min: opts.r2_min,
                    best_order: b.n,
                    best_r2_a: b.r2[q].0,
                    best_r2_b: b.r2[q].1,
                    best_min_re: b.passivity.0,
                })
            }
        });
    };
    Ok(finish(
        db,
        &p,
        c,
        lay0,
        &tails_a,
        &dense,
        opts.passivity_tol,
    ))
}

/// Kernels and reports of the chosen candidate.
fn finish(
    db: &HydroDatabase,
    p: &Prepared,
    c: Candidate,
    lay0: Layout,
    tails_a: &[f64; 4],
    dense: &[f64],
    tol: f64,
) -> (SpeedKernels, Vec<KernelFitReport>, SpeedFitReport) {
    let m = p.omega.len();
    let om = p.scale;
    // SI poles and residues: λ = Ω λ̂; a pair's (θ_a, θ_b) is the residue θ_a + iθ_b.
    let kernel = |q: usize| {
        let s = &c.sols[q];
        let (mut poles, mut residues) = (Vec::new(), Vec::new());
        let mut k = 0;
        while k < c.poles.len() {
            let l = c.poles[k];
            if l.im > 0.0 && k + 1 < c.poles.len() {
                poles.push([om * l.re, om * l.im]);
                residues.push([s.theta[k], s.theta[k + 1]]);
                poles.push([om * l.re, -om * l.im]);
                residues.push([s.theta[k], -s.theta[k + 1]]);
                k += 2;
            } else {
                poles.push([om * l.re, 0.0]);
                residues.push([s.theta[k], 0.0]);
                k += 1;
            }
        }
        RadiationKernel {
            a_inf: s.a_inf,
            poles,
            residues,
        }
    };
    let kernels: [RadiationKernel; 4] = std::array::from_fn(kernel);
    let mat = |f: &dyn Fn(usize) -> f64| [[f(0), f(1)], [f(2), f(3)]];
    let sk = SpeedKernels {
        a_inf: mat(&|q| c.sols[q].a_inf),
        b_inf: mat(&|q| c.sols[q].b_inf),
        g: mat(&|q| c.sols[q].g),
        kernels,
    };
    let reports: Vec<KernelFitReport> = (0..4)
        .map(|q| {
            let (j, k, name) = ENTRIES[q];
            let kern = &sk.kernels[q];
            let scale = (p.d[j] * p.d[k]).sqrt();
            let mut min_re = f64::INFINITY;
            let mut peak = 0.0f64;
            for &w in dense {
                let kv = kern.k(w);
                min_re = min_re.min(kv.re);
                peak = peak.max(kv.norm());
            }
            KernelFitReport {
                name: format!("K{name} at speed (W = -w^2 (A - A_inf) + i w (B - B_inf))"),
                order: c.n,
                r2_a: c.r2[q].0,
                r2_b: c.r2[q].1,
                a_inf: sk.a_inf[j][k],
                a_inf_tail: tails_a[q],
                poles: kern.poles.clone(),
                min_re_k_over_max_b: min_re / scale,
                low_frequency_ratio: kern.k(p.omega[0] / 10.0).norm() / peak.max(1e-300),
                omega_range_rad_s: [p.omega[0], p.omega[m - 1]],
                passivity_enforced: c.enforced,
            }
        })
        .collect();
    // the data's own passivity: ½(Y + Yᴴ) and of K = (W − G)/(iω)
    let mut data_y = f64::INFINITY;
    for i in 0..m {
        let w = p.omega[i];
        let y: [Complex64; 4] = std::array::from_fn(|q| Complex64::new(p.b[q][i], w * p.a[q][i]));
        data_y = data_y.min(passivity_of(&y, p.d).0);
    }
    let (data_k, data_k_at) =
        c.lam_data
            .iter()
            .zip(&p.omega)
            .fold((f64::INFINITY, p.omega[0]), |acc, (&l, &w)| {
                if l < acc.0 {
                    (l, w)
                } else {
                    acc
                }
            });
    let bsym = Matrix2::new(
        sk.b_inf[0][0] / p.d[0],
        0.5 * (sk.b_inf[0][1] + sk.b_inf[1][0]) / (p.d[0] * p.d[1]).sqrt(),
        0.5 * (sk.b_inf[0][1] + sk.b_inf[1][0]) / (p.d[0] * p.d[1]).sqrt(),
        sk.b_inf[1][1] / p.d[1],
    );
    let w0 = p.omega[0];
    let s = Matrix2::new(
        db.c33 + sk.g[0][0],
        db.c35 + sk.g[0][1],
        db.c53 + sk.g[1][0],
        db.c55 + sk.g[1][1],
    );
    let ssym = (s + s.transpose()) * 0.5;
    let eig = {
        let (tr, det) = (s.trace(), s.determinant());
        let disc = Complex64::new(0.25 * tr * tr - det, 0.0).sqrt();
        [0.5 * tr + disc, 0.5 * tr - disc]
    };
    let source = |given: bool, what: &str| {
        if given {
            format!("database {what}")
        } else {
            "identified jointly with the kernels".into()
        }
    };
    let report = SpeedFitReport {
        order: c.n,
        a_infinite: sk.a_inf,
        a_infinite_source: source(!lay0.free_a, "a_infinite_at_speed"),
        b_infinite: sk.b_inf,
        b_infinite_source: source(!lay0.free_b, "b_infinite_at_speed"),
        b_infinite_symmetric_min_eig: sym_min_eig(&bsym),
        added_restoring: sk.g,
        added_restoring_lowest_data: mat(&|q| -w0 * w0 * p.a[q][0]),
        static_stiffness: [[s[(0, 0)], s[(0, 1)]], [s[(1, 0)], s[(1, 1)]]],
        static_stiffness_det: s.determinant(),
        static_stiffness_eigenvalues: [[eig[0].re, eig[0].im], [eig[1].re, eig[1].im]],
        static_stiffness_positive_definite: sym_min_eig(&ssym) > 0.0,
        kernel_passivity_min_eig: c.passivity.0,
        kernel_passivity_at_rad_s: c.passivity.1,
        data_kernel_passivity_min_eig: data_k,
        data_kernel_passivity_at_rad_s: data_k_at,
        kernel_passivity_bound: if data_k >= -tol {
            "strict: K + K^H >= 0".into()
        } else {
            "the data's kernel is not passive: K + K^H no less positive than the data's, \
             strict where the data's is"
                .into()
        },
        data_radiation_passivity_min_eig: data_y,
        passivity_enforced: c.enforced,
        max_weighted_impedance_error: std::array::from_fn(|q| c.r2[q].2),
        max_relative_transfer_error: c.transfer.0,
        max_relative_transfer_error_at_rad_s: c.transfer.1,
        omega_range_rad_s: [p.omega[0], p.omega[m - 1]],
    };
    (sk, reports, report)
}

/// Smallest eigenvalue of a symmetric 2×2 matrix.
fn sym_min_eig(m: &Matrix2<f64>) -> f64 {
    herm_min(m[(0, 0)], m[(1, 1)], Complex64::new(m[(0, 1)], 0.0)).0
}

/// Fluid-memory plant fitted directly to the at-speed coefficients `db.radiation_at_speed`
/// (module docs): `(M + A∞) η̈ + B∞ η̇ + (C + G) η + ∫K̂(t − τ) η̇(τ) dτ = F`, 4 + 2n states
/// `[η3, η5, η̇3, η̇5, z3 (n), z5 (n)]` with `ż_k = Λ z_k + b η̇_k` and `K̂_jk η̇_k = c_jkᵀ z_k`.
/// The report's `at_speed` holds the decomposition, the static stiffness C + G (det < 0: static
/// divergence) and the passivity figures; the plant may be unstable (check
/// `max_pole_real_rad_s`, [`diagnose_instability`](super::diagnose_instability)).
pub fn fluid_memory_at_speed(
    db: &HydroDatabase,
    opts: &FitOptions,
    points: &[MeasurePoint],
) -> Result<(Plant, FitReport), ModelError> {
    check_db(db)?;
    let (sk, kernels, at) = fit_at_speed(db, opts)?;
    let n = sk.order();
    let nstates = 4 + 2 * n;
    let mut r = DMatrix::zeros(2, nstates);
    let mut extra = DMatrix::zeros(2 * n, nstates);
    let mut names = rigid_names();
    for j in 0..2 {
        for k in 0..2 {
            r[(j, k)] = -sk.g[j][k];
            r[(j, 2 + k)] = -sk.b_inf[j][k];
        }
    }
    for (k, input) in ["heave_vel", "pitch_rate"].iter().enumerate() {
        let off = 4 + k * n;
        let (ar, br, _) = sk.kernels[k].realisation();
        for i in 0..n {
            for l in 0..n {
                extra[(k * n + i, off + l)] = ar[(i, l)];
            }
            extra[(k * n + i, 2 + k)] = br[i];
            names.push(format!("rad_{input}_{i}"));
        }
        for j in 0..2 {
            let (_, _, cr) = sk.kernels[2 * j + k].realisation();
            for l in 0..n {
                r[(j, off + l)] = -cr[l];
            }
        }
    }
    let mt = Matrix2::new(
        db.mass_kg + sk.a_inf[0][0],
        sk.a_inf[0][1],
        sk.a_inf[1][0],
        db.i55_kg_m2 + sk.a_inf[1][1],
    );
    let c = Matrix2::new(db.c33, db.c35, db.c53, db.c55);
    let plant = assemble(
        PlantKind::FluidMemoryAtSpeed,
        mt,
        c,
        &r,
        &extra,
        names,
        points,
        db.speed_mps,
    )?;
    let report = FitReport {
        kernels,
        a_inf_method: format!(
            "at-speed decomposition Y = s A_inf + B_inf + G/s + K(s); A_inf: {}; B_inf: {}",
            at.a_infinite_source, at.b_infinite_source
        ),
        matrix_passivity_min_eig: at.kernel_passivity_min_eig,
        passive: at.kernel_passivity_min_eig >= -opts.passivity_tol,
        n_states: nstates,
        max_pole_real_rad_s: plant.max_pole_real(),
        options: opts.clone(),
        at_speed: Some(at),
    };
    Ok((plant, report))
}
