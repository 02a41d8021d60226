//! The closed loop: measure → controller → actuators → foil and tab forces, as a [`LoopHook`].
//!
//! Each step k, [`ClosedLoop::forces`]:
//!
//! 1. measures what the controller reads ([`crate::control::Controller::signals`]; the
//!    accelerations only if not switched off with [`ClosedLoop::set_measure_accelerations`])
//!    and only at the instants it reads them
//!    ([`crate::control::Controller::reads_measurement_at`]: a controller sampled at 50 Hz
//!    in a 100 Hz loop is measured every second step) into a [`Measurement`];
//! 2. calls the controller (`Box<dyn Controller>`; a [`crate::control::Sampled`] wrapper gives
//!    it its own sample rate with a zero-order hold) for the demand (deviation from the bias);
//! 3. advances the servos from t_k to t_{k+1} with that command held (exact lag, rate limit,
//!    angle limit) and computes the surface forces from each servo's **mean angle over the
//!    step** ([`crate::actuators::Servo::update_mean`]: the exact mean of the lag solution when
//!    no limit acts, the mean of the end angles when one does);
//! 4. writes u_k = (F3, F5) held over the step.
//!
//! So a command acts within the step it is given in, and the held force has the impulse of
//! the continuous servo path: the controller → servo → force chain is second order in dt (the
//! earlier scheme, force from the angle at t_k reached with the command of t_{k−1}, lagged by
//! about 1.5 steps and was first order; with the Froude-scaled servo time constant 0.0213 s and
//! dt = 0.01 s that cost 0.57 % on the stern acceleration between dt and dt/2).
//!
//! ## Where the foil terms live (one consistent approach)
//!
//! The **linear** part of every surface — the T-foil's added mass `m_a`, the passive damping
//! and stiffness of its motion-induced incidence `−η5 + (−η̇3 + l_T η̇5)/U`, and the wave
//! orbital-velocity lift `K w/U` when a foil includes it — is put **into the plant**
//! ([`plant_with_lift_terms`]: exact LTI block, so a fixed foil adds exactly
//! `l_T² K/U` of pitch damping, integrated exactly) and into the wave components
//! ([`add_orbital_forcing`]: the orbital lift of each component, from the same components and
//! phases as the excitation, integrated exactly like the excitation). The hook then returns
//! only the control lift and the stall correction
//! ([`LiftMode::ControlAndNonlinear`]: `K (clip(α_eff) − clip(δ_bias)) − K (α_eff − δ)`), so
//! nothing is counted twice and the total is the full nonlinear lift. The stall clip needs
//! the induced angle α_eff − δ: from the measured pitch, heave velocity and pitch rate, or,
//! when a foil includes the orbital velocity, from one **derived plant channel** per distinct
//! foil position ([`crate::sim::Stepper::add_channel`], set up in [`LoopHook::prepare`]):
//! `−η5 + (w − η̇3 + x η̇5)/U` as one row of C and D plus the orbital velocity's wave
//! coefficients on the stepper's own phasors (same components, phases and ramp as the
//! excitation), so there is no second phasor bank and the orbital velocity costs nothing
//! beyond that channel.
//!
//! ## Cost
//!
//! Per step, as tracked stepper outputs (their wave parts come out of the phasor-advance
//! pass, [`LoopHook::prepare`]): the pitch, heave velocity and pitch rate the foils need (or
//! one derived channel per foil position with the orbital velocity) and the signals of a
//! controller that samples at every step; a slower controller's signals are evaluated on
//! demand at its sample instants. Then one controller update, one servo update per actuator
//! and one force per surface from constants computed once ([`LiftConstants`]). Only when
//! samples carry wave elevations (logs) does a phasor bank advance. A metrics-only observer
//! ([`crate::sim::SampleDetail::Metrics`]) gets the motions it reads and the actuator command,
//! angle and flags ([`LoopHook::fill_sample_motion`]). No allocation per step (fixed-size
//! demand, angle and force buffers; the sample's actuator and loop vectors are filled in place
//! after the first step).

use super::driver::{Integrator, LoopHook, Measure};
use super::sample::{ActuatorSample, LoopSample, Observer, ObserverError, Sample, SampleDetail};
use super::stepper::{check_rate, StepError, Stepper, WaveComponent};
use crate::actuators::{
    ActuatorSet, FoilInflow, LiftConstants, LiftMode, LinearLiftTerms, Surface, SurfaceForce,
    MAX_ACTUATORS, MIN_LIFT_SPEED_MPS,
};
use crate::control::{ActuatorDemand, Controller, Measurement, PidLoopSpec, SignalSet};
use crate::error::InvalidInput;
use crate::model::{
    ModelError, Plant, OUT_HEAVE, OUT_HEAVE_ACC, OUT_HEAVE_VEL, OUT_PITCH, OUT_PITCH_ACC,
    OUT_PITCH_RATE, OUT_POINTS, STATE_HEAVE_VEL, STATE_PITCH, STATE_PITCH_RATE,
};
use crate::waves::{PhasorBank, WaveChannel, WaveField};
use nalgebra::{DMatrix, Matrix2};
use num_complex::Complex64;

/// The plant with the linear terms of fixed lifting surfaces added to its exact LTI block:
/// `(M + A_f) η̈ + … + B_f η̇ + C_f η = u` with `A_f`, `B_f`, `C_f` from `terms`
/// ([`LinearLiftTerms`], summed over the surfaces; the control and orbital derivatives are not
/// used here). The acceleration rows of A, B, C, D are re-solved with the new mass matrix;
/// the radiation states and outputs are unchanged (the foil is not part of the radiation
/// problem). `mass_matrix` and `restoring` are updated.
pub fn plant_with_lift_terms(plant: &Plant, terms: &LinearLiftTerms) -> Result<Plant, ModelError> {
    let n = plant.n_states();
    let m = Matrix2::new(
        plant.mass_matrix[0][0],
        plant.mass_matrix[0][1],
        plant.mass_matrix[1][0],
        plant.mass_matrix[1][1],
    );
    // Force rows F = M · (acceleration rows of A).
    let mut f = DMatrix::zeros(2, n);
    for j in 0..n {
        for i in 0..2 {
            f[(i, j)] = m[(i, 0)] * plant.a[(2, j)] + m[(i, 1)] * plant.a[(3, j)];
        }
    }
    f[(0, STATE_PITCH)] -= terms.c35;
    f[(1, STATE_PITCH)] -= terms.c55;
    f[(0, STATE_HEAVE_VEL)] -= terms.b33;
    f[(0, STATE_PITCH_RATE)] -= terms.b35;
    f[(1, STATE_HEAVE_VEL)] -= terms.b53;
    f[(1, STATE_PITCH_RATE)] -= terms.b55;
    let mt = m + Matrix2::new(terms.a33, terms.a35, terms.a35, terms.a55);
    if mt.determinant() <= 0.0 || mt[(0, 0)] <= 0.0 || !mt.iter().all(|v| v.is_finite()) {
        return Err(ModelError::Mass(format!(
            "{mt:?} (hull plus foil added mass)"
        )));
    }
    let minv = mt
        .try_inverse()
        .ok_or_else(|| ModelError::Mass("singular with the foil added mass".into()))?;
    let mut out = plant.clone();
    let mut acc = DMatrix::zeros(2, n);
    for j in 0..n {
        for i in 0..2 {
            acc[(i, j)] = minv[(i, 0)] * f[(0, j)] + minv[(i, 1)] * f[(1, j)];
        }
    }
    for j in 0..n {
        out.a[(2, j)] = acc[(0, j)];
        out.a[(3, j)] = acc[(1, j)];
        out.c[(OUT_HEAVE_ACC, j)] = acc[(0, j)];
        out.c[(OUT_PITCH_ACC, j)] = acc[(1, j)];
    }
    for i in 0..2 {
        for k in 0..2 {
            out.b[(2 + i, k)] = minv[(i, k)];
            out.d[(OUT_HEAVE_ACC + i, k)] = minv[(i, k)];
        }
    }
    for (q, pt) in plant.points.iter().enumerate() {
        let row = OUT_POINTS + 2 * q + 1;
        for j in 0..n {
            out.c[(row, j)] = acc[(0, j)] - pt.x_m * acc[(1, j)];
        }
        for k in 0..2 {
            out.d[(row, k)] = minv[(0, k)] - pt.x_m * minv[(1, k)];
        }
    }
    out.mass_matrix = [[mt[(0, 0)], mt[(0, 1)]], [mt[(1, 0)], mt[(1, 1)]]];
    out.restoring[0][1] += terms.c35;
    out.restoring[1][1] += terms.c55;
    if out.a.iter().any(|v| !v.is_finite()) {
        return Err(ModelError::Database(
            "non-finite plant matrix with the foil terms".into(),
        ));
    }
    Ok(out)
}

/// Add the linear orbital-velocity lift of every surface that includes it to the wave
/// components: `F3_i += (K/U) W_i`, `F5_i += −x (K/U) W_i` with `W_i` the complex vertical
/// orbital velocity of component i at the foil (x, y, −depth), from the same field (same
/// components and phases) as the excitation. `waves` must be in the field's component order
/// (as [`wave_components`] builds them).
pub fn add_orbital_forcing(
    waves: &mut [WaveComponent],
    field: &WaveField,
    actuators: &ActuatorSet,
    rho: f64,
    speed_mps: f64,
) {
    for a in actuators.actuators() {
        let Some(z) = a.orbital_velocity_depth() else {
            continue;
        };
        let t = a.linear_terms(rho, speed_mps);
        let ch = field.vertical_velocity_channel(a.x_m(), a.y_m(), z);
        for (i, w) in waves.iter_mut().enumerate() {
            // The channel coefficient holds a e^{iε}; the component keeps its phase apart.
            let e = Complex64::from_polar(1.0, -w.phase_rad);
            let wi = ch.coefficient(i) * e;
            w.f3_n += wi * t.f3_per_w;
            w.f5_nm += wi * t.f5_per_w;
        }
    }
}

/// Which wave components fell outside the database's frequency range.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ExcitationCoverage {
    /// Components above the highest database frequency (excitation set to 0).
    pub above: usize,
    /// Components below the lowest database frequency (excitation held at the lowest one).
    pub below: usize,
    /// Fraction of the wave variance Σa²/2 in those components.
    pub variance_fraction_outside: f64,
}

/// Simulator wave components of a realised field: per component the database excitation
/// `F3(ω), F5(ω)` (per unit amplitude, crest at the origin at t = 0) linearly interpolated
/// in absolute ω (real and imaginary parts), times the amplitude, at the signed encounter
/// frequency (`conj F` for ω_e < 0), with the component's phase. Above the database range the
/// excitation is taken as 0 (short waves; reported in the coverage), below it is held at the
/// lowest frequency's value.
pub fn wave_components(
    db: &crate::hydro::HydroDatabase,
    field: &WaveField,
) -> (Vec<WaveComponent>, ExcitationCoverage) {
    let om = &db.omega_rad_s;
    let mut idx: Vec<usize> = (0..om.len()).collect();
    idx.sort_by(|&i, &j| om[i].total_cmp(&om[j]));
    let interp = |w: f64| -> (Complex64, Complex64, i8) {
        let (Some(&lo), Some(&hi)) = (idx.first(), idx.last()) else {
            return (Complex64::default(), Complex64::default(), 1);
        };
        if w > om[hi] {
            return (Complex64::default(), Complex64::default(), 1);
        }
        if w <= om[lo] {
            return (db.f3[lo], db.f5[lo], if w < om[lo] { -1 } else { 0 });
        }
        for p in idx.windows(2) {
            let (i, j) = (p[0], p[1]);
            if w >= om[i] && w <= om[j] {
                let span = om[j] - om[i];
                let t = if span > 0.0 { (w - om[i]) / span } else { 0.0 };
                return (
                    db.f3[i] + (db.f3[j] - db.f3[i]) * t,
                    db.f5[i] + (db.f5[j] - db.f5[i]) * t,
                    0,
                );
            }
        }
        (db.f3[hi], db.f5[hi], 0)
    };
    let mut cov = ExcitationCoverage::default();
    let total: f64 = field.components.iter().map(|c| c.amplitude.powi(2)).sum();
    let mut outside = 0.0;
    let comps = field
        .components
        .iter()
        .map(|c| {
            let (f3, f5, flag) = interp(c.omega);
            if flag != 0 {
                outside += c.amplitude.powi(2);
                if flag > 0 {
                    cov.above += 1;
                } else {
                    cov.below += 1;
                }
            }
            let s = |f: Complex64| crate::waves::signed_transfer(c.omega_e, f) * c.amplitude;
            WaveComponent {
                omega_e_rad_s: c.omega_e,
                f3_n: s(f3),
                f5_nm: s(f5),
                phase_rad: c.phase,
            }
        })
        .collect();
    cov.variance_fraction_outside = if total > 0.0 { outside / total } else { 0.0 };
    (comps, cov)
}

/// Check every actuator's servo rate 1/T_a against the step (`check_rate`): a step too
/// coarse to resolve the servo lag is refused.
pub fn check_actuator_rates(actuators: &ActuatorSet, dt_s: f64) -> Result<(), StepError> {
    for a in actuators.actuators() {
        let tc = a.servo().limits().time_constant_s;
        if tc > 0.0 {
            check_rate(dt_s, 1.0 / tc).map_err(|e| match e {
                StepError::TooCoarse {
                    h_s,
                    max_abs_lambda,
                    h_lambda,
                    limit,
                } => StepError::Invalid(format!(
                    "dt = {h_s} s is too coarse for actuator `{}` (time constant {tc} s): \
                     dt/T_a = {h_lambda:.3} > {limit} (rate {max_abs_lambda:.3} rad/s); use \
                     dt <= {:.4} s",
                    a.name(),
                    limit * tc
                )),
                other => other,
            })?;
        }
    }
    Ok(())
}

/// Where the sample wave elevations are taken (ship frame, from the origin at the LCG).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WavePoints {
    /// Bow reference x \[m\].
    pub bow_x_m: f64,
    /// Stern reference x \[m\].
    pub stern_x_m: f64,
}

/// How the loop gets each T-foil's motion- and wave-induced angle of attack.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum FoilInduced {
    /// From the measured pitch, heave velocity and pitch rate (`TFoil::induced_angle`): used
    /// when the controller reads (nearly) all of them every step anyway and no foil includes
    /// the orbital velocity.
    FromMotions,
    /// One derived plant channel per distinct foil position (`Stepper::add_channel`), index
    /// per actuator in `alpha_channel`.
    Channel,
}

/// No channel.
const NO_CHANNEL: usize = usize::MAX;

/// The closed-loop [`LoopHook`]: see the module docs.
pub struct ClosedLoop {
    actuators: ActuatorSet,
    controller: Box<dyn Controller>,
    rho: f64,
    speed_mps: f64,
    dt_s: f64,
    ramp_s: f64,
    /// The controller's demand of the last step (written in place by
    /// [`Controller::update_into`]).
    demand: ActuatorDemand,
    /// What the controller was given at the last step (reused: no per-step construction);
    /// its actuator angles are the servo angles at t_k (before this step's advance), which
    /// the samples show.
    measurement: Measurement,
    /// Mean servo angles over [t_k, t_{k+1}] (the applied ones).
    angles_mean: [f64; MAX_ACTUATORS],
    orbital_w: [f64; MAX_ACTUATORS],
    forces: [SurfaceForce; MAX_ACTUATORS],
    inflow: FoilInflow,
    /// Phasor bank on the field's components (only for sample wave elevations).
    bank: Option<PhasorBank>,
    /// Orbital-velocity channel per actuator (None: not included).
    orbital: Vec<Option<WaveChannel>>,
    /// Elevation channels: bow, CG, stern, then one per actuator (only with `bank` and
    /// sample waves on).
    elevation: Vec<WaveChannel>,
    sample_waves: bool,
    t_s: f64,
    accelerations: bool,
    /// What the controller measures (set by `prepare`).
    measured: SignalSet,
    induced: FoilInduced,
    /// Per actuator: the stepper channel of its induced angle (`FoilInduced::Channel`).
    alpha_channel: [usize; MAX_ACTUATORS],
    /// Per actuator: the stepper channel of its orbital velocity, evaluated only for full
    /// samples (the record's lift), or `NO_CHANNEL`.
    orbital_channel: [usize; MAX_ACTUATORS],
    /// The outputs `forces` reads every step (from `prepare`).
    used: Vec<usize>,
    /// Per actuator: its lift constants at this ρ and U.
    lift: [LiftConstants; MAX_ACTUATORS],
    /// Whether `forces` forms the foils' hull inflow from the motions (some T-foil and
    /// `FoilInduced::FromMotions`).
    motion_inflow: bool,
    /// Per actuator i: actuator i + 1 has bitwise the same servo, lift constants and channels
    /// (its port/starboard twin).
    pair_next: [bool; MAX_ACTUATORS],
    /// Per actuator j: its servo has agreed bit for bit with that of its twin j − 1 at every
    /// step so far.
    synced: [bool; MAX_ACTUATORS],
    /// Whether twins share their step (default true; see [`ClosedLoop::set_share_twins`]).
    share_twins: bool,
}

impl ClosedLoop {
    /// A closed loop of `actuators` driven by `controller` at speed U in water of density ρ,
    /// stepping at `dt_s`. `field` (the realised sea the excitation came from) and `ramp_s`
    /// (the same ramp as the simulation) are needed when a foil includes the orbital velocity
    /// or when `sample_waves` asks for wave elevations in the samples (bow, CG, stern and at
    /// each actuator). Refuses a step too coarse for any servo (see [`check_actuator_rates`]).
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        actuators: ActuatorSet,
        controller: Box<dyn Controller>,
        rho: f64,
        speed_mps: f64,
        dt_s: f64,
        ramp_s: f64,
        field: Option<&WaveField>,
        sample_waves: Option<WavePoints>,
    ) -> Result<Self, StepError> {
        check_actuator_rates(&actuators, dt_s)?;
        let ramp_steps = (ramp_s.max(0.0) / dt_s).round();
        let ramp_s = ramp_steps * dt_s;
        let mut orbital = Vec::with_capacity(actuators.len());
        let mut elevation = Vec::new();
        let mut bank = None;
        if let Some(f) = field {
            for a in actuators.actuators() {
                orbital.push(
                    a.orbital_velocity_depth()
                        .map(|z| f.vertical_velocity_channel(a.x_m(), a.y_m(), z)),
                );
            }
            if let Some(p) = sample_waves {
                elevation.push(f.elevation_channel(p.bow_x_m, 0.0));
                elevation.push(f.elevation_channel(0.0, 0.0));
                elevation.push(f.elevation_channel(p.stern_x_m, 0.0));
                for a in actuators.actuators() {
                    elevation.push(f.elevation_channel(a.x_m(), a.y_m()));
                }
            }
            if !elevation.is_empty() {
                bank = Some(f.phasor_bank(dt_s));
            }
        } else {
            orbital.resize(actuators.len(), None);
            if actuators
                .actuators()
                .iter()
                .any(|a| a.orbital_velocity_depth().is_some())
            {
                return Err(StepError::Invalid(
                    "a T-foil includes the orbital velocity but no wave field was given".into(),
                ));
            }
        }
        let n_actuators = actuators.len();
        let mut lift = [LiftConstants::default(); MAX_ACTUATORS];
        for (l, a) in lift.iter_mut().zip(actuators.actuators()) {
            *l = a.lift_constants(rho, speed_mps);
        }
        Ok(Self {
            actuators,
            controller,
            rho,
            speed_mps,
            dt_s,
            ramp_s,
            demand: ActuatorDemand::zeros(n_actuators),
            measurement: Measurement::default(),
            angles_mean: [0.0; MAX_ACTUATORS],
            orbital_w: [0.0; MAX_ACTUATORS],
            forces: [SurfaceForce::default(); MAX_ACTUATORS],
            inflow: FoilInflow::default(),
            sample_waves: !elevation.is_empty(),
            bank,
            orbital,
            elevation,
            t_s: f64::NAN,
            accelerations: true,
            measured: SignalSet::ALL,
            induced: FoilInduced::FromMotions,
            alpha_channel: [NO_CHANNEL; MAX_ACTUATORS],
            orbital_channel: [NO_CHANNEL; MAX_ACTUATORS],
            used: vec![OUT_HEAVE, OUT_HEAVE_VEL, OUT_PITCH, OUT_PITCH_RATE],
            lift,
            motion_inflow: false,
            pair_next: [false; MAX_ACTUATORS],
            synced: [false; MAX_ACTUATORS],
            share_twins: true,
        })
        .map(|mut h: Self| {
            h.find_twins();
            h
        })
    }

    /// Set `motion_inflow`, `pair_next` and `synced` for the current induced-angle choice and
    /// channels and the current servo states.
    fn find_twins(&mut self) {
        let acts = self.actuators.actuators();
        let n = acts.len();
        self.motion_inflow = self.induced == FoilInduced::FromMotions
            && acts
                .iter()
                .any(|a| matches!(a.surface(), Surface::TFoil(_)));
        self.pair_next = [false; MAX_ACTUATORS];
        self.synced = [false; MAX_ACTUATORS];
        if !self.share_twins {
            return;
        }
        for i in 0..n.saturating_sub(1) {
            let j = i + 1;
            let second = i > 0 && self.pair_next[i - 1];
            let twins = !second
                && self.lift[i].same_bits(&self.lift[j])
                && self.alpha_channel[i] == self.alpha_channel[j]
                && self.orbital_channel[i] == NO_CHANNEL
                && self.orbital_channel[j] == NO_CHANNEL
                && self.actuators.servos_same_bits(i, j);
            self.pair_next[i] = twins;
            self.synced[j] = twins;
        }
    }

    /// Let a port/starboard twin (the actuator after another with bitwise the same servo,
    /// lift constants and channels, in the same state) take that actuator's servo step and
    /// force whenever it gets the same demand bits (default true). The results are the same
    /// bits either way (test `twin_sharing_changes_no_bit`); off, every actuator is stepped
    /// on its own (a reference for tests and benchmarks).
    pub fn set_share_twins(&mut self, on: bool) {
        self.share_twins = on;
        self.find_twins();
    }

    /// Measure the heave and pitch accelerations for the controller (default true). They
    /// cost two plant-output evaluations per step; switch them off when no loop feeds back an
    /// acceleration (the measurement then holds 0 there).
    pub fn set_measure_accelerations(&mut self, on: bool) {
        self.accelerations = on;
    }

    /// Give the sample one named actuator entry per actuator (allocates on the first sample
    /// only; later samples are filled in place).
    #[inline]
    fn ensure_actuator_slots(&self, s: &mut Sample) {
        if s.actuators.len() != self.actuators.len() {
            self.make_actuator_slots(s);
        }
    }

    #[cold]
    #[inline(never)]
    fn make_actuator_slots(&self, s: &mut Sample) {
        s.actuators = self
            .actuators
            .actuators()
            .iter()
            .map(|a| ActuatorSample {
                name: a.name().to_string(),
                ..Default::default()
            })
            .collect();
    }

    /// True when `s` is the sample of the step the last `forces` call was for (the servos have
    /// then already moved on to t_{k+1}; the sample shows the angles at t_k). False for the
    /// final sample of a run, taken without a `forces` call.
    #[inline]
    fn sample_is_now(&self, s: &Sample) -> bool {
        s.t_s.to_bits() == self.t_s.to_bits()
    }

    /// The actuators (servo states after the run).
    pub fn actuators(&self) -> &ActuatorSet {
        &self.actuators
    }

    /// The controller.
    pub fn controller(&self) -> &dyn Controller {
        self.controller.as_ref()
    }

    /// Change the constants of control loop `index` during a run ([`Controller::retune_loop`]:
    /// gains, set-point, bias, filter, anti-windup, output limits), acting at the
    /// controller's next sample. Call it between steps (a live tuning session does it before
    /// a step's [`LoopHook::forces`]); a run without such calls is not affected in any way.
    pub fn retune_loop(&mut self, index: usize, spec: &PidLoopSpec) -> Result<(), InvalidInput> {
        self.controller.retune_loop(index, spec)
    }

    /// Move the neutral angle of actuator `index` to `bias_rad` during a run
    /// ([`ActuatorSet::set_bias`]): its servo is commanded `bias + demand` from the next step
    /// on. The surface forces stay perturbations about the run's starting equilibrium (the
    /// bias the run began with, [`LiftConstants`]), so a new bias acts on the hull as the
    /// lift of the deflection `new − old bias`: a steady change of trim and sinkage, which a
    /// run started with the new bias would not show (its equilibrium includes it).
    pub fn set_actuator_bias(&mut self, index: usize, bias_rad: f64) -> Result<(), InvalidInput> {
        self.actuators.set_bias(index, bias_rad)?;
        // Twins share their step only while their servos agree bit for bit.
        self.find_twins();
        Ok(())
    }
}

impl LoopHook for ClosedLoop {
    #[inline]
    fn forces(&mut self, t_s: f64, m: &Measure<'_>, u: &mut [f64; 2]) {
        let n = self.actuators.len();
        self.t_s = t_s;
        if let Some(bank) = &mut self.bank {
            let k = (t_s / self.dt_s).round() as u64;
            while bank.step() < k {
                bank.advance();
            }
        }
        // Only what the controller reads, and only when it reads it (the rest holds 0).
        let reads = self.controller.reads_measurement_at(t_s);
        let set = if reads {
            self.measured
        } else {
            SignalSet::NONE
        };
        let y = &mut self.measurement;
        y.t_s = t_s;
        y.heave_m = read_if(set, SignalSet::HEAVE, m, OUT_HEAVE);
        y.heave_vel_mps = read_if(set, SignalSet::HEAVE_VELOCITY, m, OUT_HEAVE_VEL);
        y.heave_acc_mps2 = read_if(set, SignalSet::HEAVE_ACCELERATION, m, OUT_HEAVE_ACC);
        y.pitch_rad = read_if(set, SignalSet::PITCH, m, OUT_PITCH);
        y.pitch_rate_rad_s = read_if(set, SignalSet::PITCH_RATE, m, OUT_PITCH_RATE);
        y.pitch_acc_rad_s2 = read_if(set, SignalSet::PITCH_ACCELERATION, m, OUT_PITCH_ACC);
        self.actuators.angles_into(&mut y.actuator_angles_rad[..n]);
        self.controller
            .update_into(t_s, self.dt_s, y, &mut self.demand);
        // The foils' hull inflow (only when a foil takes its induced angle from the motions;
        // a trim tab ignores it): the same outputs at the same instant, so what the
        // controller measured is reused and only the rest is read.
        if self.motion_inflow {
            let y = &self.measurement;
            self.inflow = FoilInflow {
                heave_vel_mps: again(
                    set,
                    SignalSet::HEAVE_VELOCITY,
                    y.heave_vel_mps,
                    m,
                    OUT_HEAVE_VEL,
                ),
                pitch_rad: again(set, SignalSet::PITCH, y.pitch_rad, m, OUT_PITCH),
                pitch_rate_rad_s: again(
                    set,
                    SignalSet::PITCH_RATE,
                    y.pitch_rate_rad_s,
                    m,
                    OUT_PITCH_RATE,
                ),
                orbital_w_mps: 0.0,
            };
        }
        let inflow = self.inflow;
        // Per actuator: the servo moves from t_k to t_{k+1} with this command held, and the
        // force uses its mean angle over the step. The twin after an actuator (same servo,
        // lift constants and channels, in the same state) given the same demand bits takes
        // its new state, mean angle and force: what its own update would give, bit for bit.
        // The sum keeps the actuator order.
        let (mut f3, mut f5) = (0.0, 0.0);
        let mut i = 0;
        while i < n {
            let d = self.demand.get(i);
            let j = i + 1;
            let pair =
                self.pair_next[i] && self.synced[j] && d.to_bits() == self.demand.get(j).to_bits();
            let mean = if pair {
                self.actuators.update_mean_pair(i, j, d, self.dt_s)
            } else {
                if self.pair_next[i] {
                    // The twins part for good (the loop does not check them again).
                    self.synced[j] = false;
                }
                self.actuators.update_mean_one(i, d, self.dt_s)
            };
            let c = &self.lift[i];
            let induced = match self.induced {
                FoilInduced::FromMotions => c.induced_angle(&inflow),
                FoilInduced::Channel => {
                    let w = self.orbital_channel[i];
                    if w != NO_CHANNEL {
                        self.orbital_w[i] = m.output(w);
                    }
                    match self.alpha_channel[i] {
                        NO_CHANNEL => 0.0,
                        ch => m.output(ch),
                    }
                }
            };
            let f = c.force(mean, induced, LiftMode::ControlAndNonlinear);
            self.angles_mean[i] = mean;
            self.forces[i] = f;
            f3 += f.force_n;
            f5 += f.moment_nm;
            if pair {
                self.angles_mean[j] = mean;
                self.forces[j] = f;
                f3 += f.force_n;
                f5 += f.moment_nm;
                i += 2;
            } else {
                i += 1;
            }
        }
        *u = [f3, f5];
    }

    fn outputs_used(&self) -> Vec<usize> {
        self.used.clone()
    }

    fn prepare(
        &mut self,
        stepper: &mut Integrator,
        detail: SampleDetail,
    ) -> Result<Vec<usize>, StepError> {
        let mut measured = self.controller.signals();
        if !self.accelerations {
            measured = measured.without(SignalSet::ACCELERATIONS);
        }
        self.measured = measured;
        // A controller sampling at every step has its signals tracked; a slower one gets
        // them evaluated on demand at its sample instants.
        let every_step = self
            .controller
            .sample_period_s()
            .is_none_or(|p| p < 1.5 * self.dt_s);
        let basic = [
            (SignalSet::HEAVE, OUT_HEAVE),
            (SignalSet::HEAVE_VELOCITY, OUT_HEAVE_VEL),
            (SignalSet::HEAVE_ACCELERATION, OUT_HEAVE_ACC),
            (SignalSet::PITCH, OUT_PITCH),
            (SignalSet::PITCH_RATE, OUT_PITCH_RATE),
            (SignalSet::PITCH_ACCELERATION, OUT_PITCH_ACC),
        ];
        let mut used: Vec<usize> = Vec::new();
        if every_step {
            used.extend(
                basic
                    .iter()
                    .filter(|(s, _)| measured.contains(*s))
                    .map(|&(_, o)| o),
            );
        }
        // The foils' induced angle: from the measured pitch, heave velocity and pitch rate
        // (tracked), unless a foil includes the orbital velocity: then one derived channel
        // per distinct foil position carries `−η5 + (w − η̇3 + x η̇5)/U` whole, its orbital
        // part from the stepper's own phasors (no second phasor bank). The choice depends
        // on the actuators only, not on the controller (zero gains must reproduce the
        // passive run bit for bit) nor on `detail`.
        let acts = self.actuators.actuators();
        let foils: Vec<usize> = (0..acts.len())
            .filter(|&i| matches!(acts[i].surface(), Surface::TFoil(_)))
            .collect();
        let any_orbital = self.orbital.iter().any(Option::is_some);
        let u = self.speed_mps;
        self.alpha_channel = [NO_CHANNEL; MAX_ACTUATORS];
        self.orbital_channel = [NO_CHANNEL; MAX_ACTUATORS];
        if foils.is_empty() || u < MIN_LIFT_SPEED_MPS || !any_orbital {
            self.induced = FoilInduced::FromMotions;
            if !foils.is_empty() {
                for o in [OUT_HEAVE_VEL, OUT_PITCH, OUT_PITCH_RATE] {
                    if !used.contains(&o) {
                        used.push(o);
                    }
                }
            }
        } else {
            self.induced = FoilInduced::Channel;
            // (x bits, orbital coefficients) → channel, shared by foils at the same place.
            let mut made: Vec<(u64, Vec<Complex64>, usize)> = Vec::new();
            for &i in &foils {
                let Surface::TFoil(f) = acts[i].surface() else {
                    continue;
                };
                let w: Vec<Complex64> = match &self.orbital[i] {
                    Some(ch) => (0..ch.len()).map(|k| ch.coefficient(k)).collect(),
                    None => Vec::new(),
                };
                let key = f.x_m.to_bits();
                let found = made
                    .iter()
                    .find(|(x, c, _)| *x == key && c == &w)
                    .map(|m| m.2);
                let ch = match found {
                    Some(c) => c,
                    None => {
                        // α_ind = −η5 + (w − η̇3 + x η̇5)/U (TFoil::induced_angle).
                        let wave: Vec<Complex64> = w.iter().map(|c| c / u).collect();
                        let c = stepper.add_channel(
                            &[
                                (OUT_PITCH, -1.0),
                                (OUT_HEAVE_VEL, -1.0 / u),
                                (OUT_PITCH_RATE, f.x_m / u),
                            ],
                            &wave,
                        )?;
                        made.push((key, w.clone(), c));
                        used.push(c);
                        c
                    }
                };
                self.alpha_channel[i] = ch;
                // The record's full lift needs the orbital velocity itself.
                if detail == SampleDetail::Full && !w.is_empty() {
                    self.orbital_channel[i] = stepper.add_channel(&[], &w)?;
                }
            }
        }
        self.used = used.clone();
        self.find_twins();
        Ok(used)
    }

    #[inline]
    fn fill_sample_motion(&self, s: &mut Sample) {
        let acts = self.actuators.actuators();
        self.ensure_actuator_slots(s);
        let now = self.sample_is_now(s);
        for (i, (a, out)) in acts.iter().zip(s.actuators.iter_mut()).enumerate() {
            let servo = a.servo();
            out.command_rad = servo.limits().bias_rad + self.demand.get(i);
            out.actual_rad = if now {
                self.measurement.actuator_angles_rad[i]
            } else {
                servo.angle_rad()
            };
            out.rate_rad_s = servo.rate_rad_s();
            out.at_angle_limit = servo.at_angle_limit();
            out.at_rate_limit = servo.at_rate_limit();
            // The applied effective angle of the step (deflection + induced angle): what
            // the loop computed the force from (a copy; the design evaluator's lift).
            out.alpha_eff_rad = self.forces[i].alpha_eff_rad;
        }
    }

    fn fill_sample(&self, s: &mut Sample) {
        let acts = self.actuators.actuators();
        // Command, actual angle, rate and flags as for a metrics sample; the rest below.
        self.fill_sample_motion(s);
        let waves = |ch: &WaveChannel| -> f64 {
            self.bank.as_ref().map_or(0.0, |b| {
                crate::waves::ramp_factor(self.t_s, self.ramp_s) * b.evaluate(ch)
            })
        };
        let with_waves = self.sample_waves;
        let now = self.sample_is_now(s);
        // Full lift for the record (the plant carries the linear part).
        // With the induced angles from derived channels the loop did not measure the
        // motions: take them from the sample (no feed-through on these outputs).
        let hull = match self.induced {
            FoilInduced::FromMotions => self.inflow,
            FoilInduced::Channel => FoilInflow {
                heave_vel_mps: s.heave_vel_mps,
                pitch_rad: s.pitch_rad,
                pitch_rate_rad_s: s.pitch_rate_rad_s,
                orbital_w_mps: 0.0,
            },
        };
        for (i, (a, out)) in acts.iter().zip(s.actuators.iter_mut()).enumerate() {
            let inflow = FoilInflow {
                orbital_w_mps: self.orbital_w[i],
                ..hull
            };
            // The force is the whole lift at the applied (step-mean) angle (the hook applied
            // only the control and stall part, the plant carries the linear part).
            let servo = a.servo();
            let delta = if now {
                self.angles_mean[i]
            } else {
                servo.angle_rad()
            };
            let full = a.force_at(delta, self.rho, self.speed_mps, &inflow, LiftMode::Full);
            let applied = self.forces[i];
            out.alpha_eff_rad = applied.alpha_eff_rad;
            out.force_n = full.force_n;
            out.moment_nm = full.moment_nm;
            out.wave_elevation_m = if with_waves {
                waves(&self.elevation[3 + i])
            } else {
                0.0
            };
        }
        let loops = self.controller.loops();
        if s.loops.len() != loops.len() {
            s.loops = loops.to_vec();
        } else {
            for (o, l) in s.loops.iter_mut().zip(loops) {
                copy_loop(o, l);
            }
        }
        if with_waves {
            s.wave_bow_m = waves(&self.elevation[0]);
            s.wave_cg_m = waves(&self.elevation[1]);
            s.wave_stern_m = waves(&self.elevation[2]);
        }
    }
}

/// Output `out` if `s` is in `set`, else 0.
#[inline(always)]
fn read_if(set: SignalSet, s: SignalSet, m: &Measure<'_>, out: usize) -> f64 {
    if set.contains(s) {
        m.output(out)
    } else {
        0.0
    }
}

/// `v` (already read) if `s` is in `set`, else output `out`.
#[inline(always)]
fn again(set: SignalSet, s: SignalSet, v: f64, m: &Measure<'_>, out: usize) -> f64 {
    if set.contains(s) {
        v
    } else {
        m.output(out)
    }
}

fn copy_loop(o: &mut LoopSample, l: &LoopSample) {
    if o.name != l.name {
        o.name.clone_from(&l.name);
    }
    if o.signal != l.signal {
        o.signal.clone_from(&l.signal);
    }
    o.measured = l.measured;
    o.error = l.error;
    o.p = l.p;
    o.i = l.i;
    o.d = l.d;
    o.output = l.output;
}

/// Two observers fed with the same samples (metrics and a log). Generic in both (default
/// `dyn Observer`), so a concrete observer's `record` is inlined.
pub struct Tee<'a, A: Observer + ?Sized = dyn Observer, B: Observer + ?Sized = dyn Observer> {
    /// First observer.
    pub first: &'a mut A,
    /// Second observer.
    pub second: &'a mut B,
}

impl<A: Observer + ?Sized, B: Observer + ?Sized> Observer for Tee<'_, A, B> {
    #[inline]
    fn record(&mut self, sample: &Sample) -> Result<(), ObserverError> {
        self.first.record(sample)?;
        self.second.record(sample)
    }
    fn detail(&self) -> SampleDetail {
        self.first.detail().max(self.second.detail())
    }
    fn finish(&mut self, failure: Option<&str>) -> Result<(), ObserverError> {
        let a = self.first.finish(failure);
        let b = self.second.finish(failure);
        a.and(b)
    }
}
