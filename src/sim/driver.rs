//! The simulation driver: one explicit fixed-step loop.
//!
//! Each step k (t_k = k h):
//!
//! 1. **measure**: plant outputs y_k at t_k (heave, pitch, rates, accelerations, points,
//!    radiation force) with the external force of the previous step in the D u feed-through;
//! 2. **controller → actuators → forces u**: the [`LoopHook`] receives (t_k, y_k) and writes
//!    the external force u_k = [heave N, pitch N·m] held over [t_k, t_{k+1}) — this is where the
//!    controller (sampled at its own rate) and the actuators (lag, rate and angle limits, foil
//!    and tab lift, wave orbital velocity at the foil) hook in; [`NoForces`] is the uncontrolled
//!    vessel;
//! 3. **record** (every `record_every` steps): a [`Sample`] goes to the [`Observer`], filled
//!    as far as [`Observer::detail`] asks ([`SampleDetail`]: step only, motions and actuator
//!    states for metrics, or everything for logs); the hook fills the actuator and loop parts;
//! 4. **step** the plant to t_{k+1} with u_k held (zero-order hold) and the waves integrated
//!    exactly (or by RK4);
//! 5. **divergence check**: a non-finite or exploding state stops the run with
//!    [`SimError::Diverged`] (time and state norm).

use super::sample::{Observer, ObserverError, Sample, SampleDetail};
use super::stepper::{ExactStepper, Rk4Stepper, StepError, Stepper, WaveComponent};
use crate::model::{
    Plant, OUT_HEAVE, OUT_HEAVE_ACC, OUT_HEAVE_VEL, OUT_PITCH, OUT_PITCH_ACC, OUT_PITCH_RATE,
    OUT_RAD_FORCE, OUT_RAD_MOMENT,
};
use crate::InvalidInput;
use num_complex::Complex64;

/// Integration method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Method {
    /// Matrix-exponential discretisation with exact per-component wave forcing (default).
    Exact,
    /// Classical RK4 (comparison).
    Rk4,
}

/// The pitch bound of scenario runs and design evaluations ([`SimConfig::max_pitch_rad`]):
/// 1 rad ≈ 57°.
pub const MAX_PITCH_RAD: f64 = 1.0;

/// Run settings of a [`Simulation`].
#[derive(Debug, Clone, PartialEq)]
pub struct SimConfig {
    /// Fixed step h \[s\].
    pub dt_s: f64,
    /// Duration \[s\] (rounded to whole steps).
    pub duration_s: f64,
    /// Integration method.
    pub method: Method,
    /// Excitation ramp duration \[s\] (0 = none; ~5 wave periods is usual).
    pub ramp_s: f64,
    /// Record a sample every this many steps (1 = every step; 0 = never, logging off).
    pub record_every: u64,
    /// Initial state (empty = rest; else one value per plant state).
    pub initial_state: Vec<f64>,
    /// A run diverges when the state norm exceeds this factor times the scale
    /// max(1, |x0| + Σ_i |X_i|) (Σ|X_i| bounds the steady wave response) (default 1e6).
    pub divergence_factor: f64,
    /// A run also stops when |pitch| exceeds this angle \[rad\], checked every 10 steps.
    /// Default `f64::INFINITY` (off), so linear-response studies may use any wave amplitude;
    /// scenario runs and design evaluations set [`MAX_PITCH_RAD`]: far beyond it a linear
    /// heave-pitch model means nothing, and a slowly unstable plant (growth rates of a few
    /// hundredths per second) could otherwise finish a run under the norm limit with absurd
    /// motions.
    pub max_pitch_rad: f64,
}

impl Default for SimConfig {
    fn default() -> Self {
        Self {
            dt_s: 0.01,
            duration_s: 60.0,
            method: Method::Exact,
            ramp_s: 0.0,
            record_every: 1,
            initial_state: vec![],
            divergence_factor: 1e6,
            max_pitch_rad: f64::INFINITY,
        }
    }
}

/// Errors of a simulation run.
#[derive(Debug, thiserror::Error)]
pub enum SimError {
    /// Invalid configuration.
    #[error(transparent)]
    Config(#[from] InvalidInput),
    /// The stepper refused the step.
    #[error(transparent)]
    Step(#[from] StepError),
    /// The state became non-finite or exploded.
    #[error("simulation diverged at t = {t_s} s: state norm {state_norm:e} (limit {limit:e})")]
    Diverged {
        /// Time of detection \[s\].
        t_s: f64,
        /// Norm of the state there.
        state_norm: f64,
        /// The divergence limit.
        limit: f64,
    },
    /// The pitch left the range a linear model can describe ([`SimConfig::max_pitch_rad`]).
    #[error(
        "simulation diverged at t = {t_s} s: pitch {pitch_deg:.1} deg beyond the linear model's \
         range (|pitch| <= {limit_deg:.1} deg)"
    )]
    PitchBeyondModel {
        /// Time of detection \[s\].
        t_s: f64,
        /// Pitch there, bow-down positive as in the plant \[deg\].
        pitch_deg: f64,
        /// The limit \[deg\].
        limit_deg: f64,
    },
    /// An observer failed.
    #[error(transparent)]
    Observer(#[from] ObserverError),
}

/// What a finished run reports.
#[derive(Debug, Clone, PartialEq)]
pub struct RunSummary {
    /// Steps taken.
    pub steps: u64,
    /// Final time \[s\].
    pub t_end_s: f64,
    /// Samples recorded.
    pub samples: u64,
}

/// Read access to the plant at t_k for a [`LoopHook`]: outputs are evaluated on demand, so a
/// controller that measures two signals pays for two (each costs one dot product over the
/// states and one over the wave components).
pub struct Measure<'a> {
    stepper: &'a Integrator,
    plant: &'a Plant,
    u_prev: [f64; 2],
}

impl Measure<'_> {
    /// Output `index` (see `Plant::output_names` and the `model::OUT_*` constants) with the
    /// previous step's external force in the feed-through (accelerations).
    #[inline(always)]
    pub fn output(&self, index: usize) -> f64 {
        self.stepper.output(index, &self.u_prev)
    }
    /// Output by name (`pitch_rate_rad_s`, `acc_z_bow_mps2`, ...); `None` if unknown.
    pub fn output_by_name(&self, name: &str) -> Option<f64> {
        self.plant.output_index(name).map(|i| self.output(i))
    }
    /// The full state at t_k.
    pub fn state(&self, x: &mut [f64]) {
        self.stepper.state(x)
    }
    /// The wave force and moment at t_k [N, N·m].
    pub fn wave_force(&self) -> [f64; 2] {
        self.stepper.wave_force()
    }
    /// The plant (names, points, matrices).
    pub fn plant(&self) -> &Plant {
        self.plant
    }
}

/// The hook where the controller and the actuators enter the loop (see the module docs).
pub trait LoopHook {
    /// Given the plant at t_k (outputs on demand through `m`), write the external force
    /// u_k = [heave N, pitch N·m (bow down)] held over [t_k, t_{k+1}): controller (at its own
    /// rate) → actuators (lag, limits) → foil/tab forces.
    fn forces(&mut self, t_s: f64, m: &Measure<'_>, u: &mut [f64; 2]);
    /// Fill the actuator and loop parts of a sample (default: nothing).
    fn fill_sample(&self, _sample: &mut Sample) {}
    /// Fill what a [`SampleDetail::Motion`] observer reads: per actuator the name, command,
    /// actual angle, rate and limit flags (default: [`LoopHook::fill_sample`]).
    fn fill_sample_motion(&self, sample: &mut Sample) {
        self.fill_sample(sample)
    }
    /// The plant outputs `forces` reads through [`Measure::output`] every step (the exact
    /// stepper then evaluates their wave parts together with its phasor advance; others stay
    /// available on demand at full cost). Default: the six motion outputs `OUT_HEAVE ..=
    /// OUT_PITCH_ACC`.
    fn outputs_used(&self) -> Vec<usize> {
        (OUT_HEAVE..=OUT_PITCH_ACC).collect()
    }
    /// Called once before the first step: the hook may add derived channels to the stepper
    /// ([`Stepper::add_channel`], e.g. one per T-foil position for its induced angle of
    /// attack) and returns the outputs `forces` reads every step (they are tracked, see
    /// [`LoopHook::outputs_used`]). `detail` is what the observer will be given. What a hook
    /// computes must not depend on `detail` (a logged run and an unlogged one are the same
    /// run); it may only skip work for records nobody reads. Default: `outputs_used`.
    fn prepare(
        &mut self,
        _stepper: &mut Integrator,
        _detail: SampleDetail,
    ) -> Result<Vec<usize>, StepError> {
        Ok(self.outputs_used())
    }
}

/// The outputs a [`SampleDetail::Metrics`] sample is built from (the rates stay 0).
const METRICS_OUTPUTS: [usize; 4] = [OUT_HEAVE, OUT_PITCH, OUT_HEAVE_ACC, OUT_PITCH_ACC];

/// The outputs a [`SampleDetail::HeavePitch`] sample is built from (rates and accelerations
/// stay 0).
const HEAVE_PITCH_OUTPUTS: [usize; 2] = [OUT_HEAVE, OUT_PITCH];

/// The outputs a [`SampleDetail::Motion`] sample is built from (every motion output).
const MOTION_OUTPUTS: [usize; 6] = [
    OUT_HEAVE,
    OUT_PITCH,
    OUT_HEAVE_VEL,
    OUT_PITCH_RATE,
    OUT_HEAVE_ACC,
    OUT_PITCH_ACC,
];

/// The outputs a [`SampleDetail::Full`] sample is built from: the motions and the radiation
/// force and moment.
const FULL_OUTPUTS: [usize; 8] = [
    OUT_HEAVE,
    OUT_PITCH,
    OUT_HEAVE_VEL,
    OUT_PITCH_RATE,
    OUT_HEAVE_ACC,
    OUT_PITCH_ACC,
    OUT_RAD_FORCE,
    OUT_RAD_MOMENT,
];

/// The plant outputs a sample of `detail` reads (besides what the hook reads), to be
/// tracked by the stepper (the first 8 distinct of the hook's and these are; an untracked
/// one is evaluated on demand, with the same bits but 2-17 operations per wave component
/// instead of a read).
fn motion_outputs(detail: SampleDetail) -> &'static [usize] {
    match detail {
        SampleDetail::Step => &[],
        SampleDetail::HeavePitch => &HEAVE_PITCH_OUTPUTS,
        SampleDetail::Metrics => &METRICS_OUTPUTS,
        SampleDetail::Motion => &MOTION_OUTPUTS,
        SampleDetail::Full => &FULL_OUTPUTS,
    }
}

/// The uncontrolled vessel: no external force.
#[derive(Debug, Default, Clone, Copy)]
pub struct NoForces;

impl LoopHook for NoForces {
    fn forces(&mut self, _t_s: f64, _m: &Measure<'_>, u: &mut [f64; 2]) {
        *u = [0.0, 0.0];
    }
    fn outputs_used(&self) -> Vec<usize> {
        Vec::new()
    }
}

/// The stepper of a run (enum dispatch: no virtual call per step).
#[derive(Debug, Clone)]
#[allow(clippy::large_enum_variant)] // one per simulation; boxing would add a load per call
pub enum Integrator {
    /// Exact discretisation.
    Exact(ExactStepper),
    /// RK4.
    Rk4(Rk4Stepper),
}

impl Stepper for Integrator {
    #[inline]
    fn step(&mut self, u: &[f64]) {
        match self {
            Integrator::Exact(s) => s.step(u),
            Integrator::Rk4(s) => s.step(u),
        }
    }
    #[inline]
    fn time_s(&self) -> f64 {
        match self {
            Integrator::Exact(s) => s.time_s(),
            Integrator::Rk4(s) => s.time_s(),
        }
    }
    fn step_index(&self) -> u64 {
        match self {
            Integrator::Exact(s) => s.step_index(),
            Integrator::Rk4(s) => s.step_index(),
        }
    }
    fn outputs(&self, u: &[f64], y: &mut [f64]) {
        match self {
            Integrator::Exact(s) => s.outputs(u, y),
            Integrator::Rk4(s) => s.outputs(u, y),
        }
    }
    #[inline(always)]
    fn output(&self, index: usize, u: &[f64]) -> f64 {
        match self {
            Integrator::Exact(s) => s.output(index, u),
            Integrator::Rk4(s) => s.output(index, u),
        }
    }
    fn state(&self, x: &mut [f64]) {
        match self {
            Integrator::Exact(s) => s.state(x),
            Integrator::Rk4(s) => s.state(x),
        }
    }
    fn wave_force(&self) -> [f64; 2] {
        match self {
            Integrator::Exact(s) => s.wave_force(),
            Integrator::Rk4(s) => s.wave_force(),
        }
    }
    #[inline]
    fn divergence_norm(&self) -> f64 {
        match self {
            Integrator::Exact(s) => s.divergence_norm(),
            Integrator::Rk4(s) => s.divergence_norm(),
        }
    }
    #[inline]
    fn diverged(&self, limit: f64) -> bool {
        match self {
            Integrator::Exact(s) => s.diverged(limit),
            Integrator::Rk4(s) => s.diverged(limit),
        }
    }
    fn track_outputs(&mut self, outputs: &[usize]) {
        match self {
            Integrator::Exact(s) => s.track_outputs(outputs),
            Integrator::Rk4(s) => s.track_outputs(outputs),
        }
    }
    fn add_channel(
        &mut self,
        weights: &[(usize, f64)],
        wave: &[Complex64],
    ) -> Result<usize, StepError> {
        match self {
            Integrator::Exact(s) => s.add_channel(weights, wave),
            Integrator::Rk4(s) => s.add_channel(weights, wave),
        }
    }
}

/// A fixed-step simulation of one plant in given waves.
#[derive(Debug, Clone)]
pub struct Simulation {
    plant: Plant,
    cfg: SimConfig,
    stepper: Integrator,
    n_steps: u64,
    limit: f64,
    y: Vec<f64>,
    /// x \[m\] of the plant's `bow`, `cg` and `stern` points (None: no such point).
    point_bow_x: Option<f64>,
    point_cg_x: Option<f64>,
    point_stern_x: Option<f64>,
}

impl Simulation {
    /// Build a run of `plant` in `waves` (plain components: signed ω_e, complex F3·a, F5·a,
    /// phase). Validates the configuration and refuses unstable steps.
    pub fn new(plant: Plant, waves: &[WaveComponent], cfg: SimConfig) -> Result<Self, SimError> {
        crate::error::positive("dt_s", cfg.dt_s)?;
        crate::error::positive("duration_s", cfg.duration_s)?;
        crate::error::in_range("ramp_s", cfg.ramp_s, 0.0, f64::MAX)?;
        crate::error::positive("divergence_factor", cfg.divergence_factor)?;
        if cfg.max_pitch_rad.is_nan() || cfg.max_pitch_rad <= 0.0 {
            return Err(
                InvalidInput::new("max_pitch_rad", cfg.max_pitch_rad, "> 0 (inf = off)").into(),
            );
        }
        if !cfg.initial_state.is_empty() && cfg.initial_state.len() != plant.n_states() {
            return Err(InvalidInput::new(
                "initial_state",
                format!("{} values", cfg.initial_state.len()),
                format!("empty or {} values (one per state)", plant.n_states()),
            )
            .into());
        }
        if cfg.initial_state.iter().any(|v| !v.is_finite()) {
            return Err(InvalidInput::new("initial_state", "non-finite", "finite numbers").into());
        }
        let stepper = match cfg.method {
            Method::Exact => Integrator::Exact(ExactStepper::new(
                &plant,
                cfg.dt_s,
                waves,
                cfg.ramp_s,
                &cfg.initial_state,
            )?),
            Method::Rk4 => Integrator::Rk4(Rk4Stepper::new(
                &plant,
                cfg.dt_s,
                waves,
                cfg.ramp_s,
                &cfg.initial_state,
            )?),
        };
        let bound = match &stepper {
            Integrator::Exact(s) => s.particular_bound(),
            Integrator::Rk4(_) => particular_bound(&plant, waves),
        };
        let scale = cfg.initial_state.iter().map(|v| v * v).sum::<f64>().sqrt() + bound;
        let limit = cfg.divergence_factor * scale.max(1.0);
        let n_steps = (cfg.duration_s / cfg.dt_s).round() as u64;
        let find = |name: &str| plant.points.iter().find(|p| p.name == name).map(|p| p.x_m);
        let (point_bow_x, point_cg_x, point_stern_x) = (find("bow"), find("cg"), find("stern"));
        let y = vec![0.0; plant.n_outputs()];
        Ok(Self {
            plant,
            cfg,
            stepper,
            n_steps,
            limit,
            y,
            point_bow_x,
            point_cg_x,
            point_stern_x,
        })
    }

    /// The plant.
    pub fn plant(&self) -> &Plant {
        &self.plant
    }

    /// The stepper (for custom loops).
    pub fn stepper(&self) -> &Integrator {
        &self.stepper
    }

    /// Number of steps of the run.
    pub fn n_steps(&self) -> u64 {
        self.n_steps
    }

    /// The uncontrolled run (no external force).
    pub fn run<O: Observer + ?Sized>(&mut self, observer: &mut O) -> Result<RunSummary, SimError> {
        self.run_with(&mut NoForces, observer)
    }

    /// Run with a controller/actuator hook (see the module docs for the order of a step).
    ///
    /// Generic in the hook and the observer, so that the loop is compiled for the concrete
    /// types a caller passes (a [`crate::sim::ClosedLoop`] and a
    /// [`crate::metrics::MetricsAccumulator`]: no virtual call per step, the hook and the
    /// observer inlined into the loop); `&mut dyn LoopHook` and `&mut dyn Observer` work too.
    pub fn run_with<H: LoopHook + ?Sized, O: Observer + ?Sized>(
        &mut self,
        hook: &mut H,
        observer: &mut O,
    ) -> Result<RunSummary, SimError> {
        let result = self.run_inner(hook, observer);
        let reason = result.as_ref().err().map(|e| e.to_string());
        observer.finish(reason.as_deref())?;
        result
    }

    fn run_inner<H: LoopHook + ?Sized, O: Observer + ?Sized>(
        &mut self,
        hook: &mut H,
        observer: &mut O,
    ) -> Result<RunSummary, SimError> {
        let mut u = [0.0f64; 2];
        let mut sample = Sample::default();
        let mut samples = 0u64;
        let every = self.cfg.record_every;
        let detail = if every > 0 {
            observer.detail()
        } else {
            SampleDetail::Step
        };
        let mut tracked = hook.prepare(&mut self.stepper, detail)?;
        tracked.extend(motion_outputs(detail));
        self.stepper.track_outputs(&tracked);
        let points = PointAccelerations {
            bow_x_m: self.point_bow_x,
            cg_x_m: self.point_cg_x,
            stern_x_m: self.point_stern_x,
        };
        // Steps until the next recorded one (a countdown: no division per step).
        let mut until_record = 0u64;
        // Steps until the next pitch check (after steps 9, 19, 29, ...).
        let mut until_pitch_check = 9u32;
        for k in 0..=self.n_steps {
            let record = every > 0 && until_record == 0;
            if every > 0 {
                until_record = if record { every - 1 } else { until_record - 1 };
            }
            let t = self.stepper.time_s();
            // Also at the final instant when it is recorded, so that its sample's actuator
            // angles, foil inflow and forces belong to t_N like its motions (they were those
            // of t_{N−1} before).
            if k < self.n_steps || record {
                let m = Measure {
                    stepper: &self.stepper,
                    plant: &self.plant,
                    u_prev: u,
                };
                hook.forces(t, &m, &mut u);
            }
            if record {
                // The motion outputs with the force now held (accelerations see it through
                // D u); the point outputs follow from rigid-body kinematics.
                sample.step = k;
                sample.t_s = t;
                match detail {
                    SampleDetail::Step => {}
                    SampleDetail::HeavePitch => {
                        sample.heave_m = self.stepper.output(OUT_HEAVE, &u);
                        sample.pitch_rad = self.stepper.output(OUT_PITCH, &u);
                        hook.fill_sample_motion(&mut sample);
                    }
                    SampleDetail::Metrics => {
                        sample.heave_m = self.stepper.output(OUT_HEAVE, &u);
                        sample.pitch_rad = self.stepper.output(OUT_PITCH, &u);
                        let heave_acc = self.stepper.output(OUT_HEAVE_ACC, &u);
                        let pitch_acc = self.stepper.output(OUT_PITCH_ACC, &u);
                        points.fill(&mut sample, heave_acc, pitch_acc);
                        hook.fill_sample_motion(&mut sample);
                    }
                    SampleDetail::Motion => {
                        for &j in &MOTION_OUTPUTS {
                            self.y[j] = self.stepper.output(j, &u);
                        }
                        self.fill_motion(&mut sample, k, t);
                        hook.fill_sample_motion(&mut sample);
                    }
                    SampleDetail::Full => {
                        for j in OUT_HEAVE..=OUT_RAD_MOMENT {
                            self.y[j] = self.stepper.output(j, &u);
                        }
                        self.fill(&mut sample, k, t);
                        hook.fill_sample(&mut sample);
                    }
                }
                observer.record(&sample)?;
                samples += 1;
            }
            if k == self.n_steps {
                break;
            }
            self.stepper.step(&u);
            if self.stepper.diverged(self.limit) {
                let nrm = self.stepper.divergence_norm();
                let mut x = vec![0.0; self.plant.n_states()];
                self.stepper.state(&mut x);
                let full = x.iter().map(|v| v * v).sum::<f64>().sqrt();
                return Err(SimError::Diverged {
                    t_s: self.stepper.time_s(),
                    state_norm: if full.is_finite() { full } else { nrm },
                    limit: self.limit,
                });
            }
            if until_pitch_check > 0 {
                until_pitch_check -= 1;
            } else {
                until_pitch_check = 9;
                let pitch = self.stepper.output(OUT_PITCH, &u);
                if pitch.is_nan() || pitch.abs() > self.cfg.max_pitch_rad {
                    return Err(SimError::PitchBeyondModel {
                        t_s: self.stepper.time_s(),
                        pitch_deg: pitch.to_degrees(),
                        limit_deg: self.cfg.max_pitch_rad.to_degrees(),
                    });
                }
            }
        }
        Ok(RunSummary {
            steps: self.n_steps,
            t_end_s: self.stepper.time_s(),
            samples,
        })
    }

    fn fill(&self, s: &mut Sample, k: u64, t: f64) {
        self.fill_motion(s, k, t);
        let y = &self.y;
        let wf = self.stepper.wave_force();
        s.wave_force_n = wf[0];
        s.wave_moment_nm = wf[1];
        s.radiation_force_n = y[OUT_RAD_FORCE];
        s.radiation_moment_nm = y[OUT_RAD_MOMENT];
    }

    #[inline]
    fn fill_motion(&self, s: &mut Sample, k: u64, t: f64) {
        let y = &self.y;
        s.step = k;
        s.t_s = t;
        s.heave_m = y[OUT_HEAVE];
        s.heave_vel_mps = y[OUT_HEAVE_VEL];
        s.pitch_rad = y[OUT_PITCH];
        s.pitch_rate_rad_s = y[OUT_PITCH_RATE];
        let points = PointAccelerations {
            bow_x_m: self.point_bow_x,
            cg_x_m: self.point_cg_x,
            stern_x_m: self.point_stern_x,
        };
        points.fill(s, y[OUT_HEAVE_ACC], y[OUT_PITCH_ACC]);
    }
}

/// The plant's `bow`, `cg` and `stern` points \[m\] (None: no such point), for the
/// rigid-body vertical accelerations of a sample.
#[derive(Debug, Clone, Copy)]
struct PointAccelerations {
    bow_x_m: Option<f64>,
    cg_x_m: Option<f64>,
    stern_x_m: Option<f64>,
}

impl PointAccelerations {
    /// The heave and pitch accelerations and the vertical accelerations `η̈3 − x η̈5` at
    /// the points (0 without the point; at the CG the heave acceleration without a `cg`
    /// point: the origin is the LCG).
    #[inline(always)]
    fn fill(&self, s: &mut Sample, heave_acc: f64, pitch_acc: f64) {
        let acc_at = |x: Option<f64>| x.map_or(0.0, |x| heave_acc - x * pitch_acc);
        s.heave_acc_mps2 = heave_acc;
        s.pitch_acc_rad_s2 = pitch_acc;
        s.accel_bow_mps2 = acc_at(self.bow_x_m);
        s.accel_cg_mps2 = if self.cg_x_m.is_some() {
            acc_at(self.cg_x_m)
        } else {
            heave_acc
        };
        s.accel_stern_mps2 = acc_at(self.stern_x_m);
    }
}

/// Σ_i |X_i| with X_i = (iω_i I − A)⁻¹ B q_i: a bound on the steady-state response amplitude.
pub fn particular_bound(plant: &Plant, waves: &[WaveComponent]) -> f64 {
    let n = plant.n_states();
    let ac = plant.a.map(|v| Complex64::new(-v, 0.0));
    let bc = plant.b.map(|v| Complex64::new(v, 0.0));
    let mut total = 0.0;
    for w in waves {
        let mut m = ac.clone();
        for j in 0..n {
            m[(j, j)] += Complex64::new(0.0, w.omega_e_rad_s);
        }
        let q = w.amplitudes();
        let rhs = &bc * nalgebra::DVector::from_vec(vec![q[0], q[1]]);
        if let Some(x) = m.lu().solve(&rhs) {
            let nx = x.iter().map(|v| v.norm_sqr()).sum::<f64>().sqrt();
            if nx.is_finite() {
                total += nx;
            }
        }
    }
    total
}
