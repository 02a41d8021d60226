//! Fixed-step integrators of the LTI plant with sinusoidal wave forcing.
//!
//! Both steppers integrate ẋ = A x + B (u + f(t)), where u (actuator and other external forces)
//! is held constant over a step (zero-order hold: a digital ride-control computer holds its
//! demand) and f(t) = R(t) Re Σ_i q_i e^{iω_i t} is the wave excitation, with q_i = (F3·a,
//! F5·a)_i e^{iε_i} and R the start-up ramp.
//!
//! ## Exact stepper
//!
//! The exact discrete update is `x_{k+1} = Φ x_k + Γ u_k + Re Σ_i G_i q_i e^{iω_i t_k}`,
//! `Φ = e^{Ah}`, `Γ = ∫₀ʰ e^{Aτ}dτ B` (Van Loan), `G_i = (iω_iI − A)⁻¹(e^{iω_i h}I − Φ)B`.
//! Summing n_states × N complex terms per step is the expensive part, so the stepper uses the
//! identity behind that G_i: with the particular (steady-state) solution
//! `x_p(t) = Re Σ_i X_i e^{iω_i t}`, `X_i = (iω_iI − A)⁻¹ B q_i` (one complex LU solve per
//! component, at set-up; well-posed for every real ω_i including 0 because A is stable),
//! one has `G_i q_i = X_i e^{iω_i h} − Φ X_i`, so `x = x_h + x_p` where the homogeneous part
//! obeys `x_h,{k+1} = Φ x_h,k + Γ u_k` exactly. A step then costs one n × n product plus
//! the wave parts of the outputs it needs (the phasors e^{iω_i t_k}, struct of arrays); the
//! full state, the outputs or the wave force are formed only when asked for (`state`,
//! `outputs`, `output`, `wave_force`: one pass over the components per channel), so a
//! loop that measures a few signals per step pays for those only. Up to 8 outputs can be
//! *tracked* ([`Stepper::track_outputs`]): their wave parts are computed a time block of 16
//! steps at a time (`kernel::recur_block`: from the phasors at the block's first two steps,
//! the recurrence r_k = 2 cos(ω_i h) r_{k−1} − r_{k−2} of each sampled sinusoid, no rotation
//! within the block), and their `C x_h` once per step, so reading them costs a few flops (the
//! closed loop tracks heave, pitch, their rates and accelerations). The bank keeps only the
//! block's anchor phasors, rotated by e^{iω_i 16h} from block to block; an untracked channel
//! is evaluated by the same recurrence from the same anchors (`kernel::recur_eval`), so a
//! tracked value is bitwise the untracked one, and the kernels (`sim::kernel`) sum in a fixed
//! 8-lane order, so the bits do not depend on the instruction set chosen at run time. The
//! recurrence's rounding stays below ~15²u + 15u/(2 sin ω_i h) of each component's
//! amplitude (10⁻¹³ of it at ω_i h = 0.01; summaries of the bundled scenarios moved by at
//! most 4·10⁻¹³ relative against the rotating bank it replaced).
//! Nothing lags by half a step: the forcing is integrated exactly, component by component.
//!
//! The ramp `R(t) = ½(1 − cos(πt/t_r))` (WEC-Sim's, timedomain.md §1.1) times a sinusoid is
//! itself three sinusoids (ω, ω ± π/t_r with weights ½, −¼, −¼), so during the ramp the
//! stepper runs a 3N-component bank and at t_r (rounded to a whole number of steps) switches to
//! the plain bank, moving the difference of the two particular solutions into x_h so that x is
//! continuous: exact again.
//!
//! ## Modal form
//!
//! When A has a well-conditioned real block-diagonal eigendecomposition A = V Λ V⁻¹
//! ([`real_modal`]: 1 × 1 blocks λ, 2 × 2 blocks [[σ, ω], [−ω, σ]] per complex pair), the
//! stepper runs the homogeneous part in modal coordinates, x_h = V z: Φ_z = e^{Λh} is block
//! diagonal (a rotation-scaling e^{σh}[[cos ωh, sin ωh], [−sin ωh, cos ωh]] per pair),
//! Γ_z = h φ₁(Λh) V⁻¹B (φ₁(x) = (eˣ − 1)/x, the ZOH integral of each block), so a step costs
//! ~4n flops instead of n² (`kernel::modal_step`, with the tracked rows C_j V z and z·z fused
//! into the same pass). The particular solution is kept in modal coordinates too:
//! X_z,i = (iω_iI − Λ)⁻¹ V⁻¹B q_i is O(n) per sinusoid (instead of an O(n³) LU), the output
//! channels are Y_i = (C V) X_z,i + D q_i, the ramp switch moves X_z differences into z, and
//! `state` returns V (z + x_p,z). The form is used when cond₁(V) ≤
//! [`ExactStepper::MAX_MODAL_COND`] (10⁶) and the decomposition's relative residual
//! ‖AV − VΛ‖₁/(‖A‖₁‖V‖₁) ≤ 10⁻¹²: the change of basis is then backward stable to a relative
//! perturbation of A of about cond(V)·u ≲ 10⁻¹⁰, the exact discretisation's own tolerance
//! (timedomain.md §7 item 10). A defective or nearly defective A (a Jordan block, e.g. the
//! free rigid-body modes of a plant without restoring and damping) has nearly parallel
//! eigenvectors, i.e. a huge cond(V), and uses the dense form (Φ = e^{Ah} by Padé, one LU
//! solve per sinusoid), as does anything the decomposition does not converge on. On the
//! project's plants cond₁(V) is 20-40 (constant coefficient, 4 states), 5·10² (synthetic
//! hull, 14), 8·10² (WPC fluid memory, 30) and 2-2.5·10³ (97-state WPC plants); modal and
//! dense runs of 1200 s agree to 7·10⁻¹⁴ of each output's peak (tests/sim_modal.rs).
//!
//! Divergence: V is scaled so that √(‖V‖₁‖V‖∞) = 1, hence ‖V‖₂ ≤ 1 and ‖x_h‖₂ ≤ ‖z‖₂
//! ≤ cond₂(V)‖x_h‖₂. [`Stepper::divergence_norm`] returns ‖z‖₂ while it is below
//! τ = max(1, ‖x0‖₂ + Σ_i|X_i|) (the scale the driver's limit is a multiple of) and the exact
//! ‖V z‖₂ above, so `divergence_norm() > limit` still means ‖x_h‖₂ > limit for any limit ≥ τ;
//! [`Stepper::diverged`] decides ‖x_h‖₂ > limit exactly for every limit, comparing z·z with
//! limit² (no square root) and forming ‖V z‖₂ only when the bound exceeds the limit.
//!
//! ## RK4 stepper
//!
//! Classical RK4 (Kutta 1901) on the same ODE, with u held and f evaluated at t, t + h/2,
//! t + h; for comparison and convergence studies (order 4).
//!
//! ## Step refusal
//!
//! - RK4: every eigenvalue λ of A must satisfy |R(λh)| ≤ 1 with R(z) = 1 + z + z²/2 + z³/6 +
//!   z⁴/24 (the RK4 stability region: −2.785 on the real axis, ±2.828 on the imaginary one,
//!   timedomain.md §5), else [`StepError::Rk4Unstable`].
//! - Both methods: h·max|λ(A)| ≤ 2.5 ([`StepError::TooCoarse`]). The exact update of the linear
//!   block is stable for any h, but the closed loop evaluates actuator lag, rate and angle
//!   limits and foil lift from the state once per step, i.e. explicitly; an explicit coupling
//!   that does not resolve the fastest linear mode is not trustworthy (and the actuator
//!   dynamics themselves need h well below their time constant), so the same bound as for an
//!   explicit method, slightly inside RK4's real-axis limit, is applied.
//! - Both methods: |ω_i| h < π for every wave component ([`StepError::Aliased`]): beyond the
//!   Nyquist limit the sampled outputs alias.

use super::kernel;
use crate::model::expm::{real_modal, zoh, ExpmError, RealModal};
use crate::model::Plant;
use nalgebra::DMatrix;
use num_complex::Complex64;

/// One wave component of the excitation: force Re{(f3, f5) e^{i(ω_e t + ε)}}.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WaveComponent {
    /// Signed encounter frequency ω_e [rad/s].
    pub omega_e_rad_s: f64,
    /// Complex heave force amplitude F3·a \[N\] (database F3 per unit amplitude times a).
    pub f3_n: Complex64,
    /// Complex pitch moment amplitude F5·a [N·m] (bow-down positive).
    pub f5_nm: Complex64,
    /// Phase ε \[rad\].
    pub phase_rad: f64,
}

impl WaveComponent {
    /// Complex amplitudes with the phase folded in: (F3 a e^{iε}, F5 a e^{iε}).
    pub fn amplitudes(&self) -> [Complex64; 2] {
        let e = Complex64::from_polar(1.0, self.phase_rad);
        [self.f3_n * e, self.f5_nm * e]
    }
}

/// Why a stepper refused to start.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StepError {
    /// RK4 amplification |R(λh)| > 1 for an eigenvalue of A.
    #[error(
        "RK4 unstable at h = {h_s} s: eigenvalue {re:.4} {im:+.4}i rad/s gives |R(λh)| = {amplification:.6} > 1 \
         (RK4 region: λh ≥ −2.785 on the real axis, |ωh| ≤ 2.828 on the imaginary one); reduce dt"
    )]
    Rk4Unstable {
        /// Step \[s\].
        h_s: f64,
        /// Real part of the offending eigenvalue.
        re: f64,
        /// Imaginary part.
        im: f64,
        /// |R(λh)|.
        amplification: f64,
    },
    /// h·max|λ| above the limit for the explicit actuator loop.
    #[error(
        "step h = {h_s} s too coarse: h·max|λ(A)| = {h_lambda:.3} > {limit} (fastest mode {max_abs_lambda:.3} rad/s); \
         the actuator loop is evaluated explicitly once per step and must resolve the fastest dynamics; reduce dt"
    )]
    TooCoarse {
        /// Step \[s\].
        h_s: f64,
        /// max |λ(A)| [rad/s].
        max_abs_lambda: f64,
        /// h·max|λ|.
        h_lambda: f64,
        /// The limit (2.5).
        limit: f64,
    },
    /// A wave component above the Nyquist frequency of the step.
    #[error("wave component {index} at ω_e = {omega_e_rad_s} rad/s aliases at h = {h_s} s (|ω_e|·h ≥ π)")]
    Aliased {
        /// Component index.
        index: usize,
        /// Its encounter frequency.
        omega_e_rad_s: f64,
        /// Step.
        h_s: f64,
    },
    /// The step or a component is invalid.
    #[error("invalid stepper input: {0}")]
    Invalid(String),
    /// (iωI − A) singular: a component exactly at an undamped mode.
    #[error(
        "wave component at ω_e = {omega_e_rad_s} rad/s is resonant with an undamped mode of A"
    )]
    Resonant {
        /// Its encounter frequency.
        omega_e_rad_s: f64,
    },
    /// Matrix exponential failure.
    #[error(transparent)]
    Expm(#[from] ExpmError),
}

/// The limit on h·max|λ(A)| applied to every method (see the module docs).
pub const MAX_H_LAMBDA: f64 = 2.5;

/// Common interface of the fixed-step integrators.
pub trait Stepper {
    /// Advance from t_k to t_{k+1} with the external force u = [heave N, pitch N·m] held.
    fn step(&mut self, u: &[f64]);
    /// Current time t_k = k h \[s\].
    fn time_s(&self) -> f64;
    /// Step index k.
    fn step_index(&self) -> u64;
    /// All plant outputs at t_k with external force `u` (for the D u feed-through).
    fn outputs(&self, u: &[f64], y: &mut [f64]);
    /// One plant output (index into `Plant::output_names`) at t_k: costs one dot product of
    /// length n plus, for the exact stepper, one of length 2N.
    fn output(&self, index: usize, u: &[f64]) -> f64;
    /// The full state at t_k.
    fn state(&self, x: &mut [f64]);
    /// The wave force and moment at t_k (ramp included) [N, N·m].
    fn wave_force(&self) -> [f64; 2];
    /// A cheap norm whose growth signals divergence (RK4: ‖x‖₂; exact stepper, dense form:
    /// ‖x_h‖₂ of the homogeneous part; modal form: the bound ‖z‖₂ ≥ ‖x_h‖₂ up to a scale
    /// τ and ‖x_h‖₂ above it, see the stepper module's "Modal form").
    fn divergence_norm(&self) -> f64;
    /// Whether the run has diverged past `limit`: the quantity `divergence_norm` bounds
    /// (‖x‖₂ for RK4, ‖x_h‖₂ for the exact stepper) is NaN or above `limit`. The exact
    /// stepper decides it without a square root and exactly in the modal form too.
    fn diverged(&self, limit: f64) -> bool {
        let nrm = self.divergence_norm();
        nrm.is_nan() || nrm > limit
    }
    /// Ask for the wave parts of these outputs (indices into `Plant::output_names`, at most
    /// 8; later ones are ignored) to be evaluated in the same pass as each step's phasor
    /// advance, so `output` on them costs one dot product over the states only. The values
    /// are bitwise those an untracked `output` call returns. Default: nothing (RK4).
    fn track_outputs(&mut self, _outputs: &[usize]) {}
    /// Add a derived output channel `Σ_j w_j y_j + R(t) Re Σ_i c_i e^{iω_e,i t}`: a linear
    /// combination of plant outputs (`weights`: (output index, weight) pairs, indices into
    /// `Plant::output_names`) plus, optionally, a wave channel with one complex coefficient
    /// per wave component (`wave`, in the components' order, ramped like the excitation;
    /// empty = none), e.g. a T-foil's motion- and wave-induced angle of attack. Returns its
    /// output index (`n_outputs` for the first one, then counting up), usable with `output`
    /// and `track_outputs` like a plant output; `outputs` still returns the plant outputs
    /// only. The combination is formed once here (C row, D row, wave coefficients), so a
    /// tracked derived channel costs what one plant output does.
    fn add_channel(
        &mut self,
        weights: &[(usize, f64)],
        wave: &[Complex64],
    ) -> Result<usize, StepError>;
}

/// The C row, D row (2 entries) of a derived channel `Σ w_j y_j` (see
/// [`Stepper::add_channel`]), from row-major C (`p × n`) and D (`p × 2`).
fn combine_rows(
    c: &[f64],
    d: &[f64],
    n: usize,
    p: usize,
    weights: &[(usize, f64)],
    wave_len: usize,
    n_waves: usize,
) -> Result<(Vec<f64>, [f64; 2]), StepError> {
    if wave_len != 0 && wave_len != n_waves {
        return Err(StepError::Invalid(format!(
            "derived channel with {wave_len} wave coefficients, the run has {n_waves} components"
        )));
    }
    let mut crow = vec![0.0; n];
    let mut drow = [0.0; 2];
    for &(j, w) in weights {
        if j >= p || !w.is_finite() {
            return Err(StepError::Invalid(format!(
                "derived channel weight {w} on output {j} (the plant has {p} outputs)"
            )));
        }
        for (o, cj) in crow.iter_mut().zip(&c[j * n..(j + 1) * n]) {
            *o += w * cj;
        }
        drow[0] += w * d[2 * j];
        drow[1] += w * d[2 * j + 1];
    }
    Ok((crow, drow))
}

/// Apply the h·|λ| ≤ [`MAX_H_LAMBDA`] rule to a rate that is not in the plant's A, e.g. an
/// actuator's 1/T_a or a controller filter pole [rad/s] (the closed loop should call this for
/// every such rate).
pub fn check_rate(h_s: f64, rate_rad_s: f64) -> Result<(), StepError> {
    let hl = h_s * rate_rad_s.abs();
    if hl > MAX_H_LAMBDA || !hl.is_finite() {
        return Err(StepError::TooCoarse {
            h_s,
            max_abs_lambda: rate_rad_s.abs(),
            h_lambda: hl,
            limit: MAX_H_LAMBDA,
        });
    }
    Ok(())
}

/// Check the refusal rules (module docs) for `plant` at step `h`.
pub fn check_step(
    plant: &Plant,
    h: f64,
    waves: &[WaveComponent],
    rk4: bool,
) -> Result<(), StepError> {
    check_step_with(plant, h, waves, rk4, None)
}

/// [`check_step`] with the eigenvalues of A given (both members of every pair), or computed
/// here when `None`.
fn check_step_with(
    plant: &Plant,
    h: f64,
    waves: &[WaveComponent],
    rk4: bool,
    eig: Option<Vec<Complex64>>,
) -> Result<(), StepError> {
    if !(h.is_finite() && h > 0.0) {
        return Err(StepError::Invalid(format!("dt = {h} s, expected > 0")));
    }
    for (i, w) in waves.iter().enumerate() {
        let amp = w.amplitudes();
        if !w.omega_e_rad_s.is_finite()
            || !w.phase_rad.is_finite()
            || amp.iter().any(|c| !c.re.is_finite() || !c.im.is_finite())
        {
            return Err(StepError::Invalid(format!(
                "wave component {i} is not finite"
            )));
        }
        if w.omega_e_rad_s.abs() * h >= std::f64::consts::PI {
            return Err(StepError::Aliased {
                index: i,
                omega_e_rad_s: w.omega_e_rad_s,
                h_s: h,
            });
        }
    }
    let eig = match eig {
        Some(e) => e,
        None => crate::model::expm::eigenvalues(&plant.a).ok_or_else(|| {
            StepError::Invalid(format!(
                "the eigenvalues of the {}-state plant matrix did not converge (entries out of any physical range?)",
                plant.a.nrows()
            ))
        })?,
    };
    if rk4 {
        for l in eig.iter() {
            let z = *l * h;
            let r =
                Complex64::new(1.0, 0.0) + z + z * z / 2.0 + z * z * z / 6.0 + z * z * z * z / 24.0;
            if r.norm() > 1.0 + 1e-12 {
                return Err(StepError::Rk4Unstable {
                    h_s: h,
                    re: l.re,
                    im: l.im,
                    amplification: r.norm(),
                });
            }
        }
    }
    let max_abs = eig.iter().map(|l| l.norm()).fold(0.0, f64::max);
    if h * max_abs > MAX_H_LAMBDA {
        return Err(StepError::TooCoarse {
            h_s: h,
            max_abs_lambda: max_abs,
            h_lambda: h * max_abs,
            limit: MAX_H_LAMBDA,
        });
    }
    Ok(())
}

/// Σ_i (ar_i pr_i − ai_i pi_i) with 8 independent accumulators (vectorisable, and a fixed
/// summation order, so results are bitwise reproducible).
#[inline]
fn re_dot_plain(ar: &[f64], ai: &[f64], pr: &[f64], pi: &[f64]) -> f64 {
    let mut acc = [0.0f64; 8];
    let ca = ar.chunks_exact(8);
    let cb = ai.chunks_exact(8);
    let cp = pr.chunks_exact(8);
    let cq = pi.chunks_exact(8);
    let mut tail = 0.0;
    for (((a, b), p), q) in ca
        .remainder()
        .iter()
        .zip(cb.remainder())
        .zip(cp.remainder())
        .zip(cq.remainder())
    {
        tail += a * p - b * q;
    }
    for (((a, b), p), q) in ca.zip(cb).zip(cp).zip(cq) {
        for l in 0..8 {
            acc[l] += a[l] * p[l] - b[l] * q[l];
        }
    }
    ((acc[0] + acc[1]) + (acc[2] + acc[3])) + ((acc[4] + acc[5]) + (acc[6] + acc[7])) + tail
}

/// Σ a_i b_i with 4 accumulators (fixed order).
#[inline]
fn dot(a: &[f64], b: &[f64]) -> f64 {
    let mut acc = [0.0f64; 4];
    let ca = a.chunks_exact(4);
    let cb = b.chunks_exact(4);
    let mut tail = 0.0;
    for (x, y) in ca.remainder().iter().zip(cb.remainder()) {
        tail += x * y;
    }
    for (x, y) in ca.zip(cb) {
        for l in 0..4 {
            acc[l] += x[l] * y[l];
        }
    }
    (acc[0] + acc[1]) + (acc[2] + acc[3]) + tail
}

/// Advance unit phasors p ← p·r elementwise (struct of arrays).
#[inline]
fn rotate_plain(pr: &mut [f64], pi: &mut [f64], rr: &[f64], ri: &[f64]) {
    for (((a, b), c), d) in pr.iter_mut().zip(pi.iter_mut()).zip(rr).zip(ri) {
        let (x, y) = (*a, *b);
        *a = x * c - y * d;
        *b = x * d + y * c;
    }
}

/// A bank of sinusoids with per-channel complex coefficients (struct of arrays, zero-padded
/// to a multiple of [`kernel::LANES`] components, 64-byte aligned), and up to 8 tracked
/// output channels whose values are computed a time block of [`kernel::BLOCK`] steps at a
/// time (`kernel::recur_block`) from the block's anchor phasors `p = e^{iω t_b}` and
/// `q = p e^{iωh}`; `cur` is the current step's offset in the block. Every channel, tracked
/// or not, is evaluated by the same recurrence from the same anchors (`kernel::recur_eval`),
/// so a tracked value is bitwise the untracked one.
#[derive(Debug, Clone)]
struct Bank {
    /// Number of components.
    nc: usize,
    /// Padded length of every component array.
    ncp: usize,
    omega: Vec<f64>,
    /// e^{iωh}: one step.
    rot_re: kernel::AlignedVec,
    rot_im: kernel::AlignedVec,
    /// e^{iω 16h}: one block.
    blk_re: kernel::AlignedVec,
    blk_im: kernel::AlignedVec,
    /// 2 cos ωh.
    tc: kernel::AlignedVec,
    /// The anchors: phasors at the block's first step (`p`) and at the next (`q`).
    p_re: kernel::AlignedVec,
    p_im: kernel::AlignedVec,
    q_re: kernel::AlignedVec,
    q_im: kernel::AlignedVec,
    /// The current step's offset in the block (0..16).
    cur: usize,
    /// State channels: n rows of `ncp` (row j contiguous).
    x_re: kernel::AlignedVec,
    x_im: kernel::AlignedVec,
    /// Output channels: p rows of `ncp`.
    y_re: kernel::AlignedVec,
    y_im: kernel::AlignedVec,
    /// Force channels: 2 rows of `ncp`.
    f_re: kernel::AlignedVec,
    f_im: kernel::AlignedVec,
    /// Tracked output channels packed for `kernel::recur_block`.
    packed_re: kernel::AlignedVec,
    packed_im: kernel::AlignedVec,
    /// Number of tracked channels.
    m: usize,
    /// Values of the tracked channels at every step of the block (offset `k` at `k m`).
    tracked: Vec<f64>,
}

impl Bank {
    fn len(&self) -> usize {
        self.nc
    }

    fn channel<'a>(re: &'a [f64], im: &'a [f64], row: usize, ncp: usize) -> (&'a [f64], &'a [f64]) {
        (
            &re[row * ncp..(row + 1) * ncp],
            &im[row * ncp..(row + 1) * ncp],
        )
    }

    /// Build from (ω, q) pairs at time t0 (the first block starts there); the state
    /// channels are in the stepper's coordinates (`solver`'s: modal or the plant's own).
    fn new(
        solver: &ResponseSolver,
        plant: &Plant,
        h: f64,
        t0: f64,
        comps: &[Sinusoid],
    ) -> Result<Self, StepError> {
        let n = plant.n_states();
        let p = plant.n_outputs();
        let nc = comps.len();
        let ncp = kernel::padded(nc);
        let zeros = || kernel::AlignedVec::zeros(ncp);
        let mut bank = Bank {
            nc,
            ncp,
            omega: Vec::with_capacity(nc),
            rot_re: zeros(),
            rot_im: zeros(),
            blk_re: zeros(),
            blk_im: zeros(),
            tc: zeros(),
            p_re: zeros(),
            p_im: zeros(),
            q_re: zeros(),
            q_im: zeros(),
            cur: 0,
            x_re: kernel::AlignedVec::zeros(n * ncp),
            x_im: kernel::AlignedVec::zeros(n * ncp),
            y_re: kernel::AlignedVec::zeros(p * ncp),
            y_im: kernel::AlignedVec::zeros(p * ncp),
            f_re: kernel::AlignedVec::zeros(2 * ncp),
            f_im: kernel::AlignedVec::zeros(2 * ncp),
            packed_re: kernel::AlignedVec::default(),
            packed_im: kernel::AlignedVec::default(),
            m: 0,
            tracked: Vec::new(),
        };
        let mut x = vec![Complex64::default(); n];
        let mut y = vec![Complex64::default(); p];
        for (i, (w, q)) in comps.iter().enumerate() {
            solver.solve(plant, *w, q, &mut x, &mut y)?;
            for (j, xj) in x.iter().enumerate() {
                bank.x_re[j * ncp + i] = xj.re;
                bank.x_im[j * ncp + i] = xj.im;
            }
            for (j, yj) in y.iter().enumerate() {
                bank.y_re[j * ncp + i] = yj.re;
                bank.y_im[j * ncp + i] = yj.im;
            }
            for (j, qj) in q.iter().enumerate() {
                bank.f_re[j * ncp + i] = qj.re;
                bank.f_im[j * ncp + i] = qj.im;
            }
            bank.omega.push(*w);
            let (s, c) = (w * h).sin_cos();
            bank.rot_re[i] = c;
            bank.rot_im[i] = s;
            bank.tc[i] = 2.0 * c;
            let (s, c) = (w * h * kernel::BLOCK as f64).sin_cos();
            bank.blk_re[i] = c;
            bank.blk_im[i] = s;
        }
        solver.batch_outputs(plant, &mut bank);
        bank.set_phase(t0);
        Ok(bank)
    }

    /// Track the output channels `rows` (at most 8): their values are then computed for a
    /// whole time block at once, from the current block's anchors (bits unchanged: every
    /// value is the untracked one).
    fn set_tracked(&mut self, rows: &[usize]) {
        let ncp = self.ncp;
        let re: Vec<&[f64]> = rows
            .iter()
            .map(|&r| &self.y_re[r * ncp..(r + 1) * ncp])
            .collect();
        let im: Vec<&[f64]> = rows
            .iter()
            .map(|&r| &self.y_im[r * ncp..(r + 1) * ncp])
            .collect();
        self.packed_re = kernel::pack(&re).into();
        self.packed_im = kernel::pack(&im).into();
        self.m = rows.len();
        self.tracked = vec![0.0; kernel::BLOCK * self.m];
        self.refresh_tracked();
    }

    /// Start a block at the current step with the anchors `e^{iω t}` (t0, and the plain
    /// bank at the end of the ramp); the tracked values are stale until `refresh_tracked`.
    fn set_phase(&mut self, t: f64) {
        self.cur = 0;
        for (i, w) in self.omega.iter().enumerate() {
            let (s, c) = (w * t).sin_cos();
            self.p_re[i] = c;
            self.p_im[i] = s;
        }
        self.refresh_q();
    }

    /// q ← p e^{iωh} (the rotation kernel's roundings).
    fn refresh_q(&mut self) {
        self.q_re.copy_from_slice(&self.p_re);
        self.q_im.copy_from_slice(&self.p_im);
        kernel::rotate(&mut self.q_re, &mut self.q_im, &self.rot_re, &self.rot_im);
    }

    /// Compute the tracked channels over the current block.
    fn refresh_tracked(&mut self) {
        if self.m == 0 {
            return;
        }
        kernel::recur_block(
            self.ncp,
            [&self.p_re, &self.p_im, &self.q_re, &self.q_im],
            &self.tc,
            &self.packed_re,
            &self.packed_im,
            &mut self.tracked,
        );
    }

    /// Tracked channel `t` at the current step.
    #[inline(always)]
    fn tracked_value(&self, t: usize) -> f64 {
        self.tracked[self.cur * self.m + t]
    }

    /// Append an output row `Σ_j w_j Y_j + pattern[r] c_src` per component, component `i`
    /// being sinusoid `r = i mod pattern.len()` of wave component `src = i / pattern.len()`
    /// (`pattern` = [1] for the plain bank, the ramp weights [½, −¼, −¼] for the ramp bank).
    fn add_row(&mut self, weights: &[(usize, f64)], wave: &[Complex64], pattern: &[f64]) {
        let ncp = self.ncp;
        let mut re = vec![0.0; ncp];
        let mut im = vec![0.0; ncp];
        for i in 0..self.nc {
            let (mut a, mut b) = (0.0, 0.0);
            for &(j, w) in weights {
                a += w * self.y_re[j * ncp + i];
                b += w * self.y_im[j * ncp + i];
            }
            if let Some(c) = wave.get(i / pattern.len()) {
                let k = pattern[i % pattern.len()];
                a += k * c.re;
                b += k * c.im;
            }
            re[i] = a;
            im[i] = b;
        }
        self.y_re.extend_from_slice(&re);
        self.y_im.extend_from_slice(&im);
    }

    /// One step: the next offset of the current time block, or, after its last one, a new
    /// block (anchors rotated by e^{iω 16h}, the tracked values of its 16 steps in one
    /// pass over the components, `kernel::recur_block`).
    #[inline]
    fn advance(&mut self) {
        if self.cur + 1 < kernel::BLOCK {
            self.cur += 1;
            return;
        }
        self.cur = 0;
        if self.nc > 0 {
            // p ← p e^{iω 16h} and q ← p e^{iωh} in one pass (the roundings of a rotation of
            // p and of a rotated copy of it, as `refresh_q` forms q).
            kernel::block_anchors(
                [&mut self.p_re, &mut self.p_im],
                [&mut self.q_re, &mut self.q_im],
                [&self.blk_re, &self.blk_im],
                [&self.rot_re, &self.rot_im],
            );
            self.refresh_tracked();
        }
    }

    /// Channel `row` of `re`, `im` at the current step.
    #[inline]
    fn eval(&self, re: &[f64], im: &[f64], row: usize) -> f64 {
        if self.nc == 0 {
            return 0.0;
        }
        let (a, b) = Self::channel(re, im, row, self.ncp);
        kernel::recur_eval(
            a,
            b,
            [&self.p_re, &self.p_im, &self.q_re, &self.q_im],
            &self.tc,
            self.cur,
        )
    }

    /// Σ_i |X_i| (Euclidean norm of each component's state amplitude).
    fn amplitude_sum(&self, n: usize) -> f64 {
        (0..self.nc)
            .map(|i| {
                (0..n)
                    .map(|j| {
                        let (a, b) = (self.x_re[j * self.ncp + i], self.x_im[j * self.ncp + i]);
                        a * a + b * b
                    })
                    .sum::<f64>()
                    .sqrt()
            })
            .filter(|v| v.is_finite())
            .sum()
    }
}

/// The steady-state response `X = (iωI − A)⁻¹ B q`, `Y = C X + D q` of one sinusoid.
///
/// - `Dense`: one complex LU solve per sinusoid, X in the plant's coordinates (O(n³) each).
/// - `Modal`: in the modal basis ([`RealModal`]), `X_z = (iωI − Λ)⁻¹ V⁻¹B q` block by block
///   (O(n)), `Y = (C V) X_z + D q` (O(p n)): for a pair block `[[σ, ω], [−ω, σ]]` with
///   α = iν − σ, `(iνI − Λ_k)⁻¹ = [[α, ω], [−ω, α]] / ((α + iω)(α − iω))` (the factored
///   determinant α² + ω² has no cancellation at resonance ν ≈ ω).
enum ResponseSolver {
    Dense {
        ac: nalgebra::DMatrix<Complex64>,
        bc: nalgebra::DMatrix<Complex64>,
    },
    Modal {
        pairs: usize,
        /// One eigenvalue per block (see [`RealModal`]).
        lambda: Vec<Complex64>,
        /// V⁻¹B, n rows of 2.
        bz: Vec<[f64; 2]>,
        /// (C V)ᵀ (n × p) and Dᵀ (2 × p), for [`ResponseSolver::batch_outputs`].
        cvt: DMatrix<f64>,
        dt: DMatrix<f64>,
    },
}

impl ResponseSolver {
    fn new(plant: &Plant, modal: Option<&RealModal>) -> Self {
        match modal {
            None => Self::Dense {
                ac: plant.a.map(|v| Complex64::new(-v, 0.0)),
                bc: plant.b.map(|v| Complex64::new(v, 0.0)),
            },
            Some(m) => {
                let bz = &m.v_inv * &plant.b;
                Self::Modal {
                    pairs: m.pairs,
                    lambda: m.lambda.clone(),
                    bz: (0..bz.nrows()).map(|i| [bz[(i, 0)], bz[(i, 1)]]).collect(),
                    cvt: (&plant.c * &m.v).transpose(),
                    dt: plant.d.transpose(),
                }
            }
        }
    }

    /// The output channels Y = C_b X + D q of every component of `bank` at once (C_b the
    /// output rows in the solver's basis), as two real matrix products per part; the modal
    /// form's `solve` leaves Y to this. Dense form: nothing (`solve` wrote Y).
    fn batch_outputs(&self, plant: &Plant, bank: &mut Bank) {
        let Self::Modal { cvt, dt, .. } = self else {
            return;
        };
        let (n, p, ncp) = (plant.n_states(), plant.n_outputs(), bank.ncp);
        if ncp == 0 || p == 0 {
            return;
        }
        // Row-major `rows × ncp` channel arrays are column-major `ncp × rows` matrices.
        for (x, f, y) in [
            (&bank.x_re, &bank.f_re, &mut bank.y_re),
            (&bank.x_im, &bank.f_im, &mut bank.y_im),
        ] {
            let xv = nalgebra::DMatrixView::from_slice(&x[..n * ncp], ncp, n);
            let fv = nalgebra::DMatrixView::from_slice(&f[..2 * ncp], ncp, 2);
            let mut yv = nalgebra::DMatrixViewMut::from_slice(&mut y[..p * ncp], ncp, p);
            yv.gemm(1.0, &xv, cvt, 0.0);
            yv.gemm(1.0, &fv, dt, 1.0);
        }
    }

    fn solve(
        &self,
        plant: &Plant,
        w: f64,
        q: &[Complex64; 2],
        x: &mut [Complex64],
        y: &mut [Complex64],
    ) -> Result<(), StepError> {
        let n = plant.n_states();
        let resonant = StepError::Resonant { omega_e_rad_s: w };
        match self {
            Self::Dense { ac, bc } => {
                let mut m = ac.clone();
                for j in 0..n {
                    m[(j, j)] += Complex64::new(0.0, w);
                }
                let qv = nalgebra::DVector::from_vec(vec![q[0], q[1]]);
                let rhs = bc * &qv;
                let sol = m
                    .lu()
                    .solve(&rhs)
                    .filter(|x| x.iter().all(|v| v.re.is_finite() && v.im.is_finite()))
                    .ok_or(resonant)?;
                x.copy_from_slice(sol.as_slice());
                for (j, yj) in y.iter_mut().enumerate() {
                    let mut acc = plant.d[(j, 0)] * q[0] + plant.d[(j, 1)] * q[1];
                    for (k, xk) in x.iter().enumerate() {
                        acc += plant.c[(j, k)] * xk;
                    }
                    *yj = acc;
                }
            }
            Self::Modal {
                pairs, lambda, bz, ..
            } => {
                let r = |i: usize| q[0] * bz[i][0] + q[1] * bz[i][1];
                let iw = Complex64::new(0.0, w);
                for (k, l) in lambda.iter().enumerate() {
                    if k < *pairs {
                        let (i0, i1) = (2 * k, 2 * k + 1);
                        let alpha = iw - l.re;
                        let om = Complex64::new(0.0, l.im);
                        let det = (alpha + om) * (alpha - om);
                        if det.norm_sqr() == 0.0 {
                            return Err(resonant);
                        }
                        let inv = det.inv();
                        let (r0, r1) = (r(i0), r(i1));
                        x[i0] = (alpha * r0 + r1 * l.im) * inv;
                        x[i1] = (alpha * r1 - r0 * l.im) * inv;
                    } else {
                        let i = k + pairs;
                        let den = iw - l;
                        if den.norm_sqr() == 0.0 {
                            return Err(resonant);
                        }
                        x[i] = r(i) * den.inv();
                    }
                }
                if x.iter().any(|v| !(v.re.is_finite() && v.im.is_finite())) {
                    return Err(resonant);
                }
                // Y: `batch_outputs`.
            }
        }
        Ok(())
    }
}

/// One sinusoid of a bank: (ω, complex force amplitudes).
type Sinusoid = (f64, [Complex64; 2]);

/// Split the components into the ramp bank (3 per component) and the plain bank.
fn banks(waves: &[WaveComponent], ramp_s: f64) -> (Vec<Sinusoid>, Vec<Sinusoid>) {
    let plain: Vec<Sinusoid> = waves
        .iter()
        .map(|w| (w.omega_e_rad_s, w.amplitudes()))
        .collect();
    let mut ramp = Vec::new();
    if ramp_s > 0.0 {
        let om = std::f64::consts::PI / ramp_s;
        for (w, q) in &plain {
            ramp.push((*w, [q[0] * 0.5, q[1] * 0.5]));
            ramp.push((w + om, [q[0] * -0.25, q[1] * -0.25]));
            ramp.push((w - om, [q[0] * -0.25, q[1] * -0.25]));
        }
    }
    (ramp, plain)
}

/// The largest relative residual ‖A V − V Λ‖₁ / (‖A‖₁ ‖V‖₁) accepted from the modal
/// decomposition (a healthy one is a few u ≈ 1e-16).
const MAX_MODAL_RESIDUAL: f64 = 1e-12;

/// The homogeneous update of the exact stepper.
#[derive(Debug, Clone)]
enum Linear {
    /// x_h ← Φ x_h + Γ u in the plant's coordinates (Φ, Γ in the `kernel::pad_columns`
    /// layout).
    Dense {
        phi: Vec<f64>,
        gamma: Vec<f64>,
        scratch: Vec<f64>,
    },
    /// z ← e^{Λh} z + Γ_z u in the modal basis, x_h = V z (see `kernel::modal_step`).
    Modal {
        /// `kernel::modal_step` coefficients (a, b, g0, g1; 4 × padded(n)).
        coef: kernel::AlignedVec,
        /// V (n × n), ‖V‖₂ ≤ 1.
        v: DMatrix<f64>,
        /// The tracked outputs' rows of C V, packed (one row of padded(n) per output).
        tracked_c: kernel::AlignedVec,
        /// z·z after the last update.
        znorm2: f64,
        /// τ² for [`Stepper::divergence_norm`]: τ = max(1, ‖x0‖₂ + Σ_i |X_i|).
        tau2: f64,
        /// Σ_i |X_i| of the plain bank ([`ExactStepper::particular_bound`]).
        bound: f64,
    },
}

/// Exact (matrix-exponential) stepper; see the module docs.
#[derive(Debug, Clone)]
pub struct ExactStepper {
    n: usize,
    p: usize,
    h: f64,
    k: u64,
    ramp_steps: u64,
    lin: Linear,
    /// Row stride of `c`: n (dense) or padded(n) (modal).
    cs: usize,
    /// Output rows in the stepper's coordinates: C (dense) or C V (modal), zero-padded to
    /// `cs`; derived channels appended.
    c: Vec<f64>,
    d: Vec<f64>,
    /// The homogeneous part in the stepper's coordinates (x_h, or z zero-padded to
    /// padded(n)).
    xh: Vec<f64>,
    ramp_bank: Bank,
    plain: Bank,
    /// Tracked output indices (see [`Stepper::track_outputs`]).
    tracked: Vec<usize>,
    /// Per output: its slot among the tracked values, or `NOT_TRACKED`.
    track_pos: Vec<u8>,
    /// `C_j x_h` of the tracked outputs at the current step.
    tracked_cx: Vec<f64>,
}

/// φ₁(z) = (e^z − 1)/z (1 at 0), with e^z − 1 formed from `exp_m1` without cancellation.
fn phi1(z: Complex64) -> Complex64 {
    if z.re == 0.0 && z.im == 0.0 {
        return Complex64::new(1.0, 0.0);
    }
    let (s, c) = z.im.sin_cos();
    let half = (0.5 * z.im).sin();
    let num = Complex64::new(z.re.exp_m1() * c - 2.0 * half * half, z.re.exp() * s);
    num / z
}

/// The `kernel::modal_step` coefficients of the modal form `m` at step h: e^{Λh} as (a, b)
/// and Γ_z = h φ₁(Λh) V⁻¹B as (g0, g1), each padded to `np`. A pair block
/// Λ_k = [[σ, ω], [−ω, σ]] is σI + ωJ with J² = −I, so f(Λ_k h) = Re f(λh) I + Im f(λh) J
/// for any analytic f: e^{Λ_k h} = e^{σh}[[cos ωh, sin ωh], [−sin ωh, cos ωh]].
fn modal_coefficients(m: &RealModal, b: &DMatrix<f64>, h: f64, np: usize) -> kernel::AlignedVec {
    let bz = &m.v_inv * b;
    let mut coef = kernel::AlignedVec::zeros(4 * np);
    for (k, l) in m.lambda.iter().enumerate() {
        let f = phi1(*l * h) * h;
        if k < m.pairs {
            let (i0, i1) = (2 * k, 2 * k + 1);
            let e = (l.re * h).exp();
            let (sn, cs) = (l.im * h).sin_cos();
            coef[i0] = e * cs;
            coef[i1] = e * cs;
            coef[np + i0] = e * sn;
            coef[np + i1] = -e * sn;
            for col in 0..2 {
                coef[(2 + col) * np + i0] = f.re * bz[(i0, col)] + f.im * bz[(i1, col)];
                coef[(2 + col) * np + i1] = -f.im * bz[(i0, col)] + f.re * bz[(i1, col)];
            }
        } else {
            let i = k + m.pairs;
            coef[i] = (l.re * h).exp();
            for col in 0..2 {
                coef[(2 + col) * np + i] = f.re * bz[(i, col)];
            }
        }
    }
    coef
}

/// Row-major copy of `m` with every row zero-padded to `stride`.
fn rows_padded(m: &DMatrix<f64>, stride: usize) -> Vec<f64> {
    let mut v = vec![0.0; m.nrows() * stride];
    for i in 0..m.nrows() {
        for (o, x) in v[i * stride..].iter_mut().zip(m.row(i).iter()) {
            *o = *x;
        }
    }
    v
}

const NOT_TRACKED: u8 = u8::MAX;

/// The checks both steppers make on their inputs: the step (see [`check_step`]; `rk4` selects
/// RK4's stability region), the initial state's length and the ramp. Returns the state count.
fn check_inputs(
    plant: &Plant,
    h_s: f64,
    waves: &[WaveComponent],
    ramp_s: f64,
    x0: &[f64],
    rk4: bool,
    eig: Option<Vec<Complex64>>,
) -> Result<usize, StepError> {
    check_step_with(plant, h_s, waves, rk4, eig)?;
    let n = plant.n_states();
    if !x0.is_empty() && x0.len() != n {
        return Err(StepError::Invalid(format!(
            "initial state has {} values, the plant has {n} states",
            x0.len()
        )));
    }
    if !(ramp_s.is_finite() && ramp_s >= 0.0) {
        return Err(StepError::Invalid(format!("ramp {ramp_s} s, expected ≥ 0")));
    }
    Ok(n)
}

impl ExactStepper {
    /// The largest cond₁(V) for which the exact stepper runs in the modal basis (module docs,
    /// "Modal form"): the modal form is a backward-stable change of basis only up to a relative
    /// error of about cond(V)·u ≈ 1e6 × 1.1e-16 ≈ 1e-10 in A, the tolerance of the exact
    /// discretisation itself (timedomain.md §7 item 10); above it the dense form is used.
    pub const MAX_MODAL_COND: f64 = 1e6;

    /// Build for `plant` at step `h_s` with the given wave components, a start-up ramp of
    /// `ramp_s` seconds (rounded to whole steps; 0 = none) and initial state `x0` (length
    /// n_states, or empty for rest). Runs in the modal basis when A has a usable one
    /// ([`ExactStepper::MAX_MODAL_COND`]), else in the dense form ([`ExactStepper::is_modal`]).
    pub fn new(
        plant: &Plant,
        h_s: f64,
        waves: &[WaveComponent],
        ramp_s: f64,
        x0: &[f64],
    ) -> Result<Self, StepError> {
        let modal = real_modal(&plant.a);
        // The step checks need the eigenvalues: take them from the decomposition.
        let eig = modal.as_ref().map(|m| m.eigenvalues());
        let modal =
            modal.filter(|m| m.cond1 <= Self::MAX_MODAL_COND && m.residual <= MAX_MODAL_RESIDUAL);
        Self::build(plant, h_s, waves, ramp_s, x0, modal, eig)
    }

    /// As [`ExactStepper::new`], always in the dense form (Φ = e^{Ah} by Padé, one LU solve
    /// per sinusoid): the reference the modal form is tested against.
    pub fn new_dense(
        plant: &Plant,
        h_s: f64,
        waves: &[WaveComponent],
        ramp_s: f64,
        x0: &[f64],
    ) -> Result<Self, StepError> {
        Self::build(plant, h_s, waves, ramp_s, x0, None, None)
    }

    fn build(
        plant: &Plant,
        h_s: f64,
        waves: &[WaveComponent],
        ramp_s: f64,
        x0: &[f64],
        modal: Option<RealModal>,
        modal_eig: Option<Vec<Complex64>>,
    ) -> Result<Self, StepError> {
        let n = check_inputs(plant, h_s, waves, ramp_s, x0, false, modal_eig)?;
        let ramp_steps = (ramp_s / h_s).round() as u64;
        let ramp_s = ramp_steps as f64 * h_s;
        let solver = ResponseSolver::new(plant, modal.as_ref());
        let (rc, pc) = banks(waves, ramp_s);
        let ramp_bank = Bank::new(
            &solver,
            plant,
            h_s,
            0.0,
            if ramp_steps > 0 { &rc } else { &[] },
        )?;
        let plain = Bank::new(&solver, plant, h_s, 0.0, &pc)?;
        let x0v = nalgebra::DVector::from_fn(n, |j, _| x0.get(j).copied().unwrap_or(0.0));
        let x0v_norm = x0v.norm();
        let (lin, cs, c, x0b) = match modal {
            None => {
                let (phi, gamma) = zoh(&plant.a, &plant.b, h_s)?;
                let lin = Linear::Dense {
                    phi: kernel::pad_columns(phi.as_slice(), n),
                    gamma: kernel::pad_columns(gamma.as_slice(), n),
                    scratch: vec![0.0; n],
                };
                (lin, n, rows_padded(&plant.c, n), x0v)
            }
            Some(m) => {
                let np = kernel::padded(n);
                let lin = Linear::Modal {
                    coef: modal_coefficients(&m, &plant.b, h_s, np),
                    v: m.v.clone(),
                    tracked_c: kernel::AlignedVec::default(),
                    znorm2: 0.0,
                    tau2: 0.0,
                    bound: 0.0,
                };
                let cv = &plant.c * &m.v;
                (lin, np, rows_padded(&cv, np), &m.v_inv * x0v)
            }
        };
        let mut s = ExactStepper {
            n,
            p: plant.n_outputs(),
            h: h_s,
            k: 0,
            ramp_steps,
            lin,
            cs,
            c,
            d: rows_padded(&plant.d, 2),
            xh: vec![0.0; cs],
            ramp_bank,
            plain,
            tracked: Vec::new(),
            track_pos: vec![NOT_TRACKED; plant.n_outputs()],
            tracked_cx: Vec::new(),
        };
        // x_h(0) = x0 − x_p(0) (in the stepper's coordinates).
        let xp0: Vec<f64> = {
            let bank = s.active();
            (0..n)
                .map(|j| bank.eval(&bank.x_re, &bank.x_im, j))
                .collect()
        };
        for (j, xp) in xp0.iter().enumerate() {
            s.xh[j] = x0b[j] - xp;
        }
        s.refresh_norm();
        if let Linear::Modal { v, .. } = &s.lin {
            let bound = modal_amplitude_sum(&s.plain, v, n);
            let tau = (x0v_norm + bound).max(1.0);
            if let Linear::Modal { tau2, bound: b, .. } = &mut s.lin {
                *tau2 = tau * tau;
                *b = bound;
            }
        }
        Ok(s)
    }

    fn active(&self) -> &Bank {
        if self.k < self.ramp_steps {
            &self.ramp_bank
        } else {
            &self.plain
        }
    }

    /// Number of states.
    pub fn n_states(&self) -> usize {
        self.n
    }

    /// Step h \[s\].
    pub fn h_s(&self) -> f64 {
        self.h
    }

    /// Whether the stepper runs in the modal basis (else the dense form).
    pub fn is_modal(&self) -> bool {
        matches!(self.lin, Linear::Modal { .. })
    }

    /// `C_j x_h` of one output row (bitwise what the step's tracked evaluation gives).
    #[inline]
    fn cx(&self, j: usize) -> f64 {
        let row = &self.c[j * self.cs..(j + 1) * self.cs];
        match self.lin {
            Linear::Dense { .. } => dot(row, &self.xh),
            Linear::Modal { .. } => kernel::modal_dot(row, &self.xh),
        }
    }

    /// `C_j x_h` of every tracked output (bitwise the `dot` the untracked path uses).
    #[inline]
    fn refresh_cx(&mut self) {
        for t in 0..self.tracked.len() {
            self.tracked_cx[t] = self.cx(self.tracked[t]);
        }
    }

    /// The modal form's z·z after x_h changed outside the kernel.
    fn refresh_norm(&mut self) {
        if let Linear::Modal { znorm2, .. } = &mut self.lin {
            *znorm2 = self.xh.iter().map(|v| v * v).sum();
        }
    }

    /// ‖x_h‖₂ exactly (in the modal form ‖V z‖₂, an n × n product).
    fn xh_norm(&self) -> f64 {
        match &self.lin {
            Linear::Dense { .. } => dot(&self.xh, &self.xh).sqrt(),
            Linear::Modal { v, .. } => {
                let z = nalgebra::DVectorView::from_slice(&self.xh[..self.n], self.n);
                (v * z).norm()
            }
        }
    }

    /// [`Stepper::output`] of an untracked output: `D_j u + C_j x_h + Re Σ Y_ji p_i`.
    #[inline(never)]
    fn output_untracked(&self, j: usize, u: &[f64]) -> f64 {
        let bank = self.active();
        let acc = self.d[2 * j] * u[0] + self.d[2 * j + 1] * u[1] + self.cx(j);
        acc + bank.eval(&bank.y_re, &bank.y_im, j)
    }

    /// Σ_i |X_i| over the plain (post-ramp) bank, X_i = (iω_iI − A)⁻¹ B q_i: a bound on the
    /// steady wave response (the same quantity as [`crate::sim::particular_bound`], from the
    /// bank already solved; in the modal form X_i = V X_z,i).
    pub fn particular_bound(&self) -> f64 {
        match &self.lin {
            Linear::Dense { .. } => self.plain.amplitude_sum(self.n),
            Linear::Modal { bound, .. } => *bound,
        }
    }
}

/// Σ_i |V X_z,i| over the bank's components (modal state channels mapped back to x; one
/// real matrix product per part).
fn modal_amplitude_sum(bank: &Bank, v: &DMatrix<f64>, n: usize) -> f64 {
    let ncp = bank.ncp;
    if ncp == 0 {
        return 0.0;
    }
    let vt = v.transpose();
    let mut sq = vec![0.0; ncp];
    for x in [&bank.x_re, &bank.x_im] {
        // Row-major n × ncp = column-major ncp × n; (V X)ᵀ = Xᵀ Vᵀ.
        let xv = nalgebra::DMatrixView::from_slice(&x[..n * ncp], ncp, n);
        let prod = xv * &vt;
        for col in prod.column_iter() {
            for (s, e) in sq.iter_mut().zip(col.iter()) {
                *s += e * e;
            }
        }
    }
    sq[..bank.len()]
        .iter()
        .map(|s| s.sqrt())
        .filter(|v| v.is_finite())
        .sum()
}

impl Stepper for ExactStepper {
    #[inline]
    fn step(&mut self, u: &[f64]) {
        let n = self.n;
        let (u0, u1) = (u[0], u[1]);
        match &mut self.lin {
            Linear::Dense {
                phi,
                gamma,
                scratch,
            } => {
                // x_h ← Φ x_h + Γ u (padded column-major Φ, Γ; fixed order on every ISA).
                kernel::plant_update(phi, gamma, &self.xh, [u0, u1], scratch);
                std::mem::swap(&mut self.xh, scratch);
                self.refresh_cx();
            }
            Linear::Modal {
                coef,
                tracked_c,
                znorm2,
                ..
            } => {
                // z ← e^{Λh} z + Γ_z u, the tracked C_j V z and z·z in one pass.
                *znorm2 = kernel::modal_step(
                    coef,
                    &mut self.xh,
                    [u0, u1],
                    tracked_c,
                    &mut self.tracked_cx,
                );
            }
        }
        if self.k < self.ramp_steps {
            self.ramp_bank.advance();
        } else {
            self.plain.advance();
        }
        self.k += 1;
        if self.k == self.ramp_steps {
            // Switch banks at t_r: keep x continuous.
            let t = self.k as f64 * self.h;
            self.plain.set_phase(t);
            self.plain.refresh_tracked();
            for j in 0..n {
                let r = self
                    .ramp_bank
                    .eval(&self.ramp_bank.x_re, &self.ramp_bank.x_im, j);
                let q = self.plain.eval(&self.plain.x_re, &self.plain.x_im, j);
                self.xh[j] += r - q;
            }
            self.refresh_cx();
            self.refresh_norm();
        }
    }

    fn time_s(&self) -> f64 {
        self.k as f64 * self.h
    }

    fn step_index(&self) -> u64 {
        self.k
    }

    fn outputs(&self, u: &[f64], y: &mut [f64]) {
        for (j, yj) in y.iter_mut().enumerate().take(self.p) {
            *yj = self.output(j, u);
        }
    }

    #[inline(always)]
    fn output(&self, j: usize, u: &[f64]) -> f64 {
        // The tracked case is a few flops and is inlined into the loop; the untracked one
        // (two dot products) is not.
        match self.track_pos[j] {
            NOT_TRACKED => self.output_untracked(j, u),
            t => {
                let t = t as usize;
                let acc = self.d[2 * j] * u[0] + self.d[2 * j + 1] * u[1] + self.tracked_cx[t];
                acc + self.active().tracked_value(t)
            }
        }
    }

    fn track_outputs(&mut self, outputs: &[usize]) {
        let mut list: Vec<usize> = Vec::new();
        for &j in outputs {
            if j < self.track_pos.len() && !list.contains(&j) && list.len() < 8 {
                list.push(j);
            }
        }
        self.track_pos.iter_mut().for_each(|t| *t = NOT_TRACKED);
        for (t, &j) in list.iter().enumerate() {
            self.track_pos[j] = t as u8;
        }
        self.ramp_bank.set_tracked(&list);
        self.plain.set_tracked(&list);
        if let Linear::Modal { tracked_c, .. } = &mut self.lin {
            let cs = self.cs;
            let mut packed = Vec::with_capacity(list.len() * cs);
            for &j in &list {
                packed.extend_from_slice(&self.c[j * cs..(j + 1) * cs]);
            }
            *tracked_c = packed.into();
        }
        self.tracked = list;
        self.tracked_cx = vec![0.0; self.tracked.len()];
        self.refresh_cx();
    }

    fn state(&self, x: &mut [f64]) {
        let bank = self.active();
        let n = self.n;
        match &self.lin {
            Linear::Dense { .. } => {
                for (j, xj) in x.iter_mut().enumerate().take(n) {
                    *xj = self.xh[j] + bank.eval(&bank.x_re, &bank.x_im, j);
                }
            }
            Linear::Modal { v, .. } => {
                let w = nalgebra::DVector::from_fn(n, |j, _| {
                    self.xh[j] + bank.eval(&bank.x_re, &bank.x_im, j)
                });
                let xv = v * w;
                for (xj, vj) in x.iter_mut().zip(xv.iter()) {
                    *xj = *vj;
                }
            }
        }
    }

    fn wave_force(&self) -> [f64; 2] {
        let bank = self.active();
        [
            bank.eval(&bank.f_re, &bank.f_im, 0),
            bank.eval(&bank.f_re, &bank.f_im, 1),
        ]
    }

    /// Dense form: ‖x_h‖₂. Modal form: ‖z‖₂ while ‖z‖₂ ≤ τ = max(1, ‖x0‖₂ + Σ_i |X_i|), an
    /// upper bound on ‖x_h‖₂ = ‖V z‖₂ (‖V‖₂ ≤ 1) below the driver's divergence limit for
    /// every `divergence_factor` ≥ 1; above τ, ‖V z‖₂ exactly (n² flops). So the driver's
    /// test `divergence_norm() > limit` is exactly `‖x_h‖₂ > limit` whenever limit ≥ τ.
    #[inline]
    fn divergence_norm(&self) -> f64 {
        match &self.lin {
            Linear::Dense { .. } => dot(&self.xh, &self.xh).sqrt(),
            Linear::Modal { znorm2, tau2, .. } => {
                if *znorm2 <= *tau2 {
                    znorm2.sqrt()
                } else {
                    self.xh_norm()
                }
            }
        }
    }

    /// ‖x_h‖₂ > `limit` (or NaN), decided from z·z (no square root) unless the bound
    /// ‖z‖₂ ≥ ‖x_h‖₂ exceeds the limit; then ‖V z‖₂ is formed.
    #[inline]
    fn diverged(&self, limit: f64) -> bool {
        match &self.lin {
            Linear::Dense { .. } => {
                let nrm = self.divergence_norm();
                nrm.is_nan() || nrm > limit
            }
            Linear::Modal { znorm2, .. } => {
                if *znorm2 < limit * limit {
                    return false;
                }
                let nrm = self.xh_norm();
                nrm.is_nan() || nrm > limit
            }
        }
    }

    fn add_channel(
        &mut self,
        weights: &[(usize, f64)],
        wave: &[Complex64],
    ) -> Result<usize, StepError> {
        let (crow, drow) = combine_rows(
            &self.c,
            &self.d,
            self.cs,
            self.p,
            weights,
            wave.len(),
            self.plain.len(),
        )?;
        let index = self.track_pos.len();
        self.c.extend(crow);
        self.d.extend(drow);
        self.plain.add_row(weights, wave, &[1.0]);
        self.ramp_bank.add_row(weights, wave, &[0.5, -0.25, -0.25]);
        self.track_pos.push(NOT_TRACKED);
        Ok(index)
    }
}

/// Classical RK4 stepper (for comparison); see the module docs.
#[derive(Debug, Clone)]
pub struct Rk4Stepper {
    n: usize,
    p: usize,
    h: f64,
    k: u64,
    ramp_s: f64,
    a: Vec<f64>,
    b: Vec<f64>,
    c: Vec<f64>,
    d: Vec<f64>,
    x: Vec<f64>,
    k1: Vec<f64>,
    k2: Vec<f64>,
    k3: Vec<f64>,
    k4: Vec<f64>,
    tmp: Vec<f64>,
    omega: Vec<f64>,
    q_re: [Vec<f64>; 2],
    q_im: [Vec<f64>; 2],
    p_re: Vec<f64>,
    p_im: Vec<f64>,
    rot_re: Vec<f64>,
    rot_im: Vec<f64>,
    half_re: Vec<f64>,
    half_im: Vec<f64>,
    s_re: Vec<f64>,
    s_im: Vec<f64>,
    /// Wave coefficients (re, im) of the derived channels (outputs `p..`).
    extra_wave: Vec<(Vec<f64>, Vec<f64>)>,
}

impl Rk4Stepper {
    /// Build for `plant` at step `h_s` (refused outside RK4's stability region), same inputs
    /// as [`ExactStepper::new`]; the ramp is applied analytically (rounded to whole steps, like
    /// the exact stepper).
    pub fn new(
        plant: &Plant,
        h_s: f64,
        waves: &[WaveComponent],
        ramp_s: f64,
        x0: &[f64],
    ) -> Result<Self, StepError> {
        let n = check_inputs(plant, h_s, waves, ramp_s, x0, true, None)?;
        let row_major = |m: &DMatrix<f64>| {
            let mut v = Vec::with_capacity(m.len());
            for i in 0..m.nrows() {
                v.extend(m.row(i).iter());
            }
            v
        };
        let nc = waves.len();
        let mut q_re = [vec![0.0; nc], vec![0.0; nc]];
        let mut q_im = [vec![0.0; nc], vec![0.0; nc]];
        let mut rot_re = vec![0.0; nc];
        let mut rot_im = vec![0.0; nc];
        let mut half_re = vec![0.0; nc];
        let mut half_im = vec![0.0; nc];
        for (i, w) in waves.iter().enumerate() {
            let q = w.amplitudes();
            for j in 0..2 {
                q_re[j][i] = q[j].re;
                q_im[j][i] = q[j].im;
            }
            let r = Complex64::from_polar(1.0, w.omega_e_rad_s * h_s);
            let hh = Complex64::from_polar(1.0, w.omega_e_rad_s * h_s * 0.5);
            rot_re[i] = r.re;
            rot_im[i] = r.im;
            half_re[i] = hh.re;
            half_im[i] = hh.im;
        }
        Ok(Rk4Stepper {
            n,
            p: plant.n_outputs(),
            h: h_s,
            k: 0,
            ramp_s: (ramp_s / h_s).round() * h_s,
            a: row_major(&plant.a),
            b: row_major(&plant.b),
            c: row_major(&plant.c),
            d: row_major(&plant.d),
            x: if x0.is_empty() {
                vec![0.0; n]
            } else {
                x0.to_vec()
            },
            k1: vec![0.0; n],
            k2: vec![0.0; n],
            k3: vec![0.0; n],
            k4: vec![0.0; n],
            tmp: vec![0.0; n],
            omega: waves.iter().map(|w| w.omega_e_rad_s).collect(),
            q_re,
            q_im,
            p_re: vec![1.0; nc],
            p_im: vec![0.0; nc],
            rot_re,
            rot_im,
            half_re,
            half_im,
            s_re: vec![0.0; nc],
            s_im: vec![0.0; nc],
            extra_wave: Vec::new(),
        })
    }

    fn ramp(&self, t: f64) -> f64 {
        if self.ramp_s > 0.0 && t < self.ramp_s {
            0.5 * (1.0 - (std::f64::consts::PI * t / self.ramp_s).cos())
        } else {
            1.0
        }
    }

    fn force_at(&self, pr: &[f64], pi: &[f64], t: f64) -> [f64; 2] {
        let r = self.ramp(t);
        [
            r * re_dot_plain(&self.q_re[0], &self.q_im[0], pr, pi),
            r * re_dot_plain(&self.q_re[1], &self.q_im[1], pr, pi),
        ]
    }

    fn deriv(a: &[f64], b: &[f64], n: usize, x: &[f64], f: [f64; 2], out: &mut [f64]) {
        for i in 0..n {
            let row = &a[i * n..(i + 1) * n];
            let mut acc = b[2 * i] * f[0] + b[2 * i + 1] * f[1];
            for (aij, xj) in row.iter().zip(x) {
                acc += aij * xj;
            }
            out[i] = acc;
        }
    }
}

impl Stepper for Rk4Stepper {
    fn step(&mut self, u: &[f64]) {
        let n = self.n;
        let h = self.h;
        let t = self.k as f64 * h;
        let f0 = self.force_at(&self.p_re, &self.p_im, t);
        // Phasors at t + h/2.
        for i in 0..self.omega.len() {
            let (a, b) = (self.p_re[i], self.p_im[i]);
            self.s_re[i] = a * self.half_re[i] - b * self.half_im[i];
            self.s_im[i] = a * self.half_im[i] + b * self.half_re[i];
        }
        let fh = self.force_at(&self.s_re, &self.s_im, t + 0.5 * h);
        rotate_plain(&mut self.p_re, &mut self.p_im, &self.rot_re, &self.rot_im);
        let f1 = self.force_at(&self.p_re, &self.p_im, t + h);
        let add = |f: [f64; 2]| [f[0] + u[0], f[1] + u[1]];
        Self::deriv(&self.a, &self.b, n, &self.x, add(f0), &mut self.k1);
        for i in 0..n {
            self.tmp[i] = self.x[i] + 0.5 * h * self.k1[i];
        }
        Self::deriv(&self.a, &self.b, n, &self.tmp, add(fh), &mut self.k2);
        for i in 0..n {
            self.tmp[i] = self.x[i] + 0.5 * h * self.k2[i];
        }
        Self::deriv(&self.a, &self.b, n, &self.tmp, add(fh), &mut self.k3);
        for i in 0..n {
            self.tmp[i] = self.x[i] + h * self.k3[i];
        }
        Self::deriv(&self.a, &self.b, n, &self.tmp, add(f1), &mut self.k4);
        for i in 0..n {
            self.x[i] += h / 6.0 * (self.k1[i] + 2.0 * self.k2[i] + 2.0 * self.k3[i] + self.k4[i]);
        }
        self.k += 1;
    }

    fn time_s(&self) -> f64 {
        self.k as f64 * self.h
    }

    fn step_index(&self) -> u64 {
        self.k
    }

    fn outputs(&self, u: &[f64], y: &mut [f64]) {
        let n = self.n;
        let f = self.wave_force();
        let (g0, g1) = (u[0] + f[0], u[1] + f[1]);
        for (j, yj) in y.iter_mut().enumerate().take(self.p) {
            let row = &self.c[j * n..(j + 1) * n];
            *yj = self.d[2 * j] * g0 + self.d[2 * j + 1] * g1 + dot(row, &self.x);
        }
    }

    fn output(&self, j: usize, u: &[f64]) -> f64 {
        let n = self.n;
        let f = self.wave_force();
        let row = &self.c[j * n..(j + 1) * n];
        let y =
            self.d[2 * j] * (u[0] + f[0]) + self.d[2 * j + 1] * (u[1] + f[1]) + dot(row, &self.x);
        match j.checked_sub(self.p).and_then(|e| self.extra_wave.get(e)) {
            Some((wr, wi)) if !wr.is_empty() => {
                y + self.ramp(self.time_s()) * re_dot_plain(wr, wi, &self.p_re, &self.p_im)
            }
            _ => y,
        }
    }

    fn add_channel(
        &mut self,
        weights: &[(usize, f64)],
        wave: &[Complex64],
    ) -> Result<usize, StepError> {
        let (crow, drow) = combine_rows(
            &self.c,
            &self.d,
            self.n,
            self.p,
            weights,
            wave.len(),
            self.omega.len(),
        )?;
        self.c.extend(crow);
        self.d.extend(drow);
        self.extra_wave.push((
            wave.iter().map(|c| c.re).collect(),
            wave.iter().map(|c| c.im).collect(),
        ));
        Ok(self.p + self.extra_wave.len() - 1)
    }

    fn state(&self, x: &mut [f64]) {
        x[..self.n].copy_from_slice(&self.x);
    }

    fn wave_force(&self) -> [f64; 2] {
        self.force_at(&self.p_re, &self.p_im, self.time_s())
    }

    fn divergence_norm(&self) -> f64 {
        self.x.iter().map(|v| v * v).sum::<f64>().sqrt()
    }
}
