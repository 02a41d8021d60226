//! Numerics of the at-speed fit (see the parent module for the decomposition): the data and
//! their transfer-sensitivity weights, common-pole vector fitting of the memory impedance, the
//! residue least squares, the passivity scan and its enforcement by cutting planes.

use super::super::fit::{canonical, lsi, lstsq, pf_basis, sigma_zeros, vf_start_poles};
use super::super::plant::ModelError;
use super::ENTRIES;
use crate::hydro::HydroDatabase;
use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;

/// The at-speed data of a database, checked, with the fit weights.
pub(super) struct Prepared {
    pub(super) omega: Vec<f64>,
    /// A and B per entry and frequency.
    pub(super) a: [Vec<f64>; 4],
    pub(super) b: [Vec<f64>; 4],
    /// The data's motion transfer H = Z⁻¹ per frequency (None where det Z = 0).
    pub(super) h: Vec<Option<[[Complex64; 2]; 2]>>,
    /// Row weights w_q(ω_i) ([`transfer_weights`]).
    pub(super) w: [Vec<f64>; 4],
    /// Frequency scale Ω (geometric mean of the grid's ends).
    pub(super) scale: f64,
    /// Passivity normalisation d_3, d_5 (largest |B33|, |B55|).
    pub(super) d: [f64; 2],
}

pub(super) fn prepare(db: &HydroDatabase) -> Result<Prepared, ModelError> {
    let r = &db.radiation_at_speed;
    if r.len() < 8 {
        return Err(ModelError::Database(format!(
            "`radiation_at_speed` holds {} frequencies; at least 8 are needed for a kernel fit",
            r.len()
        )));
    }
    let omega: Vec<f64> = r.iter().map(|x| x.omega_e_rad_s).collect();
    let a: [Vec<f64>; 4] = std::array::from_fn(|q| r.iter().map(|x| x.a()[q]).collect());
    let b: [Vec<f64>; 4] = std::array::from_fn(|q| r.iter().map(|x| x.b()[q]).collect());
    let h = transfer(db, &omega, &a, &b);
    let w = transfer_weights(&h);
    let dmax = |q: usize| b[q].iter().fold(0.0f64, |m, v| m.max(v.abs())).max(1e-300);
    let m = omega.len();
    Ok(Prepared {
        scale: (omega[0] * omega[m - 1]).sqrt(),
        d: [dmax(0), dmax(3)],
        omega,
        a,
        b,
        h,
        w,
    })
}

/// The data's motion transfer H(ω) = Z(ω)⁻¹, Z = C − ω²(M + A) + iωB (None where Z is
/// singular or not finite).
pub(super) fn transfer(
    db: &HydroDatabase,
    omega: &[f64],
    a: &[Vec<f64>; 4],
    b: &[Vec<f64>; 4],
) -> Vec<Option<[[Complex64; 2]; 2]>> {
    let mass = [[db.mass_kg, 0.0], [0.0, db.i55_kg_m2]];
    let c = [[db.c33, db.c35], [db.c53, db.c55]];
    (0..omega.len())
        .map(|i| {
            let om = omega[i];
            let z = |q: usize| {
                let (j, k, _) = ENTRIES[q];
                Complex64::new(c[j][k] - om * om * (mass[j][k] + a[q][i]), om * b[q][i])
            };
            let det = z(0) * z(3) - z(1) * z(2);
            let h = [[z(3) / det, -z(1) / det], [-z(2) / det, z(0) / det]];
            h.iter()
                .flatten()
                .all(|v| v.re.is_finite() && v.im.is_finite())
                .then_some(h)
        })
        .collect()
}

/// Floor of an off-diagonal transfer |H_jm| in relative errors: 0.3 √(|H_jj| |H_mm|). A
/// coupling transfer contributes to a response in proportion to its size, so its relative
/// accuracy is asked for only down to 30 % of the diagonal scale; without the floor a coupling
/// crossing zero (as H35 of the WPC does) demands unbounded accuracy there (with 10⁻³ the WPC
/// fit at 3.7 m/s did not reach R² = 0.99 at any order).
pub(super) const COUPLING_FLOOR: f64 = 0.3;

pub(super) fn transfer_scale(h: &[[Complex64; 2]; 2], j: usize, m: usize) -> f64 {
    let v = h[j][m].norm();
    if j == m {
        v
    } else {
        v.max(COUPLING_FLOOR * (h[j][j].norm() * h[m][m].norm()).sqrt())
    }
}

/// Row weights of the four entries: an impedance error δZ_kl changes the motion transfer by
/// δH = −H δZ H (first order), so `w_kl = max_{j,m} |H_jk| |H_lm| / |H_jm|` bounds the relative
/// error it causes in any force-to-motion transfer ([`transfer_scale`] floors vanishing
/// couplings). Frequencies where H cannot be formed get the entry's largest weight.
pub(super) fn transfer_weights(h: &[Option<[[Complex64; 2]; 2]>]) -> [Vec<f64>; 4] {
    let mut w: [Vec<f64>; 4] = std::array::from_fn(|_| Vec::with_capacity(h.len()));
    for hi in h {
        for (q, &(k, l, _)) in ENTRIES.iter().enumerate() {
            let v = hi.map_or(f64::NAN, |h| {
                let mut best = 0.0f64;
                for j in 0..2 {
                    for m in 0..2 {
                        best = best.max(h[j][k].norm() * h[l][m].norm() / transfer_scale(&h, j, m));
                    }
                }
                best
            });
            w[q].push(if v.is_finite() && v > 0.0 {
                v
            } else {
                f64::NAN
            });
        }
    }
    for wq in w.iter_mut() {
        let top = wq
            .iter()
            .copied()
            .filter(|v| v.is_finite())
            .fold(0.0, f64::max);
        let top = if top > 0.0 { top } else { 1.0 };
        for v in wq.iter_mut() {
            if !v.is_finite() {
                *v = top;
            }
        }
    }
    w
}

/// Largest first-order relative transfer error max_{j,m} |(H δZ H)_jm| / |H_jm| over the grid
/// for the fitted impedance, and where.
pub(super) fn transfer_error(
    p: &Prepared,
    poles: &[Complex64],
    sols: &[EntrySol; 4],
) -> (f64, f64) {
    let mut worst = (0.0f64, p.omega[0]);
    for i in 0..p.omega.len() {
        let Some(h) = p.h[i] else { continue };
        let w = p.omega[i];
        let dz: Vec<Complex64> = (0..4)
            .map(|q| z_fit(p, poles, &sols[q], w) - p.z(q, i))
            .collect();
        let dz = [[dz[0], dz[1]], [dz[2], dz[3]]];
        for j in 0..2 {
            for m in 0..2 {
                let mut v = Complex64::new(0.0, 0.0);
                for k in 0..2 {
                    for l in 0..2 {
                        v += h[j][k] * dz[k][l] * h[l][m];
                    }
                }
                let e = v.norm() / transfer_scale(&h, j, m);
                if e > worst.0 {
                    worst = (e, w);
                }
            }
        }
    }
    worst
}

/// The fitted impedance Ẑ_q(iω) = G − ω²A∞ + iωB∞ + iω K̂_q(iω).
pub(super) fn z_fit(p: &Prepared, poles: &[Complex64], sol: &EntrySol, w: f64) -> Complex64 {
    Complex64::new(sol.g - w * w * sol.a_inf, w * sol.b_inf)
        + Complex64::new(0.0, w) * k_of(p, poles, &sol.theta, w)
}

impl Prepared {
    pub(super) fn s_hat(&self, i: usize) -> Complex64 {
        Complex64::new(0.0, self.omega[i] / self.scale)
    }

    /// Data impedance Z_q(iω_i) = −ω²A + iωB.
    pub(super) fn z(&self, q: usize, i: usize) -> Complex64 {
        let w = self.omega[i];
        Complex64::new(-w * w * self.a[q][i], w * self.b[q][i])
    }

    /// Memory impedance W = Z + ω²A∞ − iωB∞ for the given limits (0 for a free limit: then the
    /// data less the given parts).
    pub(super) fn w_data(&self, q: usize, a_inf: f64, b_inf: f64) -> Vec<Complex64> {
        (0..self.omega.len())
            .map(|i| {
                let w = self.omega[i];
                self.z(q, i) + Complex64::new(w * w * a_inf, -w * b_inf)
            })
            .collect()
    }
}

/// Vector fitting of the four weighted responses on one common set of poles: the data
/// `f[q] = Z_q` minus the given limits are fitted by σ(s) f(s) ≈ Σ c_k φ_k(s) + d (+ the free
/// limit terms −ω²A∞, iωB∞ of [`Layout`], so a wrong guess of a free limit does not bias the
/// poles), `iters` relocations from [`vf_start_poles`]; returns the canonical scaled poles,
/// `None` if a step fails (singular system, eigenvalue iteration not converged).
pub(super) fn vf_common(
    p: &Prepared,
    f: &[Vec<Complex64>; 4],
    lay: Layout,
    iters: usize,
    min_decay_hat: f64,
    zeta_min: f64,
) -> Option<Vec<Complex64>> {
    let n = lay.n;
    let m = p.omega.len();
    let (lo, hi) = (p.omega[0] / p.scale, p.omega[m - 1] / p.scale);
    let floor = LOW_POLE_FLOOR * lo;
    let mut poles = floor_slow(
        canonical(vf_start_poles(lo, hi, n), min_decay_hat, zeta_min),
        floor,
    );
    let per = lay.cols(); // c_1..c_n, d, [A∞], [B∞]
    let sig = 4 * per;
    for _ in 0..iters {
        let mut mat = DMatrix::<f64>::zeros(8 * m, sig + n);
        let mut rhs = DVector::<f64>::zeros(8 * m);
        for (q, fq) in f.iter().enumerate() {
            for (i, &fv) in fq.iter().enumerate() {
                let row = 2 * (q * m + i);
                let phi = pf_basis(&poles, p.s_hat(i));
                let wt = p.w[q][i];
                let c0 = q * per;
                for k in 0..n {
                    mat[(row, c0 + k)] = wt * phi[k].re;
                    mat[(row + 1, c0 + k)] = wt * phi[k].im;
                    let t = -fv * phi[k];
                    mat[(row, sig + k)] = wt * t.re;
                    mat[(row + 1, sig + k)] = wt * t.im;
                }
                mat[(row, c0 + n)] = wt;
                let w = p.omega[i];
                let mut c = c0 + n + 1;
                if lay.free_a {
                    mat[(row, c)] = -wt * w * w;
                    c += 1;
                }
                if lay.free_b {
                    mat[(row + 1, c)] = wt * w;
                }
                rhs[row] = wt * fv.re;
                rhs[row + 1] = wt * fv.im;
            }
        }
        let x = lstsq(mat, rhs)?;
        let ct: Vec<f64> = (0..n).map(|k| x[sig + k]).collect();
        poles = floor_slow(
            canonical(sigma_zeros(&poles, &ct)?, min_decay_hat, zeta_min),
            floor,
        );
    }
    Some(poles)
}

/// Poles slower than this fraction of the lowest data frequency are moved out to it
/// ([`floor_slow`]). (On the WPC strip data at speed, 1.0 and 2.0 left no fit of R² ≥ 0.99: the
/// data keep the ln(1/ω) trend of the 2-D added mass down to their lowest frequency.)
pub(super) const LOW_POLE_FLOOR: f64 = 0.5;

/// Scale every pole with |λ̂| below `floor` radially out to modulus `floor` (same angle, so
/// pairs stay conjugate and stable): the fit does not invent dynamics more than an octave
/// below the data. Why: the 2-D strip added mass grows like ln(1/ω) as ω → 0, and a free fit
/// follows that trend far below the grid with slow poles, so that Ŵ(0) = G, the plant's static
/// stiffness C + G, would be set by the fit's extrapolation rather than by the data.
pub(super) fn floor_slow(mut poles: Vec<Complex64>, floor: f64) -> Vec<Complex64> {
    for p in poles.iter_mut() {
        let r = p.norm();
        if r < floor {
            *p = if r > 0.0 {
                *p * (floor / r)
            } else {
                Complex64::new(-floor, 0.0)
            };
        }
    }
    poles
}

/// Column layout of one entry's unknowns: G, θ_1..θ_n, then A∞ and B∞ when identified.
#[derive(Clone, Copy)]
pub(super) struct Layout {
    pub(super) n: usize,
    pub(super) free_a: bool,
    pub(super) free_b: bool,
}

impl Layout {
    pub(super) fn cols(&self) -> usize {
        1 + self.n + usize::from(self.free_a) + usize::from(self.free_b)
    }
}

/// Weighted rows (E, f) of entry q for the unknowns of [`Layout`] with the scaled poles fixed:
/// Ẑ = G + ŝ Σ θ_l ψ_l(ŝ) − ω²A∞ + iωB∞, against the data Z (the given limits moved to the
/// right-hand side).
pub(super) fn entry_rows(
    p: &Prepared,
    q: usize,
    poles: &[Complex64],
    lay: Layout,
    a_fixed: f64,
    b_fixed: f64,
) -> (DMatrix<f64>, DVector<f64>) {
    let m = p.omega.len();
    let mut e = DMatrix::<f64>::zeros(2 * m, lay.cols());
    let mut f = DVector::<f64>::zeros(2 * m);
    for i in 0..m {
        let (w, wt) = (p.omega[i], p.w[q][i]);
        let sh = p.s_hat(i);
        let psi = pf_basis(poles, sh);
        let mut target = p.z(q, i);
        e[(2 * i, 0)] = wt;
        for (l, ps) in psi.iter().enumerate() {
            let v = sh * ps;
            e[(2 * i, 1 + l)] = wt * v.re;
            e[(2 * i + 1, 1 + l)] = wt * v.im;
        }
        let mut c = 1 + lay.n;
        if lay.free_a {
            e[(2 * i, c)] = -wt * w * w;
            c += 1;
        } else {
            target += w * w * a_fixed;
        }
        if lay.free_b {
            e[(2 * i + 1, c)] = wt * w;
        } else {
            target -= Complex64::new(0.0, w * b_fixed);
        }
        f[2 * i] = wt * target.re;
        f[2 * i + 1] = wt * target.im;
    }
    (e, f)
}

/// One entry's solution: (G, θ, A∞, B∞).
#[derive(Clone)]
pub(super) struct EntrySol {
    pub(super) g: f64,
    pub(super) theta: Vec<f64>,
    pub(super) a_inf: f64,
    pub(super) b_inf: f64,
}

pub(super) fn unpack(x: &[f64], lay: Layout, a_fixed: f64, b_fixed: f64) -> EntrySol {
    let mut c = 1 + lay.n;
    let a_inf = if lay.free_a {
        c += 1;
        x[c - 1]
    } else {
        a_fixed
    };
    let b_inf = if lay.free_b { x[c] } else { b_fixed };
    EntrySol {
        g: x[0],
        theta: x[1..1 + lay.n].to_vec(),
        a_inf,
        b_inf,
    }
}

/// K̂_q(iω) = (1/Ω) Σ θ_l ψ_l(iω/Ω) of one entry.
pub(super) fn k_of(p: &Prepared, poles: &[Complex64], theta: &[f64], omega: f64) -> Complex64 {
    let psi = pf_basis(poles, Complex64::new(0.0, omega / p.scale));
    psi.iter()
        .zip(theta)
        .map(|(ps, t)| ps * *t)
        .sum::<Complex64>()
        / p.scale
}

/// Smallest eigenvalue and its unit eigenvector of the Hermitian [[a, c], [c̄, b]].
pub(super) fn herm_min(a: f64, b: f64, c: Complex64) -> (f64, [Complex64; 2]) {
    let mean = 0.5 * (a + b);
    let rad = (0.25 * (a - b).powi(2) + c.norm_sqr()).sqrt();
    let lam = mean - rad;
    let one = Complex64::new(1.0, 0.0);
    let zero = Complex64::new(0.0, 0.0);
    if c.norm() <= 1e-14 * (a.abs() + b.abs()).max(1e-300) {
        return (lam, if a <= b { [one, zero] } else { [zero, one] });
    }
    let v1 = [c, Complex64::new(lam - a, 0.0)];
    let v2 = [Complex64::new(lam - b, 0.0), c.conj()];
    let n1 = (v1[0].norm_sqr() + v1[1].norm_sqr()).sqrt();
    let n2 = (v2[0].norm_sqr() + v2[1].norm_sqr()).sqrt();
    let (v, nv) = if n1 >= n2 { (v1, n1) } else { (v2, n2) };
    (lam, [v[0] / nv, v[1] / nv])
}

/// Normalised smallest eigenvalue (and eigenvector) of ½(K + Kᴴ) for K = [[k33, k35], [k53, k55]].
pub(super) fn passivity_of(k: &[Complex64; 4], d: [f64; 2]) -> (f64, [Complex64; 2]) {
    let h12 = 0.5 * (k[1] + k[2].conj()) / (d[0] * d[1]).sqrt();
    herm_min(k[0].re / d[0], k[3].re / d[1], h12)
}

/// Smallest normalised kernel passivity eigenvalue over `grid` and where (with each point's
/// value and eigenvector when `all` is set).
pub(super) type PassivityScan = (f64, f64, Vec<(f64, [Complex64; 2])>);

pub(super) fn scan_passivity(
    p: &Prepared,
    poles: &[Complex64],
    sols: &[EntrySol; 4],
    grid: &[f64],
) -> PassivityScan {
    let mut worst = (f64::INFINITY, 0.0);
    let mut all = Vec::with_capacity(grid.len());
    for &w in grid {
        let k: [Complex64; 4] = std::array::from_fn(|q| k_of(p, poles, &sols[q].theta, w));
        let (lam, v) = passivity_of(&k, p.d);
        if lam < worst.0 {
            worst = (lam, w);
        }
        all.push((lam, v));
    }
    (worst.0, worst.1, all)
}

/// Unconstrained residues (and G, free limits) per entry with the poles fixed.
pub(super) fn solve_free(
    p: &Prepared,
    poles: &[Complex64],
    lay: Layout,
    a_fix: &[f64; 4],
    b_fix: &[f64; 4],
) -> Option<[EntrySol; 4]> {
    let mut out = Vec::with_capacity(4);
    for q in 0..4 {
        let (e, f) = entry_rows(p, q, poles, lay, a_fix[q], b_fix[q]);
        let x = lstsq(e, f)?;
        out.push(unpack(x.as_slice(), lay, a_fix[q], b_fix[q]));
    }
    out.try_into().ok()
}

/// Residues of all four entries re-solved jointly under `Re(vᴴ K̂(iω) v) ≥ floor(ω) + tol` at
/// the cutting planes (ω, v) added where the kernel's smallest normalised eigenvalue falls
/// below its bound `floor` ([`passivity_floor`]) by more than `tol`/2 (v its eigenvector;
/// a frequency may get several cuts as the eigenvector turns), until none is left or
/// [`ENFORCE_ROUNDS`] pass (then `None`).
#[allow(clippy::too_many_arguments)]
pub(super) fn enforce_passivity(
    p: &Prepared,
    poles: &[Complex64],
    lay: Layout,
    a_fix: &[f64; 4],
    b_fix: &[f64; 4],
    start: [EntrySol; 4],
    dense: &[f64],
    floor: &[f64],
    tol: f64,
) -> Option<[EntrySol; 4]> {
    let nc = lay.cols();
    let m = p.omega.len();
    let mut e = DMatrix::<f64>::zeros(8 * m, 4 * nc);
    let mut f = DVector::<f64>::zeros(8 * m);
    for q in 0..4 {
        let (eq, fq) = entry_rows(p, q, poles, lay, a_fix[q], b_fix[q]);
        e.view_mut((2 * m * q, nc * q), (2 * m, nc)).copy_from(&eq);
        f.rows_mut(2 * m * q, 2 * m).copy_from(&fq);
    }
    let mut cuts: Vec<(usize, [Complex64; 2])> = Vec::new();
    let mut sols = start;
    let slack = 0.5 * tol;
    for _ in 0..ENFORCE_ROUNDS {
        let (_, _, vals) = scan_passivity(p, poles, &sols, dense);
        // excess over the bound; cuts at its local minima below −slack and, so that a broad
        // violation is not chased one point per round, at every CUT_STRIDE-th violating point
        let excess: Vec<f64> = vals.iter().zip(floor).map(|(v, f)| v.0 - f).collect();
        let mut added = false;
        for i in 0..excess.len() {
            let e = excess[i];
            if e.is_nan() || e >= -slack {
                continue;
            }
            let left = i == 0 || excess[i - 1] >= e;
            let right = i + 1 == excess.len() || excess[i + 1] > e;
            if !((left && right) || i % CUT_STRIDE == 0) {
                continue;
            }
            // a new cut unless one at this frequency already points the same way
            let v = vals[i].1;
            let known = cuts
                .iter()
                .any(|c| c.0 == i && (c.1[0].conj() * v[0] + c.1[1].conj() * v[1]).norm() > 0.999);
            if !known {
                cuts.push((i, v));
                added = true;
            }
        }
        if !added {
            return within_floor(&vals, floor, tol).then_some(sols);
        }
        // Re(vᴴ K v) = Σ_jk Re(conj(v_j) v_k K_jk), v = D^{-1/2} ṽ, K_jk = (1/Ω) Σ θ ψ.
        let mut g = DMatrix::<f64>::zeros(cuts.len(), 4 * nc);
        for (r, &(i, vt)) in cuts.iter().enumerate() {
            let v = [vt[0] / p.d[0].sqrt(), vt[1] / p.d[1].sqrt()];
            let psi = pf_basis(poles, Complex64::new(0.0, dense[i] / p.scale));
            for (q, &(j, k, _)) in ENTRIES.iter().enumerate() {
                let c = v[j].conj() * v[k] / p.scale;
                for (l, ps) in psi.iter().enumerate() {
                    g[(r, nc * q + 1 + l)] = (c * ps).re;
                }
            }
        }
        // a margin of tol above the bound, so that the neighbours of a cut hold too
        let h = DVector::from_iterator(cuts.len(), cuts.iter().map(|c| floor[c.0] + tol));
        let x = lsi(&e, &f, &g, &h)?;
        let next: Vec<EntrySol> = (0..4)
            .map(|q| unpack(&x.as_slice()[nc * q..nc * (q + 1)], lay, a_fix[q], b_fix[q]))
            .collect();
        sols = next.try_into().ok()?;
    }
    None
}

/// Rounds of the cutting-plane passivity enforcement of the at-speed kernel.
const ENFORCE_ROUNDS: usize = 60;

/// Besides the local minima of the violation, every this-many-th violating point of the dense
/// grid gets a cut.
const CUT_STRIDE: usize = 25;

/// True when every normalised eigenvalue of the scan is at least its floor less `tol`.
pub(super) fn within_floor(vals: &[(f64, [Complex64; 2])], floor: &[f64], tol: f64) -> bool {
    vals.iter().zip(floor).all(|(v, f)| v.0 >= f - tol)
}

/// The data's own kernel K = (W − G)/(iω) with the limits and G of `sols`, as the normalised
/// smallest eigenvalue of ½(K + Kᴴ) at each grid frequency.
pub(super) fn data_kernel_passivity(p: &Prepared, sols: &[EntrySol; 4]) -> Vec<f64> {
    (0..p.omega.len())
        .map(|i| {
            let w = p.omega[i];
            let k: [Complex64; 4] = std::array::from_fn(|q| {
                let s = &sols[q];
                let wq = p.z(q, i) + Complex64::new(w * w * s.a_inf, -w * s.b_inf);
                (wq - s.g) / Complex64::new(0.0, w)
            });
            passivity_of(&k, p.d).0
        })
        .collect()
}

/// The passivity bound of the fit on the dense grid: 0 (strict, K̂ + K̂ᴴ ⪰ 0) where the data's
/// kernel is passive, the data's own (negative) figure where it is not, linear in ln ω between
/// the grid frequencies, held below the grid and decaying like ω⁻² above it (K → 0 there).
/// So a fit of passive data is passive, and a fit of data that are not is no less passive
/// than they are.
pub(super) fn passivity_floor(p: &Prepared, lam_data: &[f64], dense: &[f64]) -> Vec<f64> {
    let m = p.omega.len();
    let low = |v: f64| v.min(0.0);
    dense
        .iter()
        .map(|&w| {
            if w <= p.omega[0] {
                return low(lam_data[0]);
            }
            if w >= p.omega[m - 1] {
                return low(lam_data[m - 1]) * (p.omega[m - 1] / w).powi(2);
            }
            let i = p.omega.partition_point(|&x| x <= w).clamp(1, m - 1);
            let (w0, w1) = (p.omega[i - 1], p.omega[i]);
            let t = (w / w0).ln() / (w1 / w0).ln();
            low(lam_data[i - 1] + t * (lam_data[i] - lam_data[i - 1]))
        })
        .collect()
}

/// Weighted R² of Re Ẑ and Im Ẑ of entry q (the A and B parts of the memory impedance; the
/// means are weighted too), and the largest weighted impedance error.
pub(super) fn entry_quality(
    p: &Prepared,
    q: usize,
    poles: &[Complex64],
    sol: &EntrySol,
    w_data: &[Complex64],
) -> (f64, f64, f64) {
    let m = p.omega.len();
    let wsum: f64 = p.w[q].iter().map(|w| w * w).sum();
    let mean_re = (0..m)
        .map(|i| p.w[q][i].powi(2) * w_data[i].re)
        .sum::<f64>()
        / wsum;
    let mean_im = (0..m)
        .map(|i| p.w[q][i].powi(2) * w_data[i].im)
        .sum::<f64>()
        / wsum;
    let (mut sse_re, mut sse_im, mut sst_re, mut sst_im, mut worst) = (0.0, 0.0, 0.0, 0.0, 0.0f64);
    let mut scale = 0.0f64;
    for (i, wd) in w_data.iter().enumerate() {
        let w = p.omega[i];
        let wt = p.w[q][i];
        let d = z_fit(p, poles, sol, w) - p.z(q, i);
        sse_re += (wt * d.re).powi(2);
        sse_im += (wt * d.im).powi(2);
        sst_re += (wt * (wd.re - mean_re)).powi(2);
        sst_im += (wt * (wd.im - mean_im)).powi(2);
        worst = worst.max(wt * d.norm());
        scale = scale.max(wt * p.z(q, i).norm());
    }
    let r2 = |sse: f64, sst: f64| {
        if sst <= 1e-24 * scale * scale * m as f64 {
            if sse <= 1e-24 * scale * scale * m as f64 {
                1.0
            } else {
                0.0
            }
        } else {
            1.0 - sse / sst
        }
    };
    (r2(sse_re, sst_re), r2(sse_im, sst_im), worst)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hermitian_minimum_and_eigenvector() {
        for (a, b, c) in [
            (2.0, 1.0, Complex64::new(0.3, -0.4)),
            (1.0, 1.0, Complex64::new(0.0, 0.0)),
            (-1.0, 3.0, Complex64::new(0.0, 2.0)),
            (3.0, -1.0, Complex64::new(1e-20, 0.0)),
        ] {
            let (lam, v) = herm_min(a, b, c);
            // H v = λ v
            let hv0 = a * v[0] + c * v[1];
            let hv1 = c.conj() * v[0] + b * v[1];
            assert!((hv0 - lam * v[0]).norm() < 1e-12, "{a} {b} {c}");
            assert!((hv1 - lam * v[1]).norm() < 1e-12, "{a} {b} {c}");
            assert!(((v[0].norm_sqr() + v[1].norm_sqr()) - 1.0).abs() < 1e-12);
            let tr = a + b;
            let det = a * b - c.norm_sqr();
            assert!((lam * lam - tr * lam + det).abs() < 1e-10);
        }
    }
}
