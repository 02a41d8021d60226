//! # Frequency-domain identification of zero-speed radiation kernels
//!
//! Fits a rational retardation kernel K̂(s) to one zero-speed strip integral pair (a_k(ω),
//! b_k(ω)) sampled on the database's radiation grid, with the structure a physical kernel
//! must have (Perez & Fossen 2009): a zero at s = 0, relative degree 1 (strictly proper, so
//! D = 0), stable poles. The data fitted are
//!
//! $$ K(j\omega) = b(\omega) + j\omega\,[a(\omega) - a_\infty] ,$$
//!
//! written as `K(s) = s·P(s)/Q(s)` with `deg Q = n` (monic) and `deg P = n − 2`, so that
//! `c(jω) := a − j b/ω = a_∞ + P(jω)/Q(jω)`.
//!
//! **A∞** is given (the database's `a_infinite`, the section solver's rigid-free-surface
//! limit, see [`FitOptions::a_inf_from_database`]) or **estimated jointly**: a first guess
//! from the high-frequency tail `a(ω) ≈ a_∞ − k/ω²` (least squares on the upper quarter of the
//! grid, reported as `a_inf_tail`), then alternation between (i) a Sanathanan-Koerner (iterated
//! Levy) linear least-squares step for Q and P with a_∞ fixed, weighted by `1/|Q_prev(jω)|`, and
//! (ii) with Q fixed, the exact linear least-squares solution for (a_∞, P). Rows are weighted
//! so that the residuals are those of R²(A) and R²(B): real rows by `1/√SST_A`, imaginary rows
//! by `ω/√SST_B`. Frequencies are normalised by the geometric mean of the grid's end points so
//! the monomial basis stays conditioned. Poles found in the right half plane (or slower than
//! `min_pole_decay_rad_s`, or less damped than `min_pole_damping_ratio`) are reflected/clipped
//! into the left half plane before step (ii), so the final model is stable by construction and
//! (ii) re-optimises its numerator.
//!
//! **Passivity is enforced**, not only checked: Re K̂(jω) is linear in the numerator for fixed
//! poles, so when an order's unconstrained fit has Re K̂ < 0 somewhere on the dense grid
//! ([`dense_grid`], ω_min/10 … 10 ω_max, [`DENSE_POINTS`] points) the numerator is re-solved by
//! least squares under the linear constraints Re K̂(jω_i) ≥ 0 (cutting planes: the local
//! minima of the violation are added until none is left; each constrained problem is solved
//! exactly by reduction to a least-distance problem and non-negative least squares, Lawson &
//! Hanson 1974). The same machinery takes general bounds ([`ReBounds`]): the 2×2 matrix
//! passivity of [[K33, K35], [K53, K55]] is the band |Re K̂35| ≤ √(Re K̂33 Re K̂55) once the
//! diagonal kernels are fixed ([`fit_matrix_common_poles`]).
//!
//! **Order selection**: n = `min_order`, `min_order`+1, … until R²(A) ≥ `r2_min` **and**
//! R²(B) ≥ `r2_min` (both, unlike MSS `FDIRadMod`, whose loop stops on either) with the bounds
//! met. R² is computed on the reconstructed A(ω) and B(ω). Orders up to `max_order` use the
//! monomial SK fit above; if none passes, **vector fitting** (Gustavsen & Semlyen 1999: pole
//! relocation in a partial-fraction basis, well conditioned at any order) continues up to
//! `vf_max_order`, with the residues solved under the same constraints in the
//! partial-fraction basis (c(s) = a_∞ + Σ ρ_j/(s − λ_j) with Σ ρ_j = 0, which is the zero at
//! s = 0 and relative degree 1 of K̂). A fit that never passes is refused
//! ([`FitError::NotAccurate`], naming the kernel and the best order's figures).
//!
//! **Never stalls**: every least-squares solve is a column-scaled SVD with an iteration cap
//! (nalgebra's default SVD has none, and a NaN in the matrix then loops forever), every
//! non-finite system is rejected, NNLS and the cutting planes have iteration caps.
//!
//! The realisation is modal (real 1×1 and 2×2 blocks), better conditioned than a companion
//! form: `K̂(s) = Σ r_j/(s − λ_j)`.
//!
//! ## References
//!
//! 1. T. Perez, T. I. Fossen, "A Matlab toolbox for parametric identification of radiation-force
//!    models of ships and offshore structures", *Modeling, Identification and Control* 30
//!    (2009) 1-15, doi:10.4173/mic.2009.1.1.
//! 2. T. Perez, T. I. Fossen, "Joint identification of infinite-frequency added mass and
//!    fluid-memory models of marine structures", *MIC* 29 (2008) 93-102,
//!    doi:10.4173/mic.2008.3.2.
//! 3. C. K. Sanathanan, J. Koerner, "Transfer function synthesis as a ratio of two complex
//!    polynomials", *IEEE Trans. Autom. Control* 8 (1963) 56-58.
//! 4. B. Gustavsen, A. Semlyen, "Rational approximation of frequency domain responses by
//!    vector fitting", *IEEE Trans. Power Delivery* 14 (1999) 1052-1061.
//! 5. C. L. Lawson, R. J. Hanson, *Solving Least Squares Problems*, Prentice-Hall (1974),
//!    Ch. 23 (LSI, LDP, NNLS).

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;
use serde::{Deserialize, Serialize};

/// Options of the kernel fit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FitOptions {
    /// Required R² of both the reconstructed A(ω) and B(ω) (default 0.99, FDI's value).
    pub r2_min: f64,
    /// Lowest order tried (≥ 2, default 2).
    pub min_order: usize,
    /// Highest order tried (default 12; MSS allows 20, but monomial fits above ~12 lose
    /// precision in double arithmetic).
    pub max_order: usize,
    /// Sanathanan-Koerner iterations per alternation (default 20, as `vessel2ss`).
    pub sk_iterations: usize,
    /// Alternations between the (Q, P) step and the (a_∞, P) step (default 6).
    pub alternations: usize,
    /// Every pole must satisfy Re λ ≤ −this \[rad/s\] (default 1e-3, timedomain.md §7.3).
    pub min_pole_decay_rad_s: f64,
    /// Passivity tolerance: Re K̂_ii(jω) ≥ −tol·max B (default 1e-6).
    pub passivity_tol: f64,
    /// Highest order of the vector-fitting stage (partial-fraction basis), tried when no
    /// monomial fit up to `max_order` passes (default 30).
    #[serde(default = "default_vf_max_order")]
    pub vf_max_order: usize,
    /// Smallest damping ratio ζ = −Re λ/|λ| of a fitted pole (default 0: any stable pole).
    /// Lightly damped poles reproduce sharp 2-D resonances of the data (twin-hull sections)
    /// and may be destabilised by the non-passive forward-speed maps; a floor trades that
    /// accuracy for stability.
    #[serde(default)]
    pub min_pole_damping_ratio: f64,
    /// Use the database's `a_infinite` (the section solver's rigid-free-surface limit) as
    /// A∞ of Z33, Z35, Z55 when present, instead of identifying it (default true).
    #[serde(default = "default_true")]
    pub a_inf_from_database: bool,
}

fn default_true() -> bool {
    true
}

fn default_vf_max_order() -> usize {
    30
}

impl FitOptions {
    /// Check the ranges (field paths relative to the options).
    pub fn validate(&self) -> Result<(), crate::InvalidInput> {
        use crate::error::{in_range, positive};
        in_range("r2_min", self.r2_min, 0.0, 1.0)?;
        if self.min_order < 2 || self.max_order < self.min_order || self.max_order > 30 {
            return Err(crate::InvalidInput::new(
                "max_order",
                format!(
                    "min_order {} / max_order {}",
                    self.min_order, self.max_order
                ),
                "2 <= min_order <= max_order <= 30",
            ));
        }
        if self.sk_iterations == 0 || self.alternations == 0 {
            return Err(crate::InvalidInput::new(
                "sk_iterations",
                format!(
                    "{} / alternations {}",
                    self.sk_iterations, self.alternations
                ),
                ">= 1 each",
            ));
        }
        if self.vf_max_order > 60 {
            return Err(crate::InvalidInput::new(
                "vf_max_order",
                self.vf_max_order.to_string(),
                "<= 60",
            ));
        }
        positive("min_pole_decay_rad_s", self.min_pole_decay_rad_s)?;
        in_range(
            "min_pole_damping_ratio",
            self.min_pole_damping_ratio,
            0.0,
            0.9,
        )?;
        positive("passivity_tol", self.passivity_tol)?;
        Ok(())
    }
}

impl Default for FitOptions {
    fn default() -> Self {
        Self {
            r2_min: 0.99,
            min_order: 2,
            max_order: 12,
            sk_iterations: 20,
            alternations: 6,
            min_pole_decay_rad_s: 1e-3,
            passivity_tol: 1e-6,
            vf_max_order: default_vf_max_order(),
            a_inf_from_database: true,
            min_pole_damping_ratio: 0.0,
        }
    }
}

/// A fitted kernel K̂(s) = Σ r_j/(s − λ_j) plus its infinite-frequency added mass.
///
/// Poles and residues are stored in complex form; complex poles come in conjugate pairs (both
/// stored). An order-0 kernel (identically zero data, e.g. the 35 coupling of a fore-aft
/// symmetric hull) has no poles.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RadiationKernel {
    /// Infinite-frequency value a_∞ of the strip integral [same unit as a].
    pub a_inf: f64,
    /// Poles λ_j \[rad/s\] as (re, im).
    pub poles: Vec<[f64; 2]>,
    /// Residues r_j as (re, im).
    pub residues: Vec<[f64; 2]>,
}

impl RadiationKernel {
    /// Order (number of states of the realisation).
    pub fn order(&self) -> usize {
        self.poles.len()
    }

    /// K̂(jω).
    pub fn k(&self, omega: f64) -> Complex64 {
        let s = Complex64::new(0.0, omega);
        self.poles
            .iter()
            .zip(&self.residues)
            .map(|(p, r)| Complex64::new(r[0], r[1]) / (s - Complex64::new(p[0], p[1])))
            .sum()
    }

    /// Reconstructed (a(ω), b(ω)) = (a_∞ + Im K̂/ω, Re K̂).
    pub fn ab(&self, omega: f64) -> (f64, f64) {
        let k = self.k(omega);
        (self.a_inf + k.im / omega, k.re)
    }

    /// Real modal realisation (A_r, B_r, C_r) with K̂(s) = C_r (sI − A_r)⁻¹ B_r: real poles give
    /// 1×1 blocks (λ, 1, r), a conjugate pair σ ± iω_d with residue r gives the block
    /// [[σ, ω_d], [−ω_d, σ]], B = [1, 0]ᵀ, C = [2 Re r, 2 Im r].
    pub fn realisation(&self) -> (DMatrix<f64>, DVector<f64>, DVector<f64>) {
        let n = self.order();
        let mut a = DMatrix::zeros(n, n);
        let mut b = DVector::zeros(n);
        let mut c = DVector::zeros(n);
        let mut i = 0;
        let mut j = 0;
        while j < n {
            let p = self.poles[j];
            let r = self.residues[j];
            if p[1].abs() > 0.0 {
                // Pair stored as (Im > 0, its conjugate) consecutively.
                a[(i, i)] = p[0];
                a[(i, i + 1)] = p[1];
                a[(i + 1, i)] = -p[1];
                a[(i + 1, i + 1)] = p[0];
                b[i] = 1.0;
                c[i] = 2.0 * r[0];
                c[i + 1] = 2.0 * r[1];
                i += 2;
                j += 2;
            } else {
                a[(i, i)] = p[0];
                b[i] = 1.0;
                c[i] = r[0];
                i += 1;
                j += 1;
            }
        }
        (a, b, c)
    }
}

/// Fit quality of one kernel, for the [`FitReport`](super::FitReport).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct KernelFitReport {
    /// Which coupling (`Z33 (a0,b0)`, `Z35=Z53 (a1,b1)`, `Z55 (a2,b2)`, `transom`).
    pub name: String,
    /// Order chosen (states); 0 for identically zero data.
    pub order: usize,
    /// R² of the reconstructed A(ω) on the fit grid.
    pub r2_a: f64,
    /// R² of the reconstructed B(ω) on the fit grid.
    pub r2_b: f64,
    /// Jointly identified a_∞.
    pub a_inf: f64,
    /// Tail estimate of a_∞ (a ≈ a_∞ − k/ω² on the upper quarter of the grid), for comparison.
    pub a_inf_tail: f64,
    /// Poles (re, im) \[rad/s\].
    pub poles: Vec<[f64; 2]>,
    /// min over the dense grid (ω_min/10 … 10 ω_max) of Re K̂(jω) / max B (diagonal kernels:
    /// passive iff ≥ −passivity_tol; reported for couplings too).
    pub min_re_k_over_max_b: f64,
    /// |K̂(j ω_min/10)| / max |K̂(jω)| on the dense grid (≤ 0.01 expected).
    pub low_frequency_ratio: f64,
    /// Fit frequency range \[rad/s\].
    pub omega_range_rad_s: [f64; 2],
    /// True when the unconstrained fit of the chosen order broke the bounds on Re K̂ and its
    /// numerator was re-solved by constrained least squares (passivity enforcement).
    #[serde(default)]
    pub passivity_enforced: bool,
}

/// Why a kernel fit was refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FitError {
    /// Too few or invalid frequencies.
    #[error("kernel `{kernel}`: {reason}")]
    BadData {
        /// Kernel name.
        kernel: String,
        /// What is wrong.
        reason: String,
    },
    /// No order up to the maximum reached the required accuracy or passivity.
    #[error(
        "kernel `{kernel}`: no fit of order {min_order}..={max_order} reached R² ≥ {r2_min} for both A and B \
         with passivity (best: order {best_order}, R²(A) = {best_r2_a:.5}, R²(B) = {best_r2_b:.5}, \
         min Re K/max B = {best_min_re:.2e})"
    )]
    NotAccurate {
        /// Kernel name.
        kernel: String,
        /// Lowest order tried.
        min_order: usize,
        /// Highest order tried.
        max_order: usize,
        /// Required R².
        r2_min: f64,
        /// Best order found.
        best_order: usize,
        /// Its R²(A).
        best_r2_a: f64,
        /// Its R²(B).
        best_r2_b: f64,
        /// Its passivity margin.
        best_min_re: f64,
    },
    /// No order produced a model at all: at every order the pole identification failed (an
    /// eigenvalue or SVD iteration reached its cap, or a least-squares system was singular or
    /// not finite). Data of implausible magnitude (a hull of 3e9 m) end here instead of
    /// looping.
    #[error(
        "kernel `{kernel}`: no fit of order {min_order}..={max_order} could be computed: the pole \
         identification failed at every order (an eigenvalue or SVD iteration did not converge \
         within its cap, or the least-squares systems were singular); check that the data are \
         of plausible magnitude"
    )]
    NoModel {
        /// Kernel name.
        kernel: String,
        /// Lowest order tried.
        min_order: usize,
        /// Highest order tried.
        max_order: usize,
    },
}

/// Dense log grid from ω_min/10 to 10 ω_max used for passivity and low-frequency checks.
pub fn dense_grid(omega_min: f64, omega_max: f64, n: usize) -> Vec<f64> {
    let lo = (omega_min / 10.0).ln();
    let hi = (omega_max * 10.0).ln();
    (0..n)
        .map(|i| (lo + (hi - lo) * i as f64 / (n - 1) as f64).exp())
        .collect()
}

fn poly_eval(coef_low_first: &[f64], monic: bool, s: Complex64) -> Complex64 {
    // Σ c_k s^k (+ s^n if monic), Horner.
    let mut acc = if monic {
        Complex64::new(1.0, 0.0)
    } else {
        Complex64::new(0.0, 0.0)
    };
    if !monic && coef_low_first.is_empty() {
        return acc;
    }
    let mut it = coef_low_first.iter().rev();
    if !monic {
        acc = Complex64::new(*it.next().expect("non-empty"), 0.0);
    }
    for c in it {
        acc = acc * s + c;
    }
    acc
}

/// Monic real polynomial coefficients (low first, without the leading 1) from its roots.
fn poly_from_roots(roots: &[Complex64]) -> Vec<f64> {
    let mut c = vec![Complex64::new(1.0, 0.0)];
    for r in roots {
        let mut next = vec![Complex64::new(0.0, 0.0); c.len() + 1];
        for (k, ck) in c.iter().enumerate() {
            next[k + 1] += ck;
            next[k] -= ck * r;
        }
        c = next;
    }
    c.pop();
    c.iter().map(|z| z.re).collect()
}

/// Roots of the monic polynomial s^n + Σ q_k s^k (companion eigenvalues); `None` when the
/// bounded eigenvalue iteration fails.
fn roots(q: &[f64]) -> Option<Vec<Complex64>> {
    let n = q.len();
    if n == 0 {
        return Some(vec![]);
    }
    let mut comp = DMatrix::<f64>::zeros(n, n);
    for i in 1..n {
        comp[(i, i - 1)] = 1.0;
    }
    for i in 0..n {
        comp[(i, n - 1)] = -q[i];
    }
    super::expm::eigenvalues(&comp)
}

struct Data<'a> {
    omega: &'a [f64],
    a: &'a [f64],
    b: &'a [f64],
    scale: f64,
    wa: f64,
    wb: f64,
    sst_a: f64,
    sst_b: f64,
    /// a_∞ given (the section solver's rigid-free-surface limit) instead of identified.
    a_inf_fixed: Option<f64>,
}

impl Data<'_> {
    fn s_hat(&self, i: usize) -> Complex64 {
        Complex64::new(0.0, self.omega[i] / self.scale)
    }
}

/// Iteration cap of the SVD (nalgebra's default, 0, means "no cap": a matrix holding a NaN
/// then never converges — the stall seen on the WPC database).
const SVD_MAX_ITERATIONS: usize = 10_000;

/// Linear least squares min ‖M x − rhs‖ by SVD with column scaling (each column divided by its
/// norm, so the monomial and a∞ columns of very different size are conditioned alike),
/// singular values below 1e-14 of the largest dropped, and an iteration cap. `None` when the
/// system holds a non-finite number, the SVD does not converge within the cap, or the
/// solution is not finite: never loops.
pub(super) fn lstsq(mut m: DMatrix<f64>, rhs: DVector<f64>) -> Option<DVector<f64>> {
    if m.iter().chain(rhs.iter()).any(|v| !v.is_finite()) {
        return None;
    }
    let scale = column_scale(&mut m);
    let svd = nalgebra::SVD::try_new(m, true, true, f64::EPSILON, SVD_MAX_ITERATIONS)?;
    let smax = svd.singular_values.max();
    let y = svd.solve(&rhs, smax * 1e-14).ok()?;
    let x = y.component_mul(&scale);
    x.iter().all(|v| v.is_finite()).then_some(x)
}

/// Divide each column of `m` by its norm (zero columns left alone); returns the factors to
/// multiply the scaled solution by.
fn column_scale(m: &mut DMatrix<f64>) -> DVector<f64> {
    let mut scale = DVector::from_element(m.ncols(), 1.0);
    for (j, mut col) in m.column_iter_mut().enumerate() {
        let nrm = col.norm();
        if nrm > 0.0 {
            col /= nrm;
            scale[j] = 1.0 / nrm;
        }
    }
    scale
}

/// Non-negative least squares min ‖M u − e‖, u ≥ 0 (Lawson & Hanson 1974, Ch. 23), with an
/// iteration cap (3 × columns outer steps); `None` if it does not converge.
fn nnls(m: &DMatrix<f64>, e: &DVector<f64>) -> Option<DVector<f64>> {
    let n = m.ncols();
    let mut u = DVector::<f64>::zeros(n);
    let mut passive = vec![false; n];
    let tol = 1e-12 * m.norm().max(1e-300) * e.norm().max(1e-300);
    let solve_passive = |passive: &[bool]| -> Option<DVector<f64>> {
        let idx: Vec<usize> = (0..n).filter(|&j| passive[j]).collect();
        let sub = DMatrix::from_fn(m.nrows(), idx.len(), |i, k| m[(i, idx[k])]);
        let z = lstsq(sub, e.clone())?;
        let mut full = DVector::zeros(n);
        for (k, &j) in idx.iter().enumerate() {
            full[j] = z[k];
        }
        Some(full)
    };
    for _ in 0..3 * n.max(1) {
        let w = m.transpose() * (e - m * &u);
        let Some((jmax, wmax)) = (0..n)
            .filter(|&j| !passive[j])
            .map(|j| (j, w[j]))
            .max_by(|x, y| x.1.total_cmp(&y.1))
        else {
            return Some(u);
        };
        if wmax <= tol {
            return Some(u);
        }
        passive[jmax] = true;
        let mut inner = 0;
        loop {
            inner += 1;
            if inner > 3 * n.max(1) {
                return None;
            }
            let z = solve_passive(&passive)?;
            if (0..n).filter(|&j| passive[j]).all(|j| z[j] > 0.0) {
                u = z;
                break;
            }
            // Step back to the boundary and release the variables that hit zero.
            let mut alpha = f64::INFINITY;
            for j in (0..n).filter(|&j| passive[j] && z[j] <= 0.0) {
                alpha = alpha.min(u[j] / (u[j] - z[j]));
            }
            u += (z - &u) * alpha;
            for j in 0..n {
                if passive[j] && u[j] <= 1e-15 * u.amax().max(1e-300) {
                    passive[j] = false;
                    u[j] = 0.0;
                }
            }
        }
    }
    None
}

/// Least squares with linear inequality constraints (LSI): min ‖E x − f‖ s.t. G x ≥ h, by
/// reduction to a least-distance problem solved with [`nnls`] (Lawson & Hanson 1974, Ch. 23:
/// E = U Σ Vᵀ, x = V Σ⁻¹ (z + Uᵀ f), min ‖z‖ s.t. G V Σ⁻¹ z ≥ h − G V Σ⁻¹ Uᵀ f). `None` when
/// the constraints are infeasible or a factorisation fails.
pub(super) fn lsi(
    e: &DMatrix<f64>,
    f: &DVector<f64>,
    g: &DMatrix<f64>,
    h: &DVector<f64>,
) -> Option<DVector<f64>> {
    if e.iter()
        .chain(f.iter())
        .chain(g.iter())
        .chain(h.iter())
        .any(|v| !v.is_finite())
    {
        return None;
    }
    let mut es = e.clone();
    let scale = column_scale(&mut es);
    let gs = DMatrix::from_fn(g.nrows(), g.ncols(), |i, j| g[(i, j)] * scale[j]);
    let svd = nalgebra::SVD::try_new(es, true, true, f64::EPSILON, SVD_MAX_ITERATIONS)?;
    let (u, vt) = (svd.u.as_ref()?, svd.v_t.as_ref()?);
    let sv = &svd.singular_values;
    let smax = sv.max();
    let r = sv.iter().filter(|s| **s > smax * 1e-12).count();
    if r == 0 {
        return None;
    }
    // W = V_r Σ_r⁻¹ (n × r), c = U_rᵀ f.
    let w = DMatrix::from_fn(vt.ncols(), r, |i, k| vt[(k, i)] / sv[k]);
    let c = DVector::from_fn(r, |k, _| u.column(k).dot(f));
    let gh = &gs * &w;
    let hh = h - &gh * &c;
    let mc = g.nrows();
    let mut mm = DMatrix::<f64>::zeros(r + 1, mc);
    for j in 0..mc {
        for k in 0..r {
            mm[(k, j)] = gh[(j, k)];
        }
        mm[(r, j)] = hh[j];
    }
    let mut ev = DVector::<f64>::zeros(r + 1);
    ev[r] = 1.0;
    let uu = nnls(&mm, &ev)?;
    let rho = &mm * uu - ev;
    if rho.norm() < 1e-10 || rho[r].abs() < 1e-14 {
        return None; // infeasible
    }
    let z = DVector::from_fn(r, |k, _| -rho[k] / rho[r]);
    let y = w * (z + c);
    let x = y.component_mul(&scale);
    x.iter().all(|v| v.is_finite()).then_some(x)
}

/// One SK fit of order n with a_∞ fixed: returns monic Q coefficients (low first).
fn sk_step(d: &Data, n: usize, a_inf: f64, q_init: &[f64], iters: usize) -> Option<Vec<f64>> {
    let m = d.omega.len();
    let np = n - 1; // p_0..p_{n-2}
    let mut q = q_init.to_vec();
    for _ in 0..iters {
        let mut mat = DMatrix::<f64>::zeros(2 * m, n + np);
        let mut rhs = DVector::<f64>::zeros(2 * m);
        for i in 0..m {
            let s = d.s_hat(i);
            let g = Complex64::new(d.a[i] - a_inf, -d.b[i] / d.omega[i]);
            let qp = poly_eval(&q, true, s);
            let inv = 1.0 / qp;
            let wr = d.wa;
            let wi = d.wb * d.omega[i];
            let mut sk = Complex64::new(1.0, 0.0);
            for k in 0..n {
                let tq = g * sk * inv;
                mat[(2 * i, k)] = wr * tq.re;
                mat[(2 * i + 1, k)] = wi * tq.im;
                if k < np {
                    let tp = -sk * inv;
                    mat[(2 * i, n + k)] = wr * tp.re;
                    mat[(2 * i + 1, n + k)] = wi * tp.im;
                }
                sk *= s;
            }
            let r = -g * sk * inv;
            rhs[2 * i] = wr * r.re;
            rhs[2 * i + 1] = wi * r.im;
        }
        let x = lstsq(mat, rhs)?;
        if x.iter().any(|v| !v.is_finite()) {
            return None;
        }
        q = x.iter().take(n).copied().collect();
    }
    Some(q)
}

/// Reflect unstable poles into the left half plane and clip slow ones (scaled units); `None`
/// when the roots cannot be found.
fn stabilise(q: &[f64], min_decay_hat: f64, zeta_min: f64) -> Option<Vec<Complex64>> {
    Some(canonical(roots(q)?, min_decay_hat, zeta_min))
}

/// Poles reflected into the left half plane, slow ones clipped to −`min_decay_hat`, in the
/// canonical order: pairs (Im > 0, conjugate) sorted by Im, then reals sorted.
pub(super) fn canonical(
    mut r: Vec<Complex64>,
    min_decay_hat: f64,
    zeta_min: f64,
) -> Vec<Complex64> {
    // damping ratio ζ = −Re λ/|λ| ≥ zeta_min: |Re λ| ≥ ζ |Im λ| / √(1 − ζ²)
    let ratio = if zeta_min > 0.0 {
        zeta_min / (1.0 - zeta_min * zeta_min).sqrt()
    } else {
        0.0
    };
    for z in r.iter_mut() {
        let re = -z.re.abs();
        z.re = re.min(-min_decay_hat).min(-ratio * z.im.abs());
    }
    let mut cplx: Vec<Complex64> = r
        .iter()
        .filter(|z| z.im > 1e-10 * z.norm())
        .copied()
        .collect();
    let mut real: Vec<Complex64> = r
        .iter()
        .filter(|z| z.im.abs() <= 1e-10 * z.norm())
        .map(|z| Complex64::new(z.re, 0.0))
        .collect();
    cplx.sort_by(|x, y| x.im.total_cmp(&y.im));
    real.sort_by(|x, y| x.re.total_cmp(&y.re));
    let mut out = Vec::with_capacity(r.len());
    for z in cplx {
        out.push(z);
        out.push(z.conj());
    }
    out.extend(real);
    // If the count does not match (unpaired complex root from round-off), make it real.
    while out.len() < r.len() {
        out.push(Complex64::new(-min_decay_hat.max(1e-3), 0.0));
    }
    out.truncate(r.len());
    out
}

/// Real partial-fraction basis on canonical poles at ŝ: a real pole λ gives 1/(ŝ − λ), a
/// pair (λ, λ̄) gives 1/(ŝ − λ) + 1/(ŝ − λ̄) and j/(ŝ − λ) − j/(ŝ − λ̄), so that real
/// coefficients (θ1, θ2) stand for the residues θ1 ± jθ2.
pub(super) fn pf_basis(poles: &[Complex64], s: Complex64) -> Vec<Complex64> {
    let mut out = Vec::with_capacity(poles.len());
    let j = Complex64::new(0.0, 1.0);
    let mut k = 0;
    while k < poles.len() {
        let l = poles[k];
        if l.im > 0.0 && k + 1 < poles.len() {
            let (u, v) = (1.0 / (s - l), 1.0 / (s - l.conj()));
            out.push(u + v);
            out.push(j * u - j * v);
            k += 2;
        } else {
            out.push(1.0 / (s - l));
            k += 1;
        }
    }
    out
}

/// Vector fitting (Gustavsen & Semlyen 1999) of c(jω) = a − j b/ω ≈ d + Σ ρ_k/(ŝ − λ_k):
/// pole relocation from starting pairs spread over the grid, `iters` times, each a linear LS
/// in the partial-fraction basis (well conditioned at any order, unlike monomials) followed by
/// the zeros of the weighting function σ(s) = 1 + Σ c̃_k φ_k(s) as new poles, kept stable.
/// Returns the canonical scaled poles, or `None` if a step fails.
fn vf_poles(
    d: &Data,
    n: usize,
    iters: usize,
    min_decay_hat: f64,
    zeta_min: f64,
) -> Option<Vec<Complex64>> {
    vf_poles_common(&[d], n, iters, min_decay_hat, zeta_min)
}

/// [`vf_poles`] for several responses on the same grid sharing one set of poles (one
/// weighting function σ, each response its own residues and constant): the common-pole
/// fit of a matrix kernel.
fn vf_poles_common(
    ds: &[&Data],
    n: usize,
    iters: usize,
    min_decay_hat: f64,
    zeta_min: f64,
) -> Option<Vec<Complex64>> {
    let d = ds.first()?;
    let m = d.omega.len();
    let (lo, hi) = (d.omega[0] / d.scale, d.omega[m - 1] / d.scale);
    let mut poles = canonical(vf_start_poles(lo, hi, n), min_decay_hat, zeta_min);
    let nr = ds.len();
    for _ in 0..iters {
        // columns: per response (c_1..c_n, d), then the shared c̃_1..c̃_n
        let nc = nr * (n + 1) + n;
        let sig = nr * (n + 1);
        let mut mat = DMatrix::<f64>::zeros(2 * m * nr, nc);
        let mut rhs = DVector::<f64>::zeros(2 * m * nr);
        for (q, dq) in ds.iter().enumerate() {
            let c0 = q * (n + 1);
            for i in 0..m {
                let row = 2 * (q * m + i);
                let s = dq.s_hat(i);
                let f = Complex64::new(dq.a[i], -dq.b[i] / dq.omega[i]);
                let phi = pf_basis(&poles, s);
                let (wr, wi) = (dq.wa, dq.wb * dq.omega[i]);
                for k in 0..n {
                    mat[(row, c0 + k)] = wr * phi[k].re;
                    mat[(row + 1, c0 + k)] = wi * phi[k].im;
                    let t = -f * phi[k];
                    mat[(row, sig + k)] = wr * t.re;
                    mat[(row + 1, sig + k)] = wi * t.im;
                }
                mat[(row, c0 + n)] = wr;
                rhs[row] = wr * f.re;
                rhs[row + 1] = wi * f.im;
            }
        }
        let x = lstsq(mat, rhs)?;
        let ct: Vec<f64> = (0..n).map(|k| x[sig + k]).collect();
        poles = canonical(sigma_zeros(&poles, &ct)?, min_decay_hat, zeta_min);
    }
    Some(poles)
}

/// Starting poles of vector fitting on the scaled band [lo, hi]: n/2 lightly damped pairs
/// (ζ = 0.01) spread geometrically over the band, and a real pole at its geometric mean
/// when n is odd (Gustavsen & Semlyen 1999).
pub(super) fn vf_start_poles(lo: f64, hi: f64, n: usize) -> Vec<Complex64> {
    let npairs = n / 2;
    let mut poles: Vec<Complex64> = Vec::with_capacity(n);
    for k in 0..npairs {
        let t = if npairs > 1 {
            k as f64 / (npairs - 1) as f64
        } else {
            0.5
        };
        let beta = lo * (hi / lo).powf(t);
        poles.push(Complex64::new(-0.01 * beta, beta));
        poles.push(Complex64::new(-0.01 * beta, -beta));
    }
    if n % 2 == 1 {
        poles.push(Complex64::new(-(lo * hi).sqrt(), 0.0));
    }
    poles
}

/// Zeros of the vector-fitting weight σ(s) = 1 + Σ c̃_k φ_k(s) in the real basis of
/// [`pf_basis`] on the canonical `poles`: the eigenvalues of A − b c̃ᵀ in the real block form
/// (bounded iteration, [`super::expm::eigenvalues`]); `None` when that fails.
pub(super) fn sigma_zeros(poles: &[Complex64], ct: &[f64]) -> Option<Vec<Complex64>> {
    let n = poles.len();
    let mut a = DMatrix::<f64>::zeros(n, n);
    let mut bv = DVector::<f64>::zeros(n);
    let mut k = 0;
    while k < n {
        let l = poles[k];
        if l.im > 0.0 && k + 1 < n {
            a[(k, k)] = l.re;
            a[(k, k + 1)] = l.im;
            a[(k + 1, k)] = -l.im;
            a[(k + 1, k + 1)] = l.re;
            bv[k] = 2.0;
            k += 2;
        } else {
            a[(k, k)] = l.re;
            bv[k] = 1.0;
            k += 1;
        }
    }
    let ct = DVector::from_column_slice(ct);
    let h = a - &bv * ct.transpose();
    if h.iter().any(|v| !v.is_finite()) {
        return None;
    }
    super::expm::eigenvalues(&h)
}

/// With the canonical scaled poles fixed, the LS (optionally bounded on Re K̂) for a_∞ and
/// the residues of c(s) = a_∞ + Σ ρ_k/(ŝ − λ_k) with Σ ρ_k = 0 (so that K = s(c − a_∞) has
/// relative degree 1 and K(0) = 0), in the partial-fraction basis with one coefficient
/// eliminated by the equality. Returns the kernel.
fn pf_kernel(
    d: &Data,
    poles: &[Complex64],
    dense: &[f64],
    lo: &[f64],
    hi: &[f64],
    slack: f64,
) -> Option<RadiationKernel> {
    let n = poles.len();
    let m = d.omega.len();
    // coefficient of each real parameter in Σ ρ_k (a pair contributes 2 θ1)
    let mut ceq = vec![0.0; n];
    let mut k = 0;
    while k < n {
        if poles[k].im > 0.0 && k + 1 < n {
            ceq[k] = 2.0;
            k += 2;
        } else {
            ceq[k] = 1.0;
            k += 1;
        }
    }
    let e_idx = 0; // the first parameter always enters the equality
    let keep: Vec<usize> = (0..n).filter(|&k| k != e_idx).collect();
    let reduced = |phi: &[Complex64]| -> Vec<Complex64> {
        keep.iter()
            .map(|&k| phi[k] - phi[e_idx] * (ceq[k] / ceq[e_idx]))
            .collect()
    };
    let nx = 1 + keep.len();
    let mut e = DMatrix::<f64>::zeros(2 * m, nx);
    let mut f = DVector::<f64>::zeros(2 * m);
    for i in 0..m {
        let psi = reduced(&pf_basis(poles, d.s_hat(i)));
        let (wr, wi) = (d.wa, d.wb * d.omega[i]);
        match d.a_inf_fixed {
            Some(ai) => f[2 * i] = wr * (d.a[i] - ai),
            None => {
                e[(2 * i, 0)] = wr;
                f[2 * i] = wr * d.a[i];
            }
        }
        for (c, p) in psi.iter().enumerate() {
            e[(2 * i, 1 + c)] = wr * p.re;
            e[(2 * i + 1, 1 + c)] = wi * p.im;
        }
        f[2 * i + 1] = wi * (-d.b[i] / d.omega[i]);
    }
    let rows: Vec<Vec<f64>> = dense
        .iter()
        .map(|&w| {
            let psi = reduced(&pf_basis(poles, Complex64::new(0.0, w / d.scale)));
            let jw = Complex64::new(0.0, w);
            std::iter::once(0.0)
                .chain(psi.iter().map(|p| (jw * p).re))
                .collect()
        })
        .collect();
    let x = solve_bounded(&e, &f, &rows, lo, hi, slack, |x| fixed_a_inf(d, x))?;
    let mut theta = vec![0.0; n];
    for (c, &k) in keep.iter().enumerate() {
        theta[k] = x[1 + c];
    }
    theta[e_idx] = -keep.iter().map(|&k| ceq[k] * theta[k]).sum::<f64>() / ceq[e_idx];
    let om = d.scale;
    let mut out_p = Vec::with_capacity(n);
    let mut out_r = Vec::with_capacity(n);
    let mut k = 0;
    while k < n {
        let l = poles[k];
        if l.im > 0.0 && k + 1 < n {
            let rho = Complex64::new(theta[k], theta[k + 1]);
            let r = om * om * rho * l;
            out_p.push([om * l.re, om * l.im]);
            out_r.push([r.re, r.im]);
            out_p.push([om * l.re, -om * l.im]);
            out_r.push([r.re, -r.im]);
            k += 2;
        } else {
            let r = om * om * theta[k] * l.re;
            out_p.push([om * l.re, 0.0]);
            out_r.push([r, 0.0]);
            k += 1;
        }
    }
    Some(RadiationKernel {
        a_inf: x[0],
        poles: out_p,
        residues: out_r,
    })
}

/// With Q fixed, the weighted rows of the linear LS for x = (a_∞, p_0 … p_{n−2}).
fn numerator_rows(d: &Data, q: &[f64]) -> (DMatrix<f64>, DVector<f64>) {
    let m = d.omega.len();
    let n = q.len();
    let np = n - 1;
    let mut mat = DMatrix::<f64>::zeros(2 * m, 1 + np);
    let mut rhs = DVector::<f64>::zeros(2 * m);
    for i in 0..m {
        let s = d.s_hat(i);
        let inv = 1.0 / poly_eval(q, true, s);
        let wr = d.wa;
        let wi = d.wb * d.omega[i];
        // a fixed a_∞ moves to the right-hand side; its column stays zero (the SVD's
        // minimum-norm solution then returns 0 there, replaced by the value in `fixed_a_inf`)
        match d.a_inf_fixed {
            Some(ai) => rhs[2 * i] = wr * (d.a[i] - ai),
            None => {
                mat[(2 * i, 0)] = wr;
                rhs[2 * i] = wr * d.a[i];
            }
        }
        let mut sk = Complex64::new(1.0, 0.0);
        for k in 0..np {
            let t = sk * inv;
            mat[(2 * i, 1 + k)] = wr * t.re;
            mat[(2 * i + 1, 1 + k)] = wi * t.im;
            sk *= s;
        }
        rhs[2 * i + 1] = wi * (-d.b[i] / d.omega[i]);
    }
    (mat, rhs)
}

/// Put a fixed a_∞ into the solution vector x = (a_∞, p …).
fn fixed_a_inf(d: &Data, mut x: DVector<f64>) -> DVector<f64> {
    if let Some(ai) = d.a_inf_fixed {
        x[0] = ai;
    }
    x
}

/// With Q fixed (by its roots), the linear LS for (a_∞, P).
fn numerator_step(d: &Data, q: &[f64]) -> Option<(f64, Vec<f64>)> {
    let (mat, rhs) = numerator_rows(d, q);
    let x = fixed_a_inf(d, lstsq(mat, rhs)?);
    Some((x[0], x.iter().skip(1).copied().collect()))
}

/// Row g(ω) with Re K̂(jω) = g(ω)·x for x = (a_∞, p_0 … p_{n−2}) and Q fixed:
/// K̂(jω) = jω P(ŝ)/Q(ŝ), so g_0 = 0 and g_{1+k} = Re[jω ŝ^k / Q(ŝ)].
fn re_k_row(d: &Data, q: &[f64], omega: f64) -> Vec<f64> {
    let s = Complex64::new(0.0, omega / d.scale);
    let jw_over_q = Complex64::new(0.0, omega) / poly_eval(q, true, s);
    let mut row = vec![0.0; q.len()];
    let mut sk = Complex64::new(1.0, 0.0);
    for v in row.iter_mut().skip(1) {
        *v = (jw_over_q * sk).re;
        sk *= s;
    }
    row
}

/// Bounds lo(ω) ≤ Re K̂(jω) ≤ hi(ω) on the dense grid that a fit must satisfy.
#[derive(Debug, Clone, PartialEq)]
pub enum ReBounds {
    /// No bound (a coupling checked elsewhere).
    Free,
    /// Re K̂(jω) ≥ 0: a passive diagonal kernel.
    Passive,
    /// |Re K̂(jω_i)| ≤ `half_width[i]` at the points ω_i of
    /// `dense_grid(ω_min, ω_max, DENSE_POINTS)` (the coupling of a passive 2×2 matrix:
    /// b1² ≤ b0 b2).
    Band(Vec<f64>),
}

/// Points of the dense passivity grid [`dense_grid`] used by the fits and checks.
pub const DENSE_POINTS: usize = 4000;

/// Rounds of the cutting-plane passivity enforcement before a fit is given up.
pub(super) const PASSIVITY_ROUNDS: usize = 40;

/// Constrained numerator step: with Q fixed, min of the same weighted LS as
/// [`numerator_step`] subject to lo(ω) ≤ Re K̂(jω) ≤ hi(ω) on the dense grid (Re K̂ is linear in
/// the numerator, so this is a linear-inequality LS, see [`solve_bounded`]).
fn constrained_numerator_step(
    d: &Data,
    q: &[f64],
    dense: &[f64],
    lo: &[f64],
    hi: &[f64],
    slack: f64,
) -> Option<(f64, Vec<f64>)> {
    let (e, f) = numerator_rows(d, q);
    let rows: Vec<Vec<f64>> = dense.iter().map(|&w| re_k_row(d, q, w)).collect();
    let x = solve_bounded(&e, &f, &rows, lo, hi, slack, |x| fixed_a_inf(d, x))?;
    Some((x[0], x.iter().skip(1).copied().collect()))
}

/// min ‖E x − f‖ subject to lo_i ≤ g_i·x ≤ hi_i for the rows g_i (one per dense-grid point).
/// Cutting planes: start unconstrained, add the local extremes of the violation as
/// constraints, re-solve with [`lsi`], until every row satisfies its bounds within `slack` or
/// [`PASSIVITY_ROUNDS`] pass (then `None`). `fix` post-processes every solution (a fixed a_∞).
fn solve_bounded(
    e: &DMatrix<f64>,
    f: &DVector<f64>,
    rows: &[Vec<f64>],
    lo: &[f64],
    hi: &[f64],
    slack: f64,
    fix: impl Fn(DVector<f64>) -> DVector<f64>,
) -> Option<DVector<f64>> {
    let mut x = fix(lstsq(e.clone(), f.clone())?);
    let mut active: Vec<(usize, bool)> = Vec::new();
    for _ in 0..PASSIVITY_ROUNDS {
        let vals: Vec<f64> = rows
            .iter()
            .map(|g| g.iter().zip(x.iter()).map(|(a, b)| a * b).sum())
            .collect();
        // violation > 0 where a bound is broken (lower: lo − v, upper: v − hi)
        let viol = |i: usize, lower: bool| {
            if lower {
                lo[i] - vals[i]
            } else {
                vals[i] - hi[i]
            }
        };
        let mut added = false;
        for lower in [true, false] {
            for i in 0..rows.len() {
                let v = viol(i, lower);
                if v.is_nan() || v <= slack {
                    continue;
                }
                let left = i == 0 || viol(i - 1, lower) <= v;
                let right = i + 1 == rows.len() || viol(i + 1, lower) < v;
                if left && right && !active.contains(&(i, lower)) {
                    active.push((i, lower));
                    added = true;
                }
            }
        }
        if !added {
            let ok = (0..rows.len()).all(|i| viol(i, true) <= slack && viol(i, false) <= slack);
            return ok.then_some(x);
        }
        let nc = active.len();
        let mut g = DMatrix::<f64>::zeros(nc, x.len());
        let mut h = DVector::<f64>::zeros(nc);
        for (r, &(i, lower)) in active.iter().enumerate() {
            let sign = if lower { 1.0 } else { -1.0 };
            for (k, v) in rows[i].iter().enumerate() {
                g[(r, k)] = sign * v;
            }
            h[r] = if lower { lo[i] } else { -hi[i] };
        }
        x = fix(lsi(e, f, &g, &h)?);
    }
    None
}

fn kernel_from(d: &Data, a_inf: f64, p: &[f64], poles_hat: &[Complex64]) -> RadiationKernel {
    // K(s) = Ω ŝ P(ŝ)/Q(ŝ) = Σ r_j/(s − Ω λ̂_j), r_j = Ω² λ̂ P(λ̂)/Q'(λ̂).
    let om = d.scale;
    let mut poles = Vec::with_capacity(poles_hat.len());
    let mut residues = Vec::with_capacity(poles_hat.len());
    for (j, &lj) in poles_hat.iter().enumerate() {
        let mut dq = Complex64::new(1.0, 0.0);
        for (k, &lk) in poles_hat.iter().enumerate() {
            if k != j {
                dq *= lj - lk;
            }
        }
        let r = om * om * lj * poly_eval(p, false, lj) / dq;
        poles.push([om * lj.re, om * lj.im]);
        residues.push([r.re, r.im]);
    }
    RadiationKernel {
        a_inf,
        poles,
        residues,
    }
}

fn r2(d: &Data, k: &RadiationKernel) -> (f64, f64) {
    let mut sa = 0.0;
    let mut sb = 0.0;
    for i in 0..d.omega.len() {
        let (a, b) = k.ab(d.omega[i]);
        sa += (a - d.a[i]).powi(2);
        sb += (b - d.b[i]).powi(2);
    }
    (1.0 - sa / d.sst_a, 1.0 - sb / d.sst_b)
}

fn sst(v: &[f64]) -> f64 {
    let mean = v.iter().sum::<f64>() / v.len() as f64;
    v.iter().map(|x| (x - mean).powi(2)).sum()
}

/// Fit one kernel (see the module docs). `diagonal` kernels must also be passive on the
/// dense grid. Returns the kernel and its report, or refuses.
pub fn fit_kernel(
    name: &str,
    omega: &[f64],
    a: &[f64],
    b: &[f64],
    diagonal: bool,
    opts: &FitOptions,
) -> Result<(RadiationKernel, KernelFitReport), FitError> {
    let bounds = if diagonal {
        ReBounds::Passive
    } else {
        ReBounds::Free
    };
    fit_kernel_bounded(name, omega, a, b, &bounds, None, opts)
}

/// [`fit_kernel`] with general bounds on Re K̂(jω) over the dense grid: an order whose
/// unconstrained fit breaks them gets its numerator re-solved by constrained least squares
/// (poles kept), and is accepted if it still reaches R² ≥ `r2_min` for A and B. `a_inf`
/// fixes a_∞ (e.g. the section solver's infinite-frequency limit); `None` identifies it.
pub fn fit_kernel_bounded(
    name: &str,
    omega: &[f64],
    a: &[f64],
    b: &[f64],
    bounds: &ReBounds,
    a_inf: Option<f64>,
    opts: &FitOptions,
) -> Result<(RadiationKernel, KernelFitReport), FitError> {
    fit_impl(name, omega, a, b, bounds, a_inf, None, opts)
}

/// Fit the numerator (and a_∞ unless given) of a kernel whose poles are given (e.g. the
/// poles of the diagonal kernels, for the coupling of a matrix fit), with the same bounds,
/// accuracy requirements and report as [`fit_kernel_bounded`].
#[allow(clippy::too_many_arguments)]
pub fn fit_kernel_on_poles(
    name: &str,
    omega: &[f64],
    a: &[f64],
    b: &[f64],
    bounds: &ReBounds,
    a_inf: Option<f64>,
    poles: &[[f64; 2]],
    opts: &FitOptions,
) -> Result<(RadiationKernel, KernelFitReport), FitError> {
    fit_impl(name, omega, a, b, bounds, a_inf, Some(poles), opts)
}

#[allow(clippy::too_many_arguments)]
fn fit_impl(
    name: &str,
    omega: &[f64],
    a: &[f64],
    b: &[f64],
    bounds: &ReBounds,
    a_inf: Option<f64>,
    given_poles: Option<&[[f64; 2]]>,
    opts: &FitOptions,
) -> Result<(RadiationKernel, KernelFitReport), FitError> {
    let a_inf_fixed = a_inf;
    if a_inf_fixed.is_some_and(|v| !v.is_finite()) {
        return Err(FitError::BadData {
            kernel: name.to_string(),
            reason: "the given a_inf is not finite".into(),
        });
    }
    let diagonal = matches!(bounds, ReBounds::Passive);
    let bad = |reason: String| FitError::BadData {
        kernel: name.to_string(),
        reason,
    };
    let m = omega.len();
    if m != a.len() || m != b.len() {
        return Err(bad("omega, a and b differ in length".into()));
    }
    if omega.iter().any(|w| !(w.is_finite() && *w > 0.0)) || omega.windows(2).any(|w| w[1] <= w[0])
    {
        return Err(bad("frequencies must be finite, > 0 and increasing".into()));
    }
    if a.iter().chain(b).any(|v| !v.is_finite()) {
        return Err(bad("a non-finite coefficient".into()));
    }
    let omega_range = [omega[0], omega[m - 1]];
    let max_b = b.iter().fold(0.0f64, |acc, v| acc.max(v.abs()));
    let max_a = a.iter().fold(0.0f64, |acc, v| acc.max(v.abs()));
    // Tail estimate of a_inf: a ≈ a_inf − k/ω² on the upper quarter.
    let tail_from = (3 * m) / 4;
    let a_inf_tail = tail_a_inf(omega, a, tail_from);
    if max_b == 0.0 && sst(a) <= 1e-24 * (max_a * max_a).max(1e-300) * m as f64 {
        // Identically frequency-independent: pure added mass, no memory.
        let k = RadiationKernel {
            a_inf: a.iter().sum::<f64>() / m as f64,
            poles: vec![],
            residues: vec![],
        };
        let rep = KernelFitReport {
            name: name.into(),
            order: 0,
            r2_a: 1.0,
            r2_b: 1.0,
            a_inf: k.a_inf,
            a_inf_tail,
            poles: vec![],
            min_re_k_over_max_b: 0.0,
            low_frequency_ratio: 0.0,
            omega_range_rad_s: omega_range,
            passivity_enforced: false,
        };
        return Ok((k, rep));
    }
    let min_order = opts.min_order.max(2);
    if m < 2 * opts.max_order.max(min_order) {
        // Need more equations than unknowns (2m rows, 2n unknowns).
        if m < 2 * min_order + 2 {
            return Err(bad(format!(
                "{m} frequencies is too few for an order-{min_order} fit"
            )));
        }
    }
    let sst_a = sst(a).max(1e-30);
    let sst_b = sst(b).max(1e-30);
    let scale = (omega[0] * omega[m - 1]).sqrt();
    let d = Data {
        omega,
        a,
        b,
        scale,
        wa: 1.0 / sst_a.sqrt(),
        wb: 1.0 / sst_b.sqrt(),
        sst_a,
        sst_b,
        a_inf_fixed,
    };
    let dense = dense_grid(omega[0], omega[m - 1], DENSE_POINTS);
    let (lo, hi): (Vec<f64>, Vec<f64>) = match bounds {
        ReBounds::Free => (
            vec![f64::NEG_INFINITY; dense.len()],
            vec![f64::INFINITY; dense.len()],
        ),
        ReBounds::Passive => (vec![0.0; dense.len()], vec![f64::INFINITY; dense.len()]),
        ReBounds::Band(hw) => {
            if hw.len() != dense.len() || hw.iter().any(|v| v.is_nan() || *v < 0.0) {
                return Err(bad(format!(
                    "band bounds need {} values >= 0 on the dense grid",
                    dense.len()
                )));
            }
            (hw.iter().map(|v| -v).collect(), hw.clone())
        }
    };
    // the bounds are met when no point breaks them by more than passivity_tol · max B
    let slack = 0.5 * opts.passivity_tol * max_b.max(1e-300);
    let in_bounds = |k: &RadiationKernel| {
        dense.iter().enumerate().all(|(i, &w)| {
            let re = k.k(w).re;
            re >= lo[i] - 2.0 * slack && re <= hi[i] + 2.0 * slack
        })
    };
    let mut best: Option<(usize, f64, f64, f64)> = None;
    // Accept order n's kernel if it meets every requirement; otherwise remember the best.
    let assess = |n: usize,
                  k: RadiationKernel,
                  enforced: bool,
                  best: &mut Option<(usize, f64, f64, f64)>|
     -> Option<(RadiationKernel, KernelFitReport)> {
        let (r2a, r2b) = r2(&d, &k);
        let mut min_re = f64::INFINITY;
        let mut peak = 0.0f64;
        for &w in &dense {
            let kv = k.k(w);
            min_re = min_re.min(kv.re);
            peak = peak.max(kv.norm());
        }
        let min_re_rel = min_re / max_b.max(1e-300);
        let passive = (!diagonal || min_re_rel >= -opts.passivity_tol) && in_bounds(&k);
        let stable = k
            .poles
            .iter()
            .all(|p| p[0] <= -opts.min_pole_decay_rad_s * (1.0 - 1e-9));
        let finite = k.a_inf.is_finite() && r2a.is_finite() && r2b.is_finite();
        let ok = finite && r2a >= opts.r2_min && r2b >= opts.r2_min && passive && stable;
        let score = if passive {
            r2a.min(r2b)
        } else {
            f64::NEG_INFINITY
        };
        if best.is_none_or(|b| score > b.1.min(b.2) || (b.3 < -opts.passivity_tol && passive)) {
            *best = Some((n, r2a, r2b, min_re_rel));
        }
        ok.then(|| {
            let low = k.k(omega[0] / 10.0).norm() / peak.max(1e-300);
            let rep = KernelFitReport {
                name: name.into(),
                order: n,
                r2_a: r2a,
                r2_b: r2b,
                a_inf: k.a_inf,
                a_inf_tail,
                poles: k.poles.clone(),
                min_re_k_over_max_b: min_re_rel,
                low_frequency_ratio: low,
                omega_range_rad_s: omega_range,
                passivity_enforced: enforced,
            };
            (k, rep)
        })
    };
    let max_order = opts.max_order.min((m - 1) / 2).max(min_order);
    // the monomial SK stage is skipped when the poles are given
    let sk_upper = if given_poles.is_some() {
        min_order - 1
    } else {
        max_order
    };
    for n in min_order..=sk_upper {
        let mut a_inf = a_inf_fixed.unwrap_or(a_inf_tail);
        let mut q = vec![0.0; n];
        q[0] = 1.0; // start from Q = s^n + 1 (weights 1/|Q| of order 1 on the scaled grid)
        let mut kern: Option<RadiationKernel> = None;
        let mut last_poles: Vec<Complex64> = Vec::new();
        for _ in 0..opts.alternations.max(1) {
            let Some(qn) = sk_step(&d, n, a_inf, &q, opts.sk_iterations.max(1)) else {
                break;
            };
            let Some(poles_hat) = stabilise(
                &qn,
                opts.min_pole_decay_rad_s / scale,
                opts.min_pole_damping_ratio,
            ) else {
                break;
            };
            q = poly_from_roots(&poles_hat);
            let Some((ai, p)) = numerator_step(&d, &q) else {
                break;
            };
            a_inf = ai;
            kern = Some(kernel_from(&d, a_inf, &p, &poles_hat));
            last_poles = poles_hat;
        }
        let Some(k) = kern else { continue };
        let (k, enforced) = if in_bounds(&k) {
            (k, false)
        } else {
            // Passivity (or the band) enforced on the numerator, poles kept.
            match constrained_numerator_step(&d, &q, &dense, &lo, &hi, slack) {
                Some((ai, p)) => (kernel_from(&d, ai, &p, &last_poles), true),
                None => continue,
            }
        };
        if let Some(done) = assess(n, k, enforced, &mut best) {
            return Ok(done);
        }
    }
    // Vector fitting (partial-fraction basis): higher orders than the monomial SK fit can
    // reach, for data with sharp features (2-D twin-hull resonances), or the given poles.
    let min_decay_hat = opts.min_pole_decay_rad_s / scale;
    let free_lo = vec![f64::NEG_INFINITY; dense.len()];
    let free_hi = vec![f64::INFINITY; dense.len()];
    let vf_orders = match given_poles {
        Some(p) => p.len()..=p.len(),
        None => min_order..=opts.vf_max_order.min(m - 1).max(min_order),
    };
    let vf_upper = *vf_orders.end();
    for n in vf_orders {
        let poles = match given_poles {
            Some(p) => canonical(
                p.iter()
                    .map(|z| Complex64::new(z[0], z[1]) / scale)
                    .collect(),
                min_decay_hat,
                opts.min_pole_damping_ratio,
            ),
            None => match vf_poles(
                &d,
                n,
                opts.sk_iterations.max(1),
                min_decay_hat,
                opts.min_pole_damping_ratio,
            ) {
                Some(p) => p,
                None => continue,
            },
        };
        let Some(k) = pf_kernel(&d, &poles, &dense, &free_lo, &free_hi, slack) else {
            continue;
        };
        let (k, enforced) = if in_bounds(&k) {
            (k, false)
        } else {
            match pf_kernel(&d, &poles, &dense, &lo, &hi, slack) {
                Some(k) => (k, true),
                None => continue,
            }
        };
        if let Some(done) = assess(n, k, enforced, &mut best) {
            return Ok(done);
        }
    }
    let Some((bo, ba, bb, bm)) = best else {
        return Err(FitError::NoModel {
            kernel: name.into(),
            min_order,
            max_order: max_order.max(vf_upper),
        });
    };
    Err(FitError::NotAccurate {
        kernel: name.into(),
        min_order,
        max_order: max_order.max(vf_upper),
        r2_min: opts.r2_min,
        best_order: bo,
        best_r2_a: ba,
        best_r2_b: bb,
        best_min_re: bm,
    })
}

/// Tail estimate of a_∞: least squares of a ≈ a_∞ − k/ω² on the points from `tail_from`.
pub(super) fn tail_a_inf(omega: &[f64], a: &[f64], tail_from: usize) -> f64 {
    let m = omega.len();
    let rows = (m - tail_from.min(m.saturating_sub(2))).max(2).min(m);
    let start = m - rows;
    let mut mat = DMatrix::<f64>::zeros(rows, 2);
    let mut rhs = DVector::<f64>::zeros(rows);
    for (r, i) in (start..m).enumerate() {
        mat[(r, 0)] = 1.0;
        mat[(r, 1)] = -1.0 / (omega[i] * omega[i]);
        rhs[r] = a[i];
    }
    lstsq(mat, rhs).map(|x| x[0]).unwrap_or(a[m - 1])
}

fn make_data<'a>(
    omega: &'a [f64],
    a: &'a [f64],
    b: &'a [f64],
    a_inf_fixed: Option<f64>,
) -> Data<'a> {
    let m = omega.len();
    let sst_a = sst(a).max(1e-30);
    let sst_b = sst(b).max(1e-30);
    Data {
        omega,
        a,
        b,
        scale: (omega[0] * omega[m - 1]).sqrt(),
        wa: 1.0 / sst_a.sqrt(),
        wb: 1.0 / sst_b.sqrt(),
        sst_a,
        sst_b,
        a_inf_fixed,
    }
}

/// One response of [`fit_matrix_common_poles`].
#[derive(Debug, Clone, Copy)]
pub struct KernelData<'a> {
    /// Kernel name (for reports and errors).
    pub name: &'a str,
    /// a(ω) on the grid.
    pub a: &'a [f64],
    /// b(ω) on the grid.
    pub b: &'a [f64],
    /// Given a_∞, or `None` to identify it.
    pub a_inf: Option<f64>,
}

/// Common-pole fit of the passive 2×2 zero-speed matrix kernel [[K0, −K1], [−K1, K2]] (the
/// heave-pitch strip integrals ∫(1, x, x²)(a, b) dx): vector fitting of the three responses
/// with one set of poles (common-pole vector fitting), then K0 and K2 with Re K̂ ≥ 0 and K1 with
/// |Re K̂1| ≤ √(Re K̂0 Re K̂2) on the dense grid (matrix passivity, linear once K0 and K2 are
/// fixed), each by constrained least squares. Orders `min_order` ..= `vf_max_order`; the
/// first order at which all three reach R² ≥ `r2_min` for A and B is returned. Used when
/// separate fits cannot meet matrix passivity: a coupling fitted on its own poles puts its
/// resonances where the diagonal kernels have none.
pub fn fit_matrix_common_poles(
    omega: &[f64],
    k0: KernelData,
    k1: KernelData,
    k2: KernelData,
    opts: &FitOptions,
) -> Result<([RadiationKernel; 3], [KernelFitReport; 3]), FitError> {
    let m = omega.len();
    let all = [k0, k1, k2];
    for kd in &all {
        if kd.a.len() != m || kd.b.len() != m || kd.a.iter().chain(kd.b).any(|v| !v.is_finite()) {
            return Err(FitError::BadData {
                kernel: kd.name.into(),
                reason: "a, b must be finite, one value per frequency".into(),
            });
        }
    }
    if m < 8
        || omega.iter().any(|w| !(w.is_finite() && *w > 0.0))
        || omega.windows(2).any(|w| w[1] <= w[0])
    {
        return Err(FitError::BadData {
            kernel: k0.name.into(),
            reason: "need >= 8 finite, positive, increasing frequencies".into(),
        });
    }
    let ds: Vec<Data> = all
        .iter()
        .map(|kd| make_data(omega, kd.a, kd.b, kd.a_inf))
        .collect();
    let scale = ds[0].scale;
    let dense = dense_grid(omega[0], omega[m - 1], DENSE_POINTS);
    let max_b: Vec<f64> = all
        .iter()
        .map(|kd| {
            kd.b.iter()
                .fold(0.0f64, |acc, v| acc.max(v.abs()))
                .max(1e-300)
        })
        .collect();
    let inf = vec![f64::INFINITY; dense.len()];
    let zero = vec![0.0; dense.len()];
    let ninf = vec![f64::NEG_INFINITY; dense.len()];
    let min_decay_hat = opts.min_pole_decay_rad_s / scale;
    let min_order = opts.min_order.max(2);
    let max_order = opts.vf_max_order.min(m - 1).max(min_order);
    let mut best: Option<(usize, [f64; 6])> = None;
    let fit_one = |q: usize, poles: &[Complex64], lo: &[f64], hi: &[f64]| {
        let slack = 0.5 * opts.passivity_tol * max_b[q];
        let free = pf_kernel(&ds[q], poles, &dense, &ninf, &inf, slack)?;
        let ok = dense.iter().enumerate().all(|(i, &w)| {
            let re = free.k(w).re;
            re >= lo[i] - 2.0 * slack && re <= hi[i] + 2.0 * slack
        });
        if ok {
            Some((free, false))
        } else {
            pf_kernel(&ds[q], poles, &dense, lo, hi, slack).map(|k| (k, true))
        }
    };
    for n in min_order..=max_order {
        let refs: Vec<&Data> = ds.iter().collect();
        let Some(poles) = vf_poles_common(
            &refs,
            n,
            opts.sk_iterations.max(1),
            min_decay_hat,
            opts.min_pole_damping_ratio,
        ) else {
            continue;
        };
        let Some((f0, e0)) = fit_one(0, &poles, &zero, &inf) else {
            continue;
        };
        let Some((f2, e2)) = fit_one(2, &poles, &zero, &inf) else {
            continue;
        };
        let band: Vec<f64> = dense
            .iter()
            .map(|&w| (f0.k(w).re.max(0.0) * f2.k(w).re.max(0.0)).sqrt() * (1.0 - 1e-9))
            .collect();
        let nband: Vec<f64> = band.iter().map(|v| -v).collect();
        let Some((f1, e1)) = fit_one(1, &poles, &nband, &band) else {
            continue;
        };
        let kerns = [f0, f1, f2];
        let enforced = [e0, e1, e2];
        let mut r2s = [0.0; 6];
        for q in 0..3 {
            let (ra, rb) = r2(&ds[q], &kerns[q]);
            r2s[2 * q] = ra;
            r2s[2 * q + 1] = rb;
        }
        let worst = r2s.iter().copied().fold(f64::INFINITY, f64::min);
        if best.is_none_or(|b| worst > b.1.iter().copied().fold(f64::INFINITY, f64::min)) {
            best = Some((n, r2s));
        }
        let stable = kerns.iter().all(|k| {
            k.a_inf.is_finite()
                && k.poles
                    .iter()
                    .all(|p| p[0] <= -opts.min_pole_decay_rad_s * (1.0 - 1e-9))
        });
        if !(stable && worst >= opts.r2_min) {
            continue;
        }
        let reports: Vec<KernelFitReport> = (0..3)
            .map(|q| {
                let k = &kerns[q];
                let mut min_re = f64::INFINITY;
                let mut peak = 0.0f64;
                for &w in &dense {
                    let kv = k.k(w);
                    min_re = min_re.min(kv.re);
                    peak = peak.max(kv.norm());
                }
                KernelFitReport {
                    name: all[q].name.into(),
                    order: n,
                    r2_a: r2s[2 * q],
                    r2_b: r2s[2 * q + 1],
                    a_inf: k.a_inf,
                    a_inf_tail: tail_a_inf(omega, all[q].a, (3 * m) / 4),
                    poles: k.poles.clone(),
                    min_re_k_over_max_b: min_re / max_b[q],
                    low_frequency_ratio: k.k(omega[0] / 10.0).norm() / peak.max(1e-300),
                    omega_range_rad_s: [omega[0], omega[m - 1]],
                    passivity_enforced: enforced[q],
                }
            })
            .collect();
        let mut it = reports.into_iter();
        if let (Some(r0), Some(r1), Some(r2r)) = (it.next(), it.next(), it.next()) {
            return Ok((kerns, [r0, r1, r2r]));
        }
    }
    let Some((bo, r)) = best else {
        return Err(FitError::NoModel {
            kernel: format!("{} (common-pole matrix fit)", all[0].name),
            min_order,
            max_order,
        });
    };
    // report the kernel with the worst R²
    let q = (0..3)
        .min_by(|&x, &y| {
            r[2 * x]
                .min(r[2 * x + 1])
                .total_cmp(&r[2 * y].min(r[2 * y + 1]))
        })
        .unwrap_or(0);
    Err(FitError::NotAccurate {
        kernel: format!("{} (common-pole matrix fit)", all[q].name),
        min_order,
        max_order,
        r2_min: opts.r2_min,
        best_order: bo,
        best_r2_a: r[2 * q],
        best_r2_b: r[2 * q + 1],
        best_min_re: f64::NAN,
    })
}

/// Sine integral Si(x) for x ≥ 0 (power series below 8, asymptotic expansion above).
fn sine_integral(x: f64) -> f64 {
    if x < 8.0 {
        let mut term = x;
        let mut sum = x;
        let x2 = x * x;
        for n in 1..60 {
            let k = (2 * n + 1) as f64;
            term *= -x2 / ((2 * n) as f64 * k);
            sum += term / k;
            if term.abs() < 1e-17 * sum.abs() {
                break;
            }
        }
        sum
    } else {
        let x2 = x * x;
        let f = (1.0 - 2.0 / x2 + 24.0 / (x2 * x2) - 720.0 / (x2 * x2 * x2)) / x;
        let g = (1.0 - 6.0 / x2 + 120.0 / (x2 * x2) - 5040.0 / (x2 * x2 * x2)) / x2;
        std::f64::consts::FRAC_PI_2 - f * x.cos() - g * x.sin()
    }
}

/// Retardation kernel K(t) = (2/π) ∫₀^∞ B(ω) cos(ωt) dω (Cummins 1962; timedomain.md §1.1) by
/// the trapezoidal rule on the given grid, B linear to 0 below the first frequency, plus the
/// analytic tail of B ≈ β/ω² beyond the last one (β = B_last ω_last², the relative-degree-1
/// asymptote): ∫_Ω^∞ cos(ωt)/ω² dω = cos(Ωt)/Ω − t (π/2 − Si(Ωt)).
pub fn retardation_kernel(omega: &[f64], b: &[f64], t: f64) -> f64 {
    let m = omega.len().min(b.len());
    if m == 0 {
        return 0.0;
    }
    // Segment [0, ω_0] with B rising linearly from 0.
    let mut sum = 0.5 * omega[0] * b[0] * (omega[0] * t).cos();
    for i in 1..m {
        let dw = omega[i] - omega[i - 1];
        sum += 0.5 * dw * (b[i] * (omega[i] * t).cos() + b[i - 1] * (omega[i - 1] * t).cos());
    }
    let big = omega[m - 1];
    let beta = b[m - 1] * big * big;
    let tail = (big * t).cos() / big - t * (std::f64::consts::FRAC_PI_2 - sine_integral(big * t));
    2.0 / std::f64::consts::PI * (sum + beta * tail)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn realisation_matches_partial_fractions() {
        let k = RadiationKernel {
            a_inf: 0.0,
            poles: vec![[-0.3, 1.2], [-0.3, -1.2], [-2.0, 0.0]],
            residues: vec![[0.7, -0.2], [0.7, 0.2], [1.5, 0.0]],
        };
        let (a, b, c) = k.realisation();
        for w in [0.1, 1.0, 3.0] {
            let s = Complex64::new(0.0, w);
            let m = DMatrix::<Complex64>::identity(3, 3) * s - a.map(|v| Complex64::new(v, 0.0));
            let x = m
                .lu()
                .solve(&b.map(|v| Complex64::new(v, 0.0)))
                .expect("regular");
            let y: Complex64 = c.iter().zip(x.iter()).map(|(ci, xi)| xi * *ci).sum();
            assert!((y - k.k(w)).norm() < 1e-12 * k.k(w).norm());
        }
    }

    #[test]
    fn roots_round_trip() {
        let r = vec![
            Complex64::new(-1.0, 2.0),
            Complex64::new(-1.0, -2.0),
            Complex64::new(-0.5, 0.0),
        ];
        let q = poly_from_roots(&r);
        let back = stabilise(&q, 1e-6, 0.0).unwrap();
        let q2 = poly_from_roots(&back);
        for (x, y) in q.iter().zip(&q2) {
            assert!((x - y).abs() < 1e-12);
        }
    }

    #[test]
    fn lstsq_refuses_a_non_finite_system_instead_of_looping() {
        // nalgebra's SVD without an iteration cap never returns on such a matrix
        let mut m = DMatrix::<f64>::from_fn(6, 3, |i, j| (i + 2 * j) as f64);
        m[(2, 1)] = f64::NAN;
        assert!(lstsq(m.clone(), DVector::from_element(6, 1.0)).is_none());
        m[(2, 1)] = f64::INFINITY;
        assert!(lstsq(m, DVector::from_element(6, 1.0)).is_none());
    }

    #[test]
    fn column_scaled_lstsq_solves_badly_scaled_columns() {
        // columns 1e-8 and 1e8 apart; exact solution (1, 2)
        let m = DMatrix::from_row_slice(3, 2, &[1e-8, 1e8, 2e-8, -1e8, 3e-8, 5e8]);
        let x_true = DVector::from_vec(vec![1e16, 2.0]);
        let rhs = &m * &x_true;
        let x = lstsq(m, rhs).unwrap();
        assert!(
            (x[0] / 1e16 - 1.0).abs() < 1e-12 && (x[1] - 2.0).abs() < 1e-12,
            "{x}"
        );
    }

    #[test]
    fn lsi_known_answers() {
        // min |x - (1, 2)|² s.t. x0 + x1 <= 1: projection onto the half plane = (0, 1)
        let e = DMatrix::<f64>::identity(2, 2);
        let f = DVector::from_vec(vec![1.0, 2.0]);
        let g = DMatrix::from_row_slice(1, 2, &[-1.0, -1.0]);
        let h = DVector::from_vec(vec![-1.0]);
        let x = lsi(&e, &f, &g, &h).unwrap();
        assert!(
            (x[0] - 0.0).abs() < 1e-12 && (x[1] - 1.0).abs() < 1e-12,
            "{x}"
        );
        // inactive constraint: the unconstrained solution
        let h = DVector::from_vec(vec![-10.0]);
        let x = lsi(&e, &f, &g, &h).unwrap();
        assert!(
            (x[0] - 1.0).abs() < 1e-12 && (x[1] - 2.0).abs() < 1e-12,
            "{x}"
        );
        // infeasible: x0 >= 1 and x0 <= 0
        let g = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, -1.0, 0.0]);
        let h = DVector::from_vec(vec![1.0, 0.0]);
        assert!(lsi(&e, &f, &g, &h).is_none());
    }

    #[test]
    fn nnls_known_answer() {
        // min |M u − e|, u ≥ 0, with the unconstrained optimum (1, −1): u = (0.5, 0)
        let m = DMatrix::<f64>::identity(2, 2);
        let e = DVector::from_vec(vec![0.5, -1.0]);
        let u = nnls(&m, &e).unwrap();
        assert!((u[0] - 0.5).abs() < 1e-14 && u[1].abs() < 1e-14, "{u}");
    }

    #[test]
    fn passivity_is_enforced_on_a_kernel_whose_free_fit_dips_below_zero() {
        // A smooth passive kernel whose damping has a sharp notch to zero at 1.3 rad/s that
        // the added mass does not follow (not Kramers-Kronig consistent, like the 2-D
        // twin-hull data): the unconstrained fits go negative near the notch.
        let kk = |w: f64| -> Complex64 {
            let s = Complex64::new(0.0, w);
            4.0e3 * s / (s * s + 2.0 * 0.5 * 1.5 * s + 2.25)
        };
        let notch = |w: f64| (w - 1.3).powi(2) / ((w - 1.3).powi(2) + 0.002);
        let omega: Vec<f64> = (0..60)
            .map(|i| 0.1 * (100.0f64).powf(i as f64 / 59.0))
            .collect();
        let a: Vec<f64> = omega.iter().map(|&w| 500.0 + kk(w).im / w).collect();
        let b: Vec<f64> = omega.iter().map(|&w| kk(w).re * notch(w)).collect();
        let dense = dense_grid(omega[0], omega[59], DENSE_POINTS);
        let max_b = b.iter().fold(0.0f64, |m, v| m.max(*v));
        let mut enforced = 0;
        for n in 2..=8 {
            let opts = FitOptions {
                r2_min: 0.9,
                min_order: n,
                max_order: n,
                vf_max_order: n,
                ..FitOptions::default()
            };
            let Ok((k, rep)) = fit_kernel("notch", &omega, &a, &b, true, &opts) else {
                continue;
            };
            enforced += usize::from(rep.passivity_enforced);
            assert!(rep.min_re_k_over_max_b >= -1e-6, "{rep:?}");
            assert!(dense.iter().all(|&w| k.k(w).re >= -1e-6 * max_b), "{rep:?}");
        }
        assert!(enforced >= 1, "no order needed the enforcement");
    }
}
