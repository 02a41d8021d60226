//! # Matrix exponential and exact discretisation
//!
//! `expm` by scaling and squaring with the degree-13 Padé approximant (Higham 2005, Algorithm
//! 2.3, without the lower-degree shortcuts: degree 13 is used at every norm, which costs a few
//! extra products on small matrices and is never less accurate). The number of squarings is
//! `s = max(0, ⌈log2(‖A‖₁/θ13)⌉)` with θ13 = 5.371920351148152 (Higham's Table 2.3), so the
//! Padé approximant is always evaluated where its backward error is below the unit round-off.
//! Generic over real and complex matrices (the wave-forcing integrals need complex ones).
//!
//! `zoh` builds the zero-order-hold discretisation (Φ, Γ) of ẋ = A x + B u by Van Loan's block
//! exponential: `expm([[A, B], [0, 0]] h) = [[Φ, Γ], [0, I]]`.
//!
//! `real_modal` computes the real block-diagonal eigendecomposition A = V Λ V⁻¹ (from the
//! real Schur form and back substitution for the eigenvectors) that the exact stepper uses to
//! run in modal coordinates when V is well conditioned.
//!
//! ## References
//!
//! 1. N. J. Higham, "The scaling and squaring method for the matrix exponential revisited",
//!    *SIAM J. Matrix Anal. Appl.* 26 (2005) 1179-1193, doi:10.1137/04061101X.
//! 2. C. F. Van Loan, "Computing integrals involving the matrix exponential", *IEEE Trans.
//!    Autom. Control* 23 (1978) 395-404, doi:10.1109/TAC.1978.1101743.

use nalgebra::{ComplexField, DMatrix};
use num_complex::Complex64;

/// Coefficients b_0..b_13 of the degree-13 Padé numerator p13(x) = Σ b_j x^j, as printed in
/// Higham (2005), Section 2 (the denominator is p13(−x)).
const PADE13: [f64; 14] = [
    64_764_752_532_480_000.0,
    32_382_376_266_240_000.0,
    7_771_770_303_897_600.0,
    1_187_353_796_428_800.0,
    129_060_195_264_000.0,
    10_559_470_521_600.0,
    670_442_572_800.0,
    33_522_128_640.0,
    1_323_241_920.0,
    40_840_800.0,
    960_960.0,
    16_380.0,
    182.0,
    1.0,
];

/// θ13 of Higham (2005), Table 2.3.
const THETA13: f64 = 5.371_920_351_148_152;

/// Matrix 1-norm (maximum absolute column sum).
pub fn norm1<T: ComplexField<RealField = f64>>(a: &DMatrix<T>) -> f64 {
    (0..a.ncols())
        .map(|j| a.column(j).iter().map(|v| v.clone().modulus()).sum::<f64>())
        .fold(0.0, f64::max)
}

/// Error of [`expm`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ExpmError {
    /// The matrix is not square.
    #[error("matrix exponential needs a square matrix, got {rows}×{cols}")]
    NotSquare {
        /// Rows.
        rows: usize,
        /// Columns.
        cols: usize,
    },
    /// A non-finite entry.
    #[error("matrix exponential of a matrix with a non-finite entry")]
    NonFinite,
    /// The Padé denominator was singular (cannot happen for finite input after scaling).
    #[error("Padé denominator singular in the matrix exponential")]
    Singular,
    /// The 1-norm overflows (entries near the largest f64): e^A is not representable and the
    /// scaling would need more squarings than an f64 exponent has.
    #[error("matrix exponential of a matrix whose 1-norm overflows")]
    NormOverflow,
}

/// Most Francis QR sweeps per state of the bounded eigenvalue iteration ([`eigenvalues`]).
pub const SCHUR_SWEEPS_PER_STATE: usize = 1000;

/// Eigenvalues of the real square matrix `a` by nalgebra's real Schur form, with the QR
/// iteration bounded to [`SCHUR_SWEEPS_PER_STATE`] × n sweeps (nalgebra's unbounded form
/// spins forever on matrices with entries far outside any physical range). `None` when `a`
/// is not square, holds a non-finite entry or the iteration does not converge.
pub fn eigenvalues(a: &DMatrix<f64>) -> Option<Vec<Complex64>> {
    let n = a.nrows();
    if a.ncols() != n || a.iter().any(|v| !v.is_finite()) {
        return None;
    }
    if n == 0 {
        return Some(Vec::new());
    }
    let schur =
        nalgebra::linalg::Schur::try_new(a.clone(), f64::EPSILON, SCHUR_SWEEPS_PER_STATE * n)?;
    let eig: Vec<Complex64> = schur.complex_eigenvalues().iter().copied().collect();
    eig.iter()
        .all(|l| l.re.is_finite() && l.im.is_finite())
        .then_some(eig)
}

/// e^A by scaling and squaring with Padé(13) (Higham 2005).
pub fn expm<T: ComplexField<RealField = f64>>(a: &DMatrix<T>) -> Result<DMatrix<T>, ExpmError> {
    let n = a.nrows();
    if a.ncols() != n {
        return Err(ExpmError::NotSquare {
            rows: n,
            cols: a.ncols(),
        });
    }
    if a.iter().any(|v| !v.clone().is_finite()) {
        return Err(ExpmError::NonFinite);
    }
    if n == 0 {
        return Ok(a.clone());
    }
    let nrm = norm1(a);
    if !nrm.is_finite() {
        return Err(ExpmError::NormOverflow);
    }
    // at most ⌈log2(f64::MAX / θ13)⌉ ≈ 1022 squarings
    let s = if nrm > THETA13 {
        (nrm / THETA13).log2().ceil().max(0.0) as i32
    } else {
        0
    };
    let scale = T::from_real(2f64.powi(-s));
    let a1 = a * scale;
    let b = |i: usize| T::from_real(PADE13[i]);
    let id = DMatrix::<T>::identity(n, n);
    let a2 = &a1 * &a1;
    let a4 = &a2 * &a2;
    let a6 = &a4 * &a2;
    let u_inner = &a6 * (&a6 * b(13) + &a4 * b(11) + &a2 * b(9))
        + &a6 * b(7)
        + &a4 * b(5)
        + &a2 * b(3)
        + &id * b(1);
    let u = &a1 * u_inner;
    let v = &a6 * (&a6 * b(12) + &a4 * b(10) + &a2 * b(8))
        + &a6 * b(6)
        + &a4 * b(4)
        + &a2 * b(2)
        + &id * b(0);
    let p = &v + &u;
    let q = &v - &u;
    let mut r = q.lu().solve(&p).ok_or(ExpmError::Singular)?;
    for _ in 0..s {
        r = &r * &r;
    }
    Ok(r)
}

/// Zero-order-hold discretisation of ẋ = A x + B u at step `h`: returns (Φ = e^{Ah},
/// Γ = ∫₀ʰ e^{Aτ} dτ B) from Van Loan's block exponential.
pub fn zoh(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    h: f64,
) -> Result<(DMatrix<f64>, DMatrix<f64>), ExpmError> {
    let n = a.nrows();
    let m = b.ncols();
    let mut big = DMatrix::<f64>::zeros(n + m, n + m);
    big.view_mut((0, 0), (n, n)).copy_from(&(a * h));
    big.view_mut((0, n), (n, m)).copy_from(&(b * h));
    let e = expm(&big)?;
    Ok((
        e.view((0, 0), (n, n)).into_owned(),
        e.view((0, n), (n, m)).into_owned(),
    ))
}

/// A real block-diagonal eigendecomposition `A = V Λ V⁻¹` (see [`real_modal`]).
///
/// Columns of V come in two groups: first `pairs` complex-conjugate pairs, pair k in columns
/// 2k, 2k+1 = (Re v, Im v) of the eigenvector v of λ_k = σ_k + iω_k (ω_k > 0), so that
/// `A [Re v, Im v] = [Re v, Im v] [[σ, ω], [−ω, σ]]`; then the real eigenvalues, one column
/// each. `lambda` lists one eigenvalue per block in that order (n − pairs entries).
#[derive(Debug, Clone)]
pub struct RealModal {
    /// The modal basis V (n × n), scaled so that `√(‖V‖₁ ‖V‖∞) = 1`, hence ‖V‖₂ ≤ 1 and
    /// ‖V z‖₂ ≤ ‖z‖₂.
    pub v: DMatrix<f64>,
    /// V⁻¹ (LU inverse of `v`).
    pub v_inv: DMatrix<f64>,
    /// Number of complex pairs (the first 2·pairs columns).
    pub pairs: usize,
    /// One eigenvalue per block: the pairs' λ = σ + iω with ω > 0, then the real ones.
    pub lambda: Vec<Complex64>,
    /// cond₁(V) = ‖V‖₁ ‖V⁻¹‖₁.
    pub cond1: f64,
    /// Relative residual ‖A V − V Λ‖₁ / (‖A‖₁ ‖V‖₁).
    pub residual: f64,
}

impl RealModal {
    /// All n eigenvalues (both members of every pair).
    pub fn eigenvalues(&self) -> Vec<Complex64> {
        let mut out = Vec::with_capacity(self.v.nrows());
        for (k, l) in self.lambda.iter().enumerate() {
            out.push(*l);
            if k < self.pairs {
                out.push(l.conj());
            }
        }
        out
    }

    /// The block-diagonal Λ (n × n) of `A = V Λ V⁻¹`.
    pub fn lambda_matrix(&self) -> DMatrix<f64> {
        let n = self.v.nrows();
        let mut m = DMatrix::zeros(n, n);
        for (k, l) in self.lambda.iter().enumerate() {
            if k < self.pairs {
                let i = 2 * k;
                m[(i, i)] = l.re;
                m[(i + 1, i + 1)] = l.re;
                m[(i, i + 1)] = l.im;
                m[(i + 1, i)] = -l.im;
            } else {
                let i = k + self.pairs;
                m[(i, i)] = l.re;
            }
        }
        m
    }
}

/// Solve the 2 × 2 complex system `m w = r` by Gaussian elimination with partial pivoting;
/// a pivot below `smin` in modulus is replaced by `smin` (LAPACK `dlaln2`'s perturbation), so
/// the result is finite and a (near-)defective eigenvalue shows up as a huge, ill-conditioned
/// eigenvector instead of a division by zero.
fn solve2(m: [[Complex64; 2]; 2], r: [Complex64; 2], smin: f64) -> [Complex64; 2] {
    let guard = |p: Complex64| {
        if p.norm() < smin {
            Complex64::new(smin, 0.0)
        } else {
            p
        }
    };
    let (m, r) = if m[1][0].norm() > m[0][0].norm() {
        ([m[1], m[0]], [r[1], r[0]])
    } else {
        (m, r)
    };
    let p0 = guard(m[0][0]);
    let l = m[1][0] / p0;
    let p1 = guard(m[1][1] - l * m[0][1]);
    let w1 = (r[1] - l * r[0]) / p1;
    let w0 = (r[0] - m[0][1] * w1) / p0;
    [w0, w1]
}

/// The real block-diagonal eigendecomposition of `a` (modal form), from nalgebra's real
/// Schur form `A = Q T Qᵀ` and the eigenvectors of the quasi-triangular T by back
/// substitution (the method of LAPACK `dtrevc`: E. Anderson et al., *LAPACK Users' Guide*,
/// 3rd ed., SIAM 1999, §2.4.8; G. H. Golub, C. F. Van Loan, *Matrix Computations*, 4th ed.,
/// §7.6.4), V = Q W. Each complex eigenvector is normalised to unit length and rotated by a
/// phase that makes its real and imaginary parts orthogonal (the best-conditioned real pair
/// basis of its plane); real eigenvectors have unit length. A defective or nearly defective A
/// gives nearly parallel columns, i.e. a huge `cond1`: the caller decides from `cond1` and
/// `residual` whether the form is usable. `None` if the Schur iteration does not converge or
/// V is singular or not finite.
pub fn real_modal(a: &DMatrix<f64>) -> Option<RealModal> {
    let n = a.nrows();
    if a.ncols() != n || n == 0 || a.iter().any(|v| !v.is_finite()) {
        return None;
    }
    let (q, t) = if n == 1 {
        (DMatrix::identity(1, 1), a.clone())
    } else {
        nalgebra::linalg::Schur::try_new(a.clone(), f64::EPSILON, SCHUR_SWEEPS_PER_STATE * n)?
            .unpack()
    };
    // Blocks of T: (start, size).
    let mut blocks = Vec::new();
    let mut i = 0;
    while i < n {
        if i + 1 < n && t[(i + 1, i)] != 0.0 {
            if i + 2 < n && t[(i + 2, i + 1)] != 0.0 {
                return None; // not quasi-triangular: unconverged
            }
            blocks.push((i, 2));
            i += 2;
        } else {
            blocks.push((i, 1));
            i += 1;
        }
    }
    let tnorm = norm1(&t);
    let smin = (f64::EPSILON * tnorm).max(f64::MIN_POSITIVE);
    let tc = |r: usize, c: usize| Complex64::new(t[(r, c)], 0.0);
    // One eigenvector of T per block (for a pair: the eigenvalue with ω > 0).
    let mut pair_vecs: Vec<(Complex64, Vec<Complex64>)> = Vec::new();
    let mut real_vecs: Vec<(Complex64, Vec<Complex64>)> = Vec::new();
    for (bi, &(k, s)) in blocks.iter().enumerate() {
        let mut w = vec![Complex64::new(0.0, 0.0); n];
        let lambda = if s == 1 {
            w[k] = Complex64::new(1.0, 0.0);
            Complex64::new(t[(k, k)], 0.0)
        } else {
            let (a0, b0, c0, d0) = (t[(k, k)], t[(k, k + 1)], t[(k + 1, k)], t[(k + 1, k + 1)]);
            let half = 0.5 * (a0 - d0);
            let disc = half * half + b0 * c0;
            if disc >= 0.0 {
                return None; // a 2 × 2 block with real eigenvalues: not standardised
            }
            let l = Complex64::new(0.5 * (a0 + d0), (-disc).sqrt());
            let row0 = (a0 - l).norm() + b0.abs();
            let row1 = c0.abs() + (d0 - l).norm();
            if row0 >= row1 {
                w[k] = Complex64::new(b0, 0.0);
                w[k + 1] = l - a0;
            } else {
                w[k] = d0 - l;
                w[k + 1] = Complex64::new(-c0, 0.0);
            }
            l
        };
        let end = k + s;
        for &(r, rs) in blocks[..bi].iter().rev() {
            let rhs = |row: usize, w: &[Complex64]| -> Complex64 {
                -(r + rs..end)
                    .map(|j| tc(row, j) * w[j])
                    .fold(Complex64::new(0.0, 0.0), |acc, v| acc + v)
            };
            if rs == 1 {
                let mut p = tc(r, r) - lambda;
                if p.norm() < smin {
                    p = Complex64::new(smin, 0.0);
                }
                w[r] = rhs(r, &w) / p;
            } else {
                let m = [
                    [tc(r, r) - lambda, tc(r, r + 1)],
                    [tc(r + 1, r), tc(r + 1, r + 1) - lambda],
                ];
                let sol = solve2(m, [rhs(r, &w), rhs(r + 1, &w)], smin);
                w[r] = sol[0];
                w[r + 1] = sol[1];
            }
        }
        // v = Q w.
        let mut v: Vec<Complex64> = (0..n)
            .map(|row| {
                (0..end)
                    .map(|j| w[j] * q[(row, j)])
                    .fold(Complex64::new(0.0, 0.0), |acc, x| acc + x)
            })
            .collect();
        let nrm = v.iter().map(|x| x.norm_sqr()).sum::<f64>().sqrt();
        if !(nrm.is_finite() && nrm > 0.0) {
            return None;
        }
        v.iter_mut().for_each(|x| *x /= nrm);
        if s == 2 {
            // Phase making Re v ⟂ Im v: tan 2θ = −2 ur·ui / (ur·ur − ui·ui).
            let (mut rr, mut ii, mut ri) = (0.0, 0.0, 0.0);
            for x in &v {
                rr += x.re * x.re;
                ii += x.im * x.im;
                ri += x.re * x.im;
            }
            let th = 0.5 * (-2.0 * ri).atan2(rr - ii);
            let e = Complex64::from_polar(1.0, th);
            v.iter_mut().for_each(|x| *x *= e);
            pair_vecs.push((lambda, v));
        } else {
            real_vecs.push((lambda, v));
        }
    }
    let pairs = pair_vecs.len();
    let mut vm = DMatrix::<f64>::zeros(n, n);
    let mut lambda = Vec::with_capacity(n - pairs);
    for (k, (l, v)) in pair_vecs.iter().enumerate() {
        for (row, x) in v.iter().enumerate() {
            vm[(row, 2 * k)] = x.re;
            vm[(row, 2 * k + 1)] = x.im;
        }
        lambda.push(*l);
    }
    for (k, (l, v)) in real_vecs.iter().enumerate() {
        for (row, x) in v.iter().enumerate() {
            vm[(row, 2 * pairs + k)] = x.re;
        }
        lambda.push(*l);
    }
    let inf_norm = (0..n)
        .map(|r| vm.row(r).iter().map(|x| x.abs()).sum::<f64>())
        .fold(0.0, f64::max);
    let scale = (norm1(&vm) * inf_norm).sqrt();
    if !(scale.is_finite() && scale > 0.0) {
        return None;
    }
    vm /= scale;
    let v_inv = vm.clone().lu().try_inverse()?;
    if v_inv.iter().any(|x| !x.is_finite()) {
        return None;
    }
    let cond1 = norm1(&vm) * norm1(&v_inv);
    let mut out = RealModal {
        v: vm,
        v_inv,
        pairs,
        lambda,
        cond1,
        residual: 0.0,
    };
    let r = a * &out.v - &out.v * out.lambda_matrix();
    out.residual = norm1(&r) / (norm1(a) * norm1(&out.v)).max(f64::MIN_POSITIVE);
    Some(out)
}

#[cfg(test)]
mod tests {

    #[test]
    fn bounded_eigenvalues_and_overflowing_norms_are_errors_not_hangs() {
        let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -4.0, -0.4]);
        let mut l = eigenvalues(&a).unwrap();
        l.sort_by(|x, y| x.im.total_cmp(&y.im));
        assert!((l[1].re + 0.2).abs() < 1e-12 && (l[1].im - (4.0f64 - 0.04).sqrt()).abs() < 1e-12);
        let mut bad = a.clone();
        bad[(0, 1)] = f64::NAN;
        assert!(eigenvalues(&bad).is_none());
        let huge = DMatrix::from_element(3, 3, 1e308);
        assert_eq!(expm(&huge).unwrap_err(), ExpmError::NormOverflow);
    }

    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn nilpotent_and_rotation_known_answers() {
        let a = DMatrix::from_row_slice(2, 2, &[0.0, 3.0, 0.0, 0.0]);
        let e = expm(&a).unwrap();
        assert_relative_eq!(e[(0, 1)], 3.0, epsilon = 1e-15);
        assert_relative_eq!(e[(0, 0)], 1.0, epsilon = 1e-15);
        let th = 40.0;
        let r = DMatrix::from_row_slice(2, 2, &[0.0, -th, th, 0.0]);
        let e = expm(&r).unwrap();
        assert_relative_eq!(e[(0, 0)], th.cos(), epsilon = 1e-12);
        assert_relative_eq!(e[(1, 0)], th.sin(), epsilon = 1e-12);
    }

    #[test]
    fn complex_diagonal_known_answer() {
        let a = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![
            Complex64::new(-1.0, 2.0),
            Complex64::new(0.5, -30.0),
        ]));
        let e = expm(&a).unwrap();
        let want = Complex64::new(0.5, -30.0).exp();
        assert_relative_eq!((e[(1, 1)] - want).norm(), 0.0, epsilon = 1e-12);
        assert_relative_eq!(e[(0, 1)].norm(), 0.0, epsilon = 1e-15);
    }
}
