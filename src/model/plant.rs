//! The continuous-time LTI plant, its two constructors, frequency response and export.

use super::diagnose::{describe_modes, UnstableMode};
use super::expm::{zoh, ExpmError};
use super::fit::{
    dense_grid, fit_kernel_bounded, fit_matrix_common_poles, FitError, FitOptions, KernelData,
    KernelFitReport, RadiationKernel, ReBounds, DENSE_POINTS,
};
use crate::hydro::HydroDatabase;
use nalgebra::{DMatrix, Matrix2};
use num_complex::Complex64;
use serde::{Deserialize, Serialize};

/// Index of heave η3 \[m\] in the state (both plants).
pub const STATE_HEAVE: usize = 0;
/// Index of pitch η5 \[rad\] (bow down) in the state.
pub const STATE_PITCH: usize = 1;
/// Index of heave velocity \[m/s\] in the state.
pub const STATE_HEAVE_VEL: usize = 2;
/// Index of pitch rate \[rad/s\] in the state.
pub const STATE_PITCH_RATE: usize = 3;

/// Input 0: external heave force \[N\] (up positive).
pub const INPUT_HEAVE_FORCE: usize = 0;
/// Input 1: external pitch moment \[N·m\] (bow-down positive).
pub const INPUT_PITCH_MOMENT: usize = 1;

/// Output: heave \[m\].
pub const OUT_HEAVE: usize = 0;
/// Output: pitch \[rad\], bow down.
pub const OUT_PITCH: usize = 1;
/// Output: heave velocity \[m/s\].
pub const OUT_HEAVE_VEL: usize = 2;
/// Output: pitch rate \[rad/s\].
pub const OUT_PITCH_RATE: usize = 3;
/// Output: heave acceleration \[m/s²\].
pub const OUT_HEAVE_ACC: usize = 4;
/// Output: pitch acceleration \[rad/s²\].
pub const OUT_PITCH_ACC: usize = 5;
/// Output: radiation heave force other than the added-mass term −A∞η̈ (constant plant:
/// −B(ω_e)η̇) \[N\].
pub const OUT_RAD_FORCE: usize = 6;
/// Output: radiation pitch moment, same split as [`OUT_RAD_FORCE`] \[N·m\].
pub const OUT_RAD_MOMENT: usize = 7;
/// First per-point output; point p has vertical velocity at `OUT_POINTS + 2p` \[m/s\] and
/// vertical acceleration at `OUT_POINTS + 2p + 1` \[m/s²\] (s(x) = η3 − x η5).
pub const OUT_POINTS: usize = 8;

/// A point on the hull where vertical velocity and acceleration are output.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MeasurePoint {
    /// Name (`bow`, `cg`, `stern`, `tfoil`).
    pub name: String,
    /// Longitudinal position from the origin (LCG), forward positive \[m\].
    pub x_m: f64,
}

impl MeasurePoint {
    /// A named point at `x_m`.
    pub fn new(name: &str, x_m: f64) -> Self {
        Self {
            name: name.into(),
            x_m,
        }
    }
}

/// Which model a [`Plant`] is.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum PlantKind {
    /// A(ω_e), B(ω_e) frozen at one encounter frequency (Zhu & Ma 2020 Eq. 10), 4 states.
    ConstantCoefficient {
        /// The frozen |ω_e| \[rad/s\].
        omega_e_rad_s: f64,
    },
    /// Cummins form with fitted zero-speed kernels and exact STF speed maps.
    FluidMemory,
    /// Cummins form fitted directly to at-speed encounter-frequency coefficients
    /// (`radiation_at_speed`): `(M + A∞) η̈ + B∞ η̇ + (C + G) η + ∫K η̇ = F`, see `model::fit_speed`.
    FluidMemoryAtSpeed,
}

/// Which encounter frequency the constant-coefficient plant freezes.
#[derive(Debug, Clone, PartialEq)]
pub enum FrozenFrequency {
    /// A given encounter frequency \[rad/s\] (its modulus is used).
    Given(f64),
    /// The peak of an encounter spectrum given as (ω_e \[rad/s\], S) pairs.
    SpectrumPeak(Vec<(f64, f64)>),
}

/// Errors while building a plant.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ModelError {
    /// The database is inconsistent or unusable.
    #[error("hydrodynamic database: {0}")]
    Database(String),
    /// The requested frequency lies outside the database.
    #[error(
        "encounter frequency {omega_e_rad_s} rad/s outside the database range [{min}, {max}] rad/s"
    )]
    FrequencyOutOfRange {
        /// Requested |ω_e|.
        omega_e_rad_s: f64,
        /// Smallest |ω_e| in the database.
        min: f64,
        /// Largest |ω_e| in the database.
        max: f64,
    },
    /// The encounter spectrum was empty or not finite.
    #[error("encounter spectrum: {0}")]
    Spectrum(String),
    /// A kernel fit was refused.
    #[error(transparent)]
    Fit(#[from] FitError),
    /// The matrix passivity condition K̂ + K̂ᴴ ⪰ 0 failed.
    #[error(
        "fitted radiation matrix not passive: min eigenvalue of the normalised Re K̂(jω) is {min_eig:.3e} at {omega_rad_s} rad/s"
    )]
    NotPassive {
        /// Smallest normalised eigenvalue.
        min_eig: f64,
        /// Where.
        omega_rad_s: f64,
    },
    /// The generalised mass matrix M + A is singular or not positive.
    #[error("mass matrix M + A is not positive definite: {0}")]
    Mass(String),
    /// Matrix exponential failure.
    #[error(transparent)]
    Expm(#[from] ExpmError),
    /// Invalid fit options.
    #[error("fit options: {0}")]
    Options(crate::InvalidInput),
    /// The assembled fluid-memory plant has eigenvalues with Re λ ≥ 0 (the forward-speed
    /// maps are not passive, so a passive fit does not guarantee a stable plant at speed).
    #[error("the fluid-memory plant at U = {speed_mps:.3} m/s is unstable: {}", describe_modes(.modes))]
    Unstable {
        /// Forward speed \[m/s\].
        speed_mps: f64,
        /// The unstable eigenvalues (one per conjugate pair) and their likely causes.
        modes: Vec<UnstableMode>,
    },
}

/// Fit report of the fluid-memory plant (serde, for files and logs).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FitReport {
    /// One entry per fitted kernel.
    pub kernels: Vec<KernelFitReport>,
    /// How A∞ was obtained.
    pub a_inf_method: String,
    /// min over the dense grid of the smallest eigenvalue of D^{-1/2} Re K̂(jω) D^{-1/2} for the
    /// 2×2 zero-speed matrix [[K33, K35], [K53, K55]] (K35 = K53 = −K1), D = diag(max b0, max b2).
    pub matrix_passivity_min_eig: f64,
    /// True when every diagonal kernel and the matrix form are passive.
    pub passive: bool,
    /// Number of states of the plant (4 rigid-body + radiation).
    pub n_states: usize,
    /// Largest real part of the assembled plant's eigenvalues \[rad/s\] (< 0: stable). The
    /// forward-speed terms are not passive, so a fitted plant at speed is not stable by
    /// construction: check this before simulating (a run of an unstable plant stops with
    /// `SimError::Diverged`).
    pub max_pole_real_rad_s: f64,
    /// Options used.
    pub options: FitOptions,
    /// The decomposition, static stiffness and passivity figures of a plant fitted to
    /// at-speed data ([`PlantKind::FluidMemoryAtSpeed`]); absent for the strip-theory plant.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub at_speed: Option<super::fit_speed::SpeedFitReport>,
}

/// Continuous-time LTI heave-pitch plant ẋ = A x + B u, y = C x + D u with named states,
/// inputs and outputs. Inputs are the external heave force and pitch moment (wave excitation
/// and actuator forces are added by the loop); outputs are listed by the `OUT_*` constants.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Plant {
    /// Which model.
    pub kind: PlantKind,
    /// State matrix (n × n).
    pub a: DMatrix<f64>,
    /// Input matrix (n × 2).
    pub b: DMatrix<f64>,
    /// Output matrix (p × n).
    pub c: DMatrix<f64>,
    /// Feed-through (p × 2): non-zero on the acceleration outputs.
    pub d: DMatrix<f64>,
    /// State names.
    pub state_names: Vec<String>,
    /// Input names.
    pub input_names: Vec<String>,
    /// Output names.
    pub output_names: Vec<String>,
    /// Output points.
    pub points: Vec<MeasurePoint>,
    /// Forward speed U \[m/s\].
    pub speed_mps: f64,
    /// Generalised mass M + A∞ (fluid memory) or M + A(ω_e) (constant), row-major 2×2.
    pub mass_matrix: [[f64; 2]; 2],
    /// Restoring C (2×2, row-major) [N/m, N, N, N·m/rad].
    pub restoring: [[f64; 2]; 2],
}

/// State-space matrices in row-major nested arrays.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StateSpaceMatrices {
    /// A (or Φ).
    pub a: Vec<Vec<f64>>,
    /// B (or Γ).
    pub b: Vec<Vec<f64>>,
    /// C.
    pub c: Vec<Vec<f64>>,
    /// D.
    pub d: Vec<Vec<f64>>,
}

/// Plant export for python-control / MATLAB: `ss(A, B, C, D)` and `ss(Φ, Γ, C, D, dt)`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlantExport {
    /// Which model.
    pub kind: PlantKind,
    /// Forward speed \[m/s\].
    pub speed_mps: f64,
    /// Continuous-time matrices.
    pub continuous: StateSpaceMatrices,
    /// Zero-order-hold discretisation at `dt_s` (Φ, Γ, C, D).
    pub discrete: StateSpaceMatrices,
    /// Sample time of `discrete` \[s\].
    pub dt_s: f64,
    /// State names.
    pub state_names: Vec<String>,
    /// Input names.
    pub input_names: Vec<String>,
    /// Output names.
    pub output_names: Vec<String>,
}

fn rows(m: &DMatrix<f64>) -> Vec<Vec<f64>> {
    (0..m.nrows())
        .map(|i| m.row(i).iter().copied().collect())
        .collect()
}

impl Plant {
    /// Number of states.
    pub fn n_states(&self) -> usize {
        self.a.nrows()
    }

    /// Number of outputs.
    pub fn n_outputs(&self) -> usize {
        self.c.nrows()
    }

    /// Eigenvalues of A \[rad/s\] by the bounded Schur iteration; `None` when it does not
    /// converge within its cap (or A is not finite).
    pub fn try_poles(&self) -> Option<Vec<Complex64>> {
        super::expm::eigenvalues(&self.a)
    }

    /// Eigenvalues of A \[rad/s\] ([`try_poles`](Self::try_poles); empty when the eigenvalue
    /// iteration does not converge).
    pub fn poles(&self) -> Vec<Complex64> {
        self.try_poles().unwrap_or_default()
    }

    /// Largest real part of the eigenvalues of A \[rad/s\]; +∞ when they cannot be computed
    /// (so that such a plant is never taken for stable).
    pub fn max_pole_real(&self) -> f64 {
        match self.try_poles() {
            Some(p) => p.iter().map(|l| l.re).fold(f64::NEG_INFINITY, f64::max),
            None => f64::INFINITY,
        }
    }

    /// Index of a named output.
    pub fn output_index(&self, name: &str) -> Option<usize> {
        self.output_names.iter().position(|n| n == name)
    }

    /// Frequency response H(jω) = C (jωI − A)⁻¹ B + D (p × 2), valid for any real ω
    /// (H(−jω) = conj H(jω)).
    pub fn frequency_response(&self, omega: f64) -> Option<DMatrix<Complex64>> {
        let n = self.n_states();
        let a = self.a.map(|v| Complex64::new(-v, 0.0));
        let mut m = a;
        for i in 0..n {
            m[(i, i)] += Complex64::new(0.0, omega);
        }
        let x = m.lu().solve(&self.b.map(|v| Complex64::new(v, 0.0)))?;
        Some(self.c.map(|v| Complex64::new(v, 0.0)) * x + self.d.map(|v| Complex64::new(v, 0.0)))
    }

    /// Response of every output to the complex excitation (F3, F5) per unit wave amplitude at
    /// encounter frequency ω_e: y = H(jω_e) [F3, F5]ᵀ. Heave and pitch RAOs are outputs
    /// [`OUT_HEAVE`] and [`OUT_PITCH`] (divide the pitch by k for the paper's normalisation).
    pub fn wave_response(
        &self,
        omega_e: f64,
        f3: Complex64,
        f5: Complex64,
    ) -> Option<Vec<Complex64>> {
        let h = self.frequency_response(omega_e)?;
        Some(
            (0..h.nrows())
                .map(|i| h[(i, 0)] * f3 + h[(i, 1)] * f5)
                .collect(),
        )
    }

    /// Export with continuous matrices and the ZOH discretisation at `dt_s`.
    pub fn export(&self, dt_s: f64) -> Result<PlantExport, ModelError> {
        let (phi, gamma) = zoh(&self.a, &self.b, dt_s)?;
        Ok(PlantExport {
            kind: self.kind.clone(),
            speed_mps: self.speed_mps,
            continuous: StateSpaceMatrices {
                a: rows(&self.a),
                b: rows(&self.b),
                c: rows(&self.c),
                d: rows(&self.d),
            },
            discrete: StateSpaceMatrices {
                a: rows(&phi),
                b: rows(&gamma),
                c: rows(&self.c),
                d: rows(&self.d),
            },
            dt_s,
            state_names: self.state_names.clone(),
            input_names: self.input_names.clone(),
            output_names: self.output_names.clone(),
        })
    }
}

/// Heave and pitch per unit wave amplitude from the database's own 2×2 impedance at index `i`:
/// `[−ω_e²(M + A) + iω_e B + C] η = F`, coefficients at |ω_e|, signed ω_e (so following-sea
/// components with ω_e < 0 get the conjugate-symmetric response).
pub fn database_rao(db: &HydroDatabase, i: usize) -> Option<[Complex64; 2]> {
    let w = *db.omega_e_rad_s.get(i)?;
    let iw = Complex64::new(0.0, w);
    let w2 = w * w;
    let z = |m: f64, a: f64, b: f64, c: f64| Complex64::new(-w2 * (m + a) + c, 0.0) + iw * b;
    let z33 = z(db.mass_kg, db.a33[i], db.b33[i], db.c33);
    let z35 = z(0.0, db.a35[i], db.b35[i], db.c35);
    let z53 = z(0.0, db.a53[i], db.b53[i], db.c53);
    let z55 = z(db.i55_kg_m2, db.a55[i], db.b55[i], db.c55);
    let det = z33 * z55 - z35 * z53;
    if det.norm() == 0.0 {
        return None;
    }
    let (f3, f5) = (db.f3[i], db.f5[i]);
    Some([(z55 * f3 - z35 * f5) / det, (z33 * f5 - z53 * f3) / det])
}

pub(super) fn check_db(db: &HydroDatabase) -> Result<(), ModelError> {
    if db.format_version != crate::hydro::DATABASE_FORMAT_VERSION {
        return Err(ModelError::Database(format!(
            "format_version {} (this build reads {})",
            db.format_version,
            crate::hydro::DATABASE_FORMAT_VERSION
        )));
    }
    db.check_consistency().map_err(ModelError::Database)?;
    if !(db.mass_kg > 0.0 && db.i55_kg_m2 > 0.0) {
        return Err(ModelError::Database(
            "mass_kg and i55_kg_m2 must be > 0".into(),
        ));
    }
    Ok(())
}

fn names(points: &[MeasurePoint]) -> Vec<String> {
    let mut v: Vec<String> = [
        "heave_m",
        "pitch_rad",
        "heave_vel_mps",
        "pitch_rate_rad_s",
        "heave_acc_mps2",
        "pitch_acc_rad_s2",
        "radiation_force_n",
        "radiation_moment_nm",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    for p in points {
        v.push(format!("vel_z_{}_mps", p.name));
        v.push(format!("acc_z_{}_mps2", p.name));
    }
    v
}

/// Assemble A, B, C, D from: generalised mass `mt`, restoring `c`, the 2 × n radiation force
/// rows `r` (non-acceleration hydrodynamic force as a function of the state), and the
/// radiation-state rows (`n − 4` rows of A for the extra states).
#[allow(clippy::too_many_arguments)]
pub(super) fn assemble(
    kind: PlantKind,
    mt: Matrix2<f64>,
    c: Matrix2<f64>,
    r: &DMatrix<f64>,
    extra_rows: &DMatrix<f64>,
    state_names: Vec<String>,
    points: &[MeasurePoint],
    speed: f64,
) -> Result<Plant, ModelError> {
    let n = r.ncols();
    if mt.determinant() <= 0.0 || mt[(0, 0)] <= 0.0 || !mt.iter().all(|v| v.is_finite()) {
        return Err(ModelError::Mass(format!("{mt:?}")));
    }
    let minv = mt
        .try_inverse()
        .ok_or_else(|| ModelError::Mass("singular".into()))?;
    // Force rows: F(x) = r x − C η.
    let mut f = r.clone();
    for i in 0..2 {
        for j in 0..2 {
            f[(i, j)] -= c[(i, j)];
        }
    }
    let minv_d = DMatrix::from_iterator(2, 2, minv.iter().copied());
    let acc = &minv_d * &f; // 2 × n
    let mut a = DMatrix::zeros(n, n);
    a[(0, 2)] = 1.0;
    a[(1, 3)] = 1.0;
    a.view_mut((2, 0), (2, n)).copy_from(&acc);
    if n > 4 {
        a.view_mut((4, 0), (n - 4, n)).copy_from(extra_rows);
    }
    let mut b = DMatrix::zeros(n, 2);
    b.view_mut((2, 0), (2, 2)).copy_from(&minv_d);
    let p = OUT_POINTS + 2 * points.len();
    let mut cm = DMatrix::zeros(p, n);
    let mut dm = DMatrix::zeros(p, 2);
    for k in 0..4 {
        cm[(k, k)] = 1.0;
    }
    cm.view_mut((OUT_HEAVE_ACC, 0), (2, n)).copy_from(&acc);
    dm.view_mut((OUT_HEAVE_ACC, 0), (2, 2)).copy_from(&minv_d);
    cm.view_mut((OUT_RAD_FORCE, 0), (2, n)).copy_from(r);
    for (q, pt) in points.iter().enumerate() {
        let iv = OUT_POINTS + 2 * q;
        cm[(iv, STATE_HEAVE_VEL)] = 1.0;
        cm[(iv, STATE_PITCH_RATE)] = -pt.x_m;
        for j in 0..n {
            cm[(iv + 1, j)] = acc[(0, j)] - pt.x_m * acc[(1, j)];
        }
        for j in 0..2 {
            dm[(iv + 1, j)] = minv_d[(0, j)] - pt.x_m * minv_d[(1, j)];
        }
    }
    if a.iter().any(|v| !v.is_finite()) {
        return Err(ModelError::Database("non-finite plant matrix".into()));
    }
    Ok(Plant {
        kind,
        a,
        b,
        c: cm,
        d: dm,
        state_names,
        input_names: vec!["heave_force_n".into(), "pitch_moment_nm".into()],
        output_names: names(points),
        points: points.to_vec(),
        speed_mps: speed,
        mass_matrix: [[mt[(0, 0)], mt[(0, 1)]], [mt[(1, 0)], mt[(1, 1)]]],
        restoring: [[c[(0, 0)], c[(0, 1)]], [c[(1, 0)], c[(1, 1)]]],
    })
}

pub(super) fn rigid_names() -> Vec<String> {
    ["heave_m", "pitch_rad", "heave_vel_mps", "pitch_rate_rad_s"]
        .iter()
        .map(|s| s.to_string())
        .collect()
}

/// Linear interpolation of the database coefficients at |ω_e| = `w` (pairs sorted by |ω_e|;
/// following-sea folds give repeated |ω_e| with equal coefficients).
fn interpolate(db: &HydroDatabase, w: f64) -> Result<[f64; 8], ModelError> {
    let mut idx: Vec<usize> = (0..db.len()).collect();
    idx.sort_by(|&i, &j| {
        db.omega_e_rad_s[i]
            .abs()
            .total_cmp(&db.omega_e_rad_s[j].abs())
    });
    let we = |i: usize| db.omega_e_rad_s[i].abs();
    let vals = |i: usize| {
        [
            db.a33[i], db.a35[i], db.a53[i], db.a55[i], db.b33[i], db.b35[i], db.b53[i], db.b55[i],
        ]
    };
    let (Some(&first), Some(&last)) = (idx.first(), idx.last()) else {
        return Err(ModelError::Database("no frequencies".into()));
    };
    if !(w >= we(first) && w <= we(last)) {
        return Err(ModelError::FrequencyOutOfRange {
            omega_e_rad_s: w,
            min: we(first),
            max: we(last),
        });
    }
    for pair in idx.windows(2) {
        let (i, j) = (pair[0], pair[1]);
        if w >= we(i) && w <= we(j) {
            let span = we(j) - we(i);
            let t = if span > 0.0 { (w - we(i)) / span } else { 0.0 };
            let (vi, vj) = (vals(i), vals(j));
            let mut out = [0.0; 8];
            for k in 0..8 {
                out[k] = vi[k] + t * (vj[k] - vi[k]);
            }
            return Ok(out);
        }
    }
    Ok(vals(first))
}

/// Constant-coefficient plant (Zhu & Ma 2020, Eq. 10): `(M + A(ω_e)) η̈ + B(ω_e) η̇ + C η = u`
/// with A, B the database's STF coefficients (speed terms included as the database has them)
/// linearly interpolated at |ω_e|. 4 states [η3, η5, η̇3, η̇5].
pub fn constant_coefficient(
    db: &HydroDatabase,
    frequency: &FrozenFrequency,
    points: &[MeasurePoint],
) -> Result<Plant, ModelError> {
    check_db(db)?;
    let w = match frequency {
        FrozenFrequency::Given(w) => w.abs(),
        FrozenFrequency::SpectrumPeak(pairs) => {
            let best = pairs
                .iter()
                .filter(|(w, s)| w.is_finite() && s.is_finite())
                .max_by(|x, y| x.1.total_cmp(&y.1))
                .ok_or_else(|| ModelError::Spectrum("no finite (ω_e, S) pair".into()))?;
            best.0.abs()
        }
    };
    let v = interpolate(db, w)?;
    let mt = Matrix2::new(db.mass_kg + v[0], v[1], v[2], db.i55_kg_m2 + v[3]);
    let c = Matrix2::new(db.c33, db.c35, db.c53, db.c55);
    let mut r = DMatrix::zeros(2, 4);
    r[(0, 2)] = -v[4];
    r[(0, 3)] = -v[5];
    r[(1, 2)] = -v[6];
    r[(1, 3)] = -v[7];
    assemble(
        PlantKind::ConstantCoefficient { omega_e_rad_s: w },
        mt,
        c,
        &r,
        &DMatrix::zeros(0, 4),
        rigid_names(),
        points,
        db.speed_mps,
    )
}

/// The fitted zero-speed kernels of a fluid-memory plant.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FittedKernels {
    /// K0 from (a0, b0): Z33 at zero speed.
    pub k0: RadiationKernel,
    /// K1 from (a1, b1): Z35 = Z53 = −K1 at zero speed.
    pub k1: RadiationKernel,
    /// K2 from (a2, b2): Z55.
    pub k2: RadiationKernel,
    /// KA from the transom sectional (a_A, b_A); `None` for a pointed stern or U = 0.
    pub transom: Option<RadiationKernel>,
}

/// Fit the zero-speed kernels of `db.radiation` and check matrix passivity.
pub fn fit_kernels(
    db: &HydroDatabase,
    opts: &FitOptions,
) -> Result<(FittedKernels, Vec<KernelFitReport>, f64), ModelError> {
    opts.validate().map_err(ModelError::Options)?;
    let r = &db.radiation;
    if r.len() < 8 {
        return Err(ModelError::Database(format!(
            "`radiation` holds {} frequencies; at least 8 are needed for a kernel fit",
            r.len()
        )));
    }
    let om: Vec<f64> = r.iter().map(|s| s.omega_rad_s).collect();
    let col = |f: fn(&crate::hydro::StripIntegrals) -> f64| r.iter().map(f).collect::<Vec<_>>();
    let (a0, b0) = (col(|s| s.a0), col(|s| s.b0));
    let (a1, b1) = (col(|s| s.a1), col(|s| s.b1));
    let (a2, b2) = (col(|s| s.a2), col(|s| s.b2));
    let (aa, ba) = (col(|s| s.a_transom), col(|s| s.b_transom));
    // A∞ from the section solver's rigid-free-surface limit when the database has it (the
    // strip data often stop well before A(ω) has settled, e.g. at ~25 rad/s on the WPC model
    // where 16 panels per side no longer resolve the waves); identified jointly otherwise.
    let a_inf = db.a_infinite.filter(|_| opts.a_inf_from_database);
    let ai = |i: usize| a_inf.map(|v| v[i]);
    let dense = dense_grid(om[0], om[om.len() - 1], DENSE_POINTS);
    let separate = || -> Result<_, FitError> {
        let (k0, r0) = fit_kernel_bounded(
            "Z33 (a0,b0)",
            &om,
            &a0,
            &b0,
            &ReBounds::Passive,
            ai(0),
            opts,
        )?;
        let (k2, r2) = fit_kernel_bounded(
            "Z55 (a2,b2)",
            &om,
            &a2,
            &b2,
            &ReBounds::Passive,
            ai(2),
            opts,
        )?;
        // The coupling may vanish identically (fore-aft symmetric hull).
        let scale1 = (a0.iter().fold(0.0f64, |m, v| m.max(v.abs()))
            * a2.iter().fold(0.0f64, |m, v| m.max(v.abs())))
        .sqrt();
        let tiny = |v: &[f64], s: f64| v.iter().all(|x| x.abs() <= 1e-12 * s);
        let (k1, r1) = if tiny(&a1, scale1) && tiny(&b1, scale1.max(1e-300)) {
            let k = RadiationKernel {
                a_inf: 0.0,
                poles: vec![],
                residues: vec![],
            };
            let rep = KernelFitReport {
                name: "Z35=Z53 (a1,b1)".into(),
                order: 0,
                r2_a: 1.0,
                r2_b: 1.0,
                a_inf: 0.0,
                a_inf_tail: 0.0,
                poles: vec![],
                min_re_k_over_max_b: 0.0,
                low_frequency_ratio: 0.0,
                omega_range_rad_s: [om[0], om[om.len() - 1]],
                passivity_enforced: false,
            };
            (k, rep)
        } else {
            // Matrix passivity of [[K0, −K1], [−K1, K2]] with K0, K2 fixed is the linear band
            // |Re K1| ≤ √(Re K0 · Re K2) on the dense grid (the data obey b1² ≤ b0 b2 by
            // Cauchy-Schwarz, b(x) ≥ 0).
            let band: Vec<f64> = dense
                .iter()
                .map(|&w| (k0.k(w).re.max(0.0) * k2.k(w).re.max(0.0)).sqrt() * (1.0 - 1e-9))
                .collect();
            fit_kernel_bounded(
                "Z35=Z53 (a1,b1)",
                &om,
                &a1,
                &b1,
                &ReBounds::Band(band),
                ai(1),
                opts,
            )?
        };
        Ok(([k0, k1, k2], [r0, r1, r2]))
    };
    // Separate fits first (each kernel its own poles and order); if one is refused, the
    // common-pole matrix fit (all three on one set of poles, passivity of the 2×2 matrix
    // enforced), and if that fails too, the separate fit's error.
    let ([k0, k1, k2], [r0, r1, r2]) = match separate() {
        Ok(v) => v,
        Err(first) => fit_matrix_common_poles(
            &om,
            KernelData {
                name: "Z33 (a0,b0)",
                a: &a0,
                b: &b0,
                a_inf: ai(0),
            },
            KernelData {
                name: "Z35=Z53 (a1,b1)",
                a: &a1,
                b: &b1,
                a_inf: ai(1),
            },
            KernelData {
                name: "Z55 (a2,b2)",
                a: &a2,
                b: &b2,
                a_inf: ai(2),
            },
            opts,
        )
        .map_err(|second| match (&first, &second) {
            (FitError::NotAccurate { .. }, FitError::NotAccurate { .. }) => second,
            _ => first,
        })?,
    };
    let mut reports = vec![r0, r1, r2];
    let transom = if db.speed_mps != 0.0 && aa.iter().chain(&ba).any(|v| *v != 0.0) {
        let (k, rep) = fit_kernel_bounded(
            "transom (a_A,b_A)",
            &om,
            &aa,
            &ba,
            &ReBounds::Passive,
            None,
            opts,
        )?;
        reports.push(rep);
        Some(k)
    } else {
        None
    };
    // Matrix passivity on the dense grid, normalised by D = diag(max b0, max b2).
    let d0 = b0.iter().fold(0.0f64, |m, v| m.max(v.abs())).max(1e-300);
    let d2 = b2.iter().fold(0.0f64, |m, v| m.max(v.abs())).max(1e-300);
    let mut min_eig = f64::INFINITY;
    let mut at = 0.0;
    for &w in &dense {
        let p = k0.k(w).re / d0;
        let q = k2.k(w).re / d2;
        let o = -k1.k(w).re / (d0 * d2).sqrt();
        let mean = 0.5 * (p + q);
        let rad = (0.25 * (p - q).powi(2) + o * o).sqrt();
        let e = mean - rad;
        if e < min_eig {
            min_eig = e;
            at = w;
        }
    }
    if min_eig < -opts.passivity_tol {
        return Err(ModelError::NotPassive {
            min_eig,
            omega_rad_s: at,
        });
    }
    Ok((
        FittedKernels {
            k0,
            k1,
            k2,
            transom,
        },
        reports,
        min_eig,
    ))
}

/// R² of A(ω) and B(ω) that the scenario plants aim for (`ridecontrol run`, `model` and the
/// time-domain design evaluator; see [`fluid_memory_targeted`]). Tighter than the acceptance
/// floor 0.99 of [`FitOptions::r2_min`] because R² ≥ 0.99 of the strip integrals does not
/// give the RAOs within 2 %: on the WPC at 3.7 m/s (2 × demihull sections, the scenario's
/// `"interaction": "auto"`) the 0.99 fits (order 3, 19 states) leave 6-10 % on the heave RAO
/// at ω_e 10-11 rad/s, at the pitch resonance and in the encounter spectrum's peak; the
/// 0.999 fits (orders 5-6, 30 states) reproduce the strip RAOs within 2 % / 3° from 2.6 to
/// 30 rad/s (tests/model_fit_wpc.rs).
pub const PLANT_R2_TARGET: f64 = 0.999;

/// [`fluid_memory`] with the R² target `r2_target` tried first (when it is above
/// `opts.r2_min`); only when no fit reaches the target (sharp 2-D resonances of coupled
/// twin-hull sections, for example) is the plant of `opts` itself, the acceptance floor,
/// returned. The report's `options.r2_min` says which was used. The plant may be unstable
/// (check [`FitReport::max_pole_real_rad_s`], or [`diagnose_instability`](super::diagnose_instability)): an unstable
/// target fit is returned as it is, not replaced by a floor fit that happens to be stable.
/// Why: above about 4.5 m/s on the WPC (Fn 0.73, 2 × demihull sections) the target fit
/// diverges statically, the Munk-type U²·A⁰(ω → 0) of the 2-D strip added mass (which grows
/// without bound as ω → 0, where strip theory is not valid) exceeding C55, while the floor
/// fit, extrapolating a smaller zero-frequency added mass, stays stable up to 5.5 m/s: its
/// stability there is an artefact of the fit, not a property of the strip model. (The same
/// strip data fitted directly at speed, without the maps, diverge between 4.5 and 5.0 m/s
/// too: tests/model_fit_wpc.rs.)
pub fn fluid_memory_targeted(
    db: &HydroDatabase,
    opts: &FitOptions,
    r2_target: f64,
    points: &[MeasurePoint],
) -> Result<(Plant, FitReport), ModelError> {
    if r2_target > opts.r2_min && r2_target < 1.0 {
        let strict = FitOptions {
            r2_min: r2_target,
            ..opts.clone()
        };
        match fluid_memory(db, &strict, points) {
            Err(ModelError::Fit(_)) | Err(ModelError::NotPassive { .. }) => {}
            other => return other,
        }
    }
    fluid_memory(db, opts, points)
}

/// Fluid-memory (Cummins) plant with exact forward-speed maps.
///
/// A database with at-speed coefficients (`radiation_at_speed`) and no zero-speed
/// `radiation` is fitted directly at its speed instead:
/// [`fluid_memory_at_speed`](super::fluid_memory_at_speed) (module
/// [`fit_speed`](super::fit_speed)); everything below is the strip-theory path.
///
/// Fits the zero-speed kernels (see [`fit_kernels`]) and applies the STF speed dependence
/// exactly, from the operator form (hydro.md §1.2, §1.5) with s = η3 − xη5:
///
/// ```text
/// f(x) = −(∂t − U∂x) q(x),   q(x) = c(x) ∘ w(x),   w(x) = η̇3 − x η̇5 + U η5
/// F3 = ∫ f dx = −∂t Q0 − U q(x_A)
/// F5 = −∫ x f dx = ∂t Q1 + U Q0 + U x_A q(x_A)
/// Q0 = c0∘(η̇3 + Uη5) − c1∘η̇5,  Q1 = c1∘(η̇3 + Uη5) − c2∘η̇5,  q(x_A) = c_A∘(η̇3 + Uη5 − x_A η̇5)
/// ```
///
/// with `c_k(s) = a_k∞ + K_k(s)/s` (K_k fitted to the zero-speed strip integrals; pointed bow:
/// q(x_F) = 0; one integration by parts gives the transom end terms). Each `c_k∘v` is realised
/// by a kernel filter `ż = A_k z + B_k v` with `K_k v = C_k z` and `(K_k/s) v = C_k A_k⁻¹ z`
/// (valid because K_k(0) = 0), so no U/ω² term is ever fitted and nothing diverges as ω → 0.
/// Five filter instances: K0∘(η̇3+Uη5), K1∘η̇5, K1∘(η̇3+Uη5), K2∘η̇5, K_A∘(η̇3+Uη5−x_Aη̇5) (the
/// last only at U ≠ 0 with a transom). The frequency response reproduces STF Table 1 exactly
/// for the fitted K_k (tested against the database within the fit accuracy).
pub fn fluid_memory(
    db: &HydroDatabase,
    opts: &FitOptions,
    points: &[MeasurePoint],
) -> Result<(Plant, FitReport), ModelError> {
    if db.radiation.is_empty() && !db.radiation_at_speed.is_empty() {
        return super::fit_speed::fluid_memory_at_speed(db, opts, points);
    }
    check_db(db)?;
    let (kern, reports, min_eig) = fit_kernels(db, opts)?;
    let u = db.speed_mps;
    let xa = db.x_transom_m;
    let (al0, al1, al2) = (kern.k0.a_inf, kern.k1.a_inf, kern.k2.a_inf);
    let ala = kern.transom.as_ref().map_or(0.0, |k| k.a_inf);
    // Instances: (kernel, input row over [η3, η5, v3, v5], F3 coef on K, F3 coef on K/s,
    // F5 coef on K, F5 coef on K/s, name).
    let w_row = [0.0, u, 1.0, 0.0];
    let v5_row = [0.0, 0.0, 0.0, 1.0];
    let wa_row = [0.0, u, 1.0, -xa];
    let mut inst: Vec<(&RadiationKernel, [f64; 4], [f64; 4], &str)> = vec![
        (&kern.k0, w_row, [-1.0, 0.0, 0.0, u], "k0_w"),
        (&kern.k1, v5_row, [1.0, 0.0, 0.0, -u], "k1_v5"),
        (&kern.k1, w_row, [0.0, 0.0, 1.0, 0.0], "k1_w"),
        (&kern.k2, v5_row, [0.0, 0.0, -1.0, 0.0], "k2_v5"),
    ];
    if let Some(ka) = kern.transom.as_ref() {
        inst.push((ka, wa_row, [0.0, -u, 0.0, u * xa], "ka_wa"));
    }
    inst.retain(|(k, _, coef, _)| k.order() > 0 && coef.iter().any(|c| *c != 0.0));
    let n = 4 + inst.iter().map(|i| i.0.order()).sum::<usize>();
    let mut r = DMatrix::zeros(2, n);
    // Algebraic (A∞) velocity/position parts, see the derivation in the docs.
    r[(0, 3)] += -u * al0 + u * ala * xa;
    r[(0, 2)] += -u * ala;
    r[(0, 1)] += -u * u * ala;
    r[(1, 2)] += u * al0 + u * xa * ala;
    r[(1, 1)] += u * u * al0 + u * u * xa * ala;
    r[(1, 3)] += -u * xa * xa * ala;
    let mut extra = DMatrix::zeros(n - 4, n);
    let mut names = rigid_names();
    let mut off = 4;
    for (k, input, coef, name) in &inst {
        let (ar, br, cr) = k.realisation();
        let m = k.order();
        let ainv = ar
            .clone()
            .try_inverse()
            .ok_or_else(|| ModelError::Database(format!("kernel {name} has a pole at 0")))?;
        let cr_row = cr.transpose();
        let cs_row = &cr_row * &ainv; // (K/s) output row
        for i in 0..m {
            for j in 0..m {
                extra[(off - 4 + i, off + j)] = ar[(i, j)];
            }
            for (j, v) in input.iter().enumerate() {
                extra[(off - 4 + i, j)] += br[i] * v;
            }
        }
        for j in 0..m {
            r[(0, off + j)] += coef[0] * cr_row[j] + coef[1] * cs_row[j];
            r[(1, off + j)] += coef[2] * cr_row[j] + coef[3] * cs_row[j];
        }
        for j in 0..m {
            names.push(format!("rad_{name}_{j}"));
        }
        off += m;
    }
    let mt = Matrix2::new(db.mass_kg + al0, -al1, -al1, db.i55_kg_m2 + al2);
    let c = Matrix2::new(db.c33, db.c35, db.c53, db.c55);
    let plant = assemble(PlantKind::FluidMemory, mt, c, &r, &extra, names, points, u)?;
    let report = FitReport {
        kernels: reports,
        a_inf_method: if db.a_infinite.is_some() && opts.a_inf_from_database {
            "database a_infinite (section solver, rigid free surface) for Z33, Z35, Z55; \
             joint for the transom kernel"
                .into()
        } else {
            "joint: tail guess a ≈ a∞ − k/ω², then alternating SK (Q, P | a∞) and exact LS \
             (a∞, P | Q)"
                .into()
        },
        matrix_passivity_min_eig: min_eig,
        passive: true,
        n_states: n,
        max_pole_real_rad_s: plant.max_pole_real(),
        options: opts.clone(),
        at_speed: None,
    };
    Ok((plant, report))
}
