//! # Controllers
//!
//! Ride-control laws: the [`Controller`] trait the simulation loop calls, the no-op
//! [`Passive`] controller, per-actuator [`Pid`] loops on a chosen measured signal, and the
//! [`Sampled`] wrapper that runs any controller at its own sample rate with a zero-order hold.
//! A controller maps a [`Measurement`] to an [`ActuatorDemand`]: the commanded angle of every
//! actuator as a **deviation from its bias**, in the actuator set's order (the servos add the
//! bias, lag, and rate and angle limits, see [`crate::actuators`]).
//!
//! $$ u_k = \mathrm{sat}\big(b + K_p e_k + I_k + D_k\big), \quad e_k = r - y_k $$
//!
//! ## Design choices
//!
//! - Signs: measurements use the crate's conventions (heave up, pitch **bow-down** positive,
//!   vertical motion at x: `s(x) = η3 − x η5`). Gains are SI: radians of actuator angle per SI
//!   unit of the signal (rad/m, rad/rad, rad/(rad/s) = s, ...).
//! - Several loops may drive the same actuator; their outputs add. Each loop's output limits
//!   default to the driven actuators' range about their bias (the tightest if several), so its
//!   anti-windup sees the real saturation.
//! - New controllers implement [`Controller`] and get a [`ControllerConfig`] variant; the
//!   simulation loop only holds a `Box<dyn Controller>`.
//!
//! ## References
//!
//! 1. K. J. Åström, T. Hägglund, *Advanced PID Control*, ISA (2006), ch. 3 (derivative filter,
//!    anti-windup by back-calculation and conditional integration, computer implementation).
//! 2. Q. Zhu, Y. Ma, "A design of T-foil and trim tab for fast catamaran based on NSGA-II",
//!    *J. Hydrodynamics* 32 (2020) (PID feedback of heave and pitch to the T-foil and tab).

mod pid;

pub use pid::{AntiWindup, Pid, PidLoopSpec};

use crate::actuators::{ActuatorInfo, MAX_ACTUATORS};
use crate::error::InvalidInput;
use crate::sim::LoopSample;

/// What the controller measures at one instant (internal conventions, SI).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Measurement {
    /// Time \[s\].
    pub t_s: f64,
    /// Heave η3 \[m\] (up positive).
    pub heave_m: f64,
    /// Heave velocity \[m/s\].
    pub heave_vel_mps: f64,
    /// Heave acceleration \[m/s²\].
    pub heave_acc_mps2: f64,
    /// Pitch η5 \[rad\] (bow down positive).
    pub pitch_rad: f64,
    /// Pitch rate \[rad/s\] (bow down positive).
    pub pitch_rate_rad_s: f64,
    /// Pitch acceleration \[rad/s²\] (bow down positive).
    pub pitch_acc_rad_s2: f64,
    /// Actual (absolute) actuator angles \[rad\], in the actuator set's order.
    pub actuator_angles_rad: [f64; MAX_ACTUATORS],
}

/// A measured signal a loop can feed back.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Signal {
    /// Heave η3 \[m\].
    Heave,
    /// Heave velocity \[m/s\].
    HeaveVelocity,
    /// Heave acceleration \[m/s²\].
    HeaveAcceleration,
    /// Pitch η5 \[rad\] (bow down positive).
    Pitch,
    /// Pitch rate \[rad/s\].
    PitchRate,
    /// Pitch acceleration \[rad/s²\].
    PitchAcceleration,
    /// Vertical displacement `η3 − x η5` at x \[m\].
    VerticalDisplacement {
        /// Position forward of the origin \[m\].
        x_m: f64,
    },
    /// Vertical velocity `η̇3 − x η̇5` at x \[m/s\].
    VerticalVelocity {
        /// Position forward of the origin \[m\].
        x_m: f64,
    },
    /// Vertical acceleration `η̈3 − x η̈5` at x \[m/s²\].
    VerticalAcceleration {
        /// Position forward of the origin \[m\].
        x_m: f64,
    },
}

/// A set of the six basic measured quantities (heave, heave velocity, heave acceleration,
/// pitch, pitch rate, pitch acceleration): what a controller reads from its [`Measurement`],
/// so the loop measures only those ([`Controller::signals`]; point signals read two each).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct SignalSet(u8);

impl SignalSet {
    /// Nothing.
    pub const NONE: Self = Self(0);
    /// Heave η3.
    pub const HEAVE: Self = Self(1);
    /// Heave velocity.
    pub const HEAVE_VELOCITY: Self = Self(2);
    /// Heave acceleration.
    pub const HEAVE_ACCELERATION: Self = Self(4);
    /// Pitch η5.
    pub const PITCH: Self = Self(8);
    /// Pitch rate.
    pub const PITCH_RATE: Self = Self(16);
    /// Pitch acceleration.
    pub const PITCH_ACCELERATION: Self = Self(32);
    /// The two accelerations.
    pub const ACCELERATIONS: Self = Self(4 | 32);
    /// All six.
    pub const ALL: Self = Self(63);

    /// The basic quantities `s` is formed from.
    pub fn of(s: Signal) -> Self {
        match s {
            Signal::Heave => Self::HEAVE,
            Signal::HeaveVelocity => Self::HEAVE_VELOCITY,
            Signal::HeaveAcceleration => Self::HEAVE_ACCELERATION,
            Signal::Pitch => Self::PITCH,
            Signal::PitchRate => Self::PITCH_RATE,
            Signal::PitchAcceleration => Self::PITCH_ACCELERATION,
            Signal::VerticalDisplacement { .. } => Self(Self::HEAVE.0 | Self::PITCH.0),
            Signal::VerticalVelocity { .. } => Self(Self::HEAVE_VELOCITY.0 | Self::PITCH_RATE.0),
            Signal::VerticalAcceleration { .. } => Self::ACCELERATIONS,
        }
    }

    /// Union.
    #[must_use]
    pub fn union(self, other: Self) -> Self {
        Self(self.0 | other.0)
    }

    /// This set without the members of `other`.
    #[must_use]
    pub fn without(self, other: Self) -> Self {
        Self(self.0 & !other.0)
    }

    /// True when every member of `other` is in this set.
    pub fn contains(self, other: Self) -> bool {
        self.0 & other.0 == other.0
    }

    /// True for the empty set.
    pub fn is_empty(self) -> bool {
        self.0 == 0
    }
}

/// Signal names accepted in files (`vertical_*` need `x_m`).
pub const SIGNAL_NAMES: &str = "heave, heave_velocity, heave_acceleration, pitch, pitch_rate, \
     pitch_acceleration, vertical_displacement, vertical_velocity, vertical_acceleration";

impl Signal {
    /// Parse a file name (`"pitch_rate"`) with the optional position for point signals.
    pub fn parse(name: &str, x_m: Option<f64>) -> Result<Self, InvalidInput> {
        let point = |x: Option<f64>| -> Result<f64, InvalidInput> {
            match x {
                Some(x) => crate::error::finite("x_m", x),
                None => Err(InvalidInput::new(
                    "x_m",
                    "missing",
                    format!("the sensor position [m] for signal `{name}`"),
                )),
            }
        };
        let s = match name {
            "heave" => Self::Heave,
            "heave_velocity" => Self::HeaveVelocity,
            "heave_acceleration" => Self::HeaveAcceleration,
            "pitch" => Self::Pitch,
            "pitch_rate" => Self::PitchRate,
            "pitch_acceleration" => Self::PitchAcceleration,
            "vertical_displacement" => Self::VerticalDisplacement { x_m: point(x_m)? },
            "vertical_velocity" => Self::VerticalVelocity { x_m: point(x_m)? },
            "vertical_acceleration" => Self::VerticalAcceleration { x_m: point(x_m)? },
            _ => {
                return Err(InvalidInput::new(
                    "signal",
                    format!("\"{name}\""),
                    format!("one of: {SIGNAL_NAMES}"),
                ))
            }
        };
        if x_m.is_some() && !s.is_point() {
            return Err(InvalidInput::new(
                "x_m",
                x_m.unwrap_or_default(),
                format!("no x_m for signal `{name}` (only vertical_* signals take one)"),
            ));
        }
        Ok(s)
    }

    fn is_point(self) -> bool {
        matches!(
            self,
            Self::VerticalDisplacement { .. }
                | Self::VerticalVelocity { .. }
                | Self::VerticalAcceleration { .. }
        )
    }

    /// Name for logs (`pitch_rate`, `vertical_velocity@x=1.2m`).
    pub fn name(self) -> String {
        match self {
            Self::Heave => "heave".into(),
            Self::HeaveVelocity => "heave_velocity".into(),
            Self::HeaveAcceleration => "heave_acceleration".into(),
            Self::Pitch => "pitch".into(),
            Self::PitchRate => "pitch_rate".into(),
            Self::PitchAcceleration => "pitch_acceleration".into(),
            Self::VerticalDisplacement { x_m } => format!("vertical_displacement@x={x_m}m"),
            Self::VerticalVelocity { x_m } => format!("vertical_velocity@x={x_m}m"),
            Self::VerticalAcceleration { x_m } => format!("vertical_acceleration@x={x_m}m"),
        }
    }
}

impl Measurement {
    /// Value of a signal (SI units).
    #[inline]
    pub fn signal(&self, s: Signal) -> f64 {
        match s {
            Signal::Heave => self.heave_m,
            Signal::HeaveVelocity => self.heave_vel_mps,
            Signal::HeaveAcceleration => self.heave_acc_mps2,
            Signal::Pitch => self.pitch_rad,
            Signal::PitchRate => self.pitch_rate_rad_s,
            Signal::PitchAcceleration => self.pitch_acc_rad_s2,
            Signal::VerticalDisplacement { x_m } => self.heave_m - x_m * self.pitch_rad,
            Signal::VerticalVelocity { x_m } => self.heave_vel_mps - x_m * self.pitch_rate_rad_s,
            Signal::VerticalAcceleration { x_m } => {
                self.heave_acc_mps2 - x_m * self.pitch_acc_rad_s2
            }
        }
    }
}

/// Commanded angles of every actuator \[rad\], as deviations from each actuator's bias, in the
/// actuator set's order (fixed capacity, no allocation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ActuatorDemand {
    angles_rad: [f64; MAX_ACTUATORS],
    len: usize,
}

impl ActuatorDemand {
    /// Zero demand (every actuator at its bias) for `n` actuators (at most [`MAX_ACTUATORS`]).
    pub fn zeros(n: usize) -> Self {
        Self {
            angles_rad: [0.0; MAX_ACTUATORS],
            len: n.min(MAX_ACTUATORS),
        }
    }

    /// The demands, one per actuator.
    #[inline]
    pub fn as_slice(&self) -> &[f64] {
        &self.angles_rad[..self.len]
    }

    /// Number of actuators.
    pub fn len(&self) -> usize {
        self.len
    }

    /// True for a demand over no actuators.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Demand of actuator i (0 beyond the end).
    #[inline]
    pub fn get(&self, i: usize) -> f64 {
        if i < self.len {
            self.angles_rad[i]
        } else {
            0.0
        }
    }

    /// Set the demand of actuator i (ignored beyond the end).
    #[inline]
    pub fn set(&mut self, i: usize, v: f64) {
        if i < self.len {
            self.angles_rad[i] = v;
        }
    }

    /// Add to the demand of actuator i (ignored beyond the end).
    #[inline]
    pub fn add(&mut self, i: usize, v: f64) {
        if i < self.len {
            self.angles_rad[i] += v;
        }
    }
}

/// Discrete-time ride controller. `update` is called with the time `t` \[s\], the time since its
/// previous call `dt` \[s\] and the current measurement; it cannot fail (configurations are
/// validated when the controller is built).
pub trait Controller: Send {
    /// Name (logs).
    fn name(&self) -> &str;
    /// One sample: the demand to hold until the next call.
    fn update(&mut self, t: f64, dt: f64, y: &Measurement) -> ActuatorDemand;
    /// [`Controller::update`] writing the demand into `out` instead of returning it (what the
    /// simulation loop calls: the demand stays in one place, no copies per step). `out` holds
    /// the demand of the previous call (as the loop passes it back every step). Default:
    /// `*out = self.update(t, dt, y)`; an override must give the same values.
    #[inline]
    fn update_into(&mut self, t: f64, dt: f64, y: &Measurement, out: &mut ActuatorDemand) {
        *out = self.update(t, dt, y);
    }
    /// [`Controller::update_into`] that also writes the demand to `copy` (what a wrapper
    /// holding the demand calls: an override writes both from the values it formed, where
    /// reading `out` back right after it was stored entry by entry stalls the load on the
    /// pending narrower stores). Default: `update_into`, then `*copy = *out`; an override
    /// must give the same values.
    #[inline]
    fn update_into_copy(
        &mut self,
        t: f64,
        dt: f64,
        y: &Measurement,
        out: &mut ActuatorDemand,
        copy: &mut ActuatorDemand,
    ) {
        self.update_into(t, dt, y, out);
        *copy = *out;
    }
    /// Forget all internal state (integrators, filters, hold).
    fn reset(&mut self);
    /// Per-loop internals of the last sample, for logging (empty if the controller has none).
    fn loops(&self) -> &[LoopSample] {
        &[]
    }
    /// The measured quantities `update` reads (the loop fills only these in the
    /// [`Measurement`], the others hold 0). Default: all six.
    fn signals(&self) -> SignalSet {
        SignalSet::ALL
    }
    /// False when an `update` at time `t` would not read its measurement (a sampled
    /// controller between its samples: it returns the held demand), so the loop may skip
    /// measuring. Default: always true.
    fn reads_measurement_at(&self, _t: f64) -> bool {
        true
    }
    /// The controller's own sample period \[s\] when it samples less often than it is called
    /// (None: it reads the measurement at every call). Lets the loop decide whether to
    /// evaluate the measured signals with every plant step or on demand.
    fn sample_period_s(&self) -> Option<f64> {
        None
    }
    /// Change the constants of loop `index` during a run (gains, set-point, bias, filter,
    /// anti-windup, output limits; see [`Pid::retune_loop`]), acting from the next sample.
    /// Default: refused (a controller without loops).
    fn retune_loop(&mut self, index: usize, _spec: &PidLoopSpec) -> Result<(), InvalidInput> {
        Err(InvalidInput::new(
            "loops",
            index,
            format!("a loop of a PID controller (`{}` has none)", self.name()),
        ))
    }
    /// The loops' current constants (empty if the controller has no loops).
    fn loop_specs(&self) -> &[PidLoopSpec] {
        &[]
    }
}

/// The no-op controller: every actuator held at its bias.
#[derive(Debug, Clone, PartialEq)]
pub struct Passive {
    n_actuators: usize,
}

impl Passive {
    /// A passive controller for `n_actuators` actuators.
    pub fn new(n_actuators: usize) -> Self {
        Self { n_actuators }
    }
}

impl Controller for Passive {
    fn name(&self) -> &str {
        "passive"
    }
    fn signals(&self) -> SignalSet {
        SignalSet::NONE
    }
    fn update(&mut self, _t: f64, _dt: f64, _y: &Measurement) -> ActuatorDemand {
        ActuatorDemand::zeros(self.n_actuators)
    }
    fn reset(&mut self) {}
}

/// Runs an inner controller at its own sample period T_s with a zero-order hold.
///
/// The simulation calls [`Controller::update`] every step. The inner controller is sampled at
/// the first step with `t ≥ k T_s` (k = 0, 1, ...; a tolerance of 1e-9 T_s absorbs rounding of
/// `n dt`), receives the true time since its previous sample as its `dt`, and its demand is
/// held in between. With T_s a multiple of the simulation step, samples fall exactly every
/// `T_s/dt` steps (test `zero_order_hold_samples_at_its_own_rate`).
///
/// Generic in the inner controller (default `dyn Controller`): the configured PID is held as
/// `Sampled<Pid>`, so its update is a static, inlined call.
pub struct Sampled<C: Controller + ?Sized = dyn Controller> {
    period_s: f64,
    next_k: u64,
    /// `next_k T_s` (the due test's right side, formed when `next_k` changes).
    next_t_s: f64,
    /// `1e-9 T_s` (the due test's tolerance).
    tol_s: f64,
    /// T_s within [1e-200, 1e200]: `m T_s` is then a normal number for every index
    /// 1 ≤ m < 2^53 (the bound the division-free next index needs).
    plain_period: bool,
    last_t: Option<f64>,
    held: ActuatorDemand,
    samples: u64,
    inner: Box<C>,
}

impl<C: Controller + ?Sized> Sampled<C> {
    /// Wrap `inner` with sample period `period_s` \[s\] (> 0) for `n_actuators` actuators.
    pub fn new(inner: Box<C>, period_s: f64, n_actuators: usize) -> Result<Self, InvalidInput> {
        let period_s = crate::error::positive("sample_period_s", period_s)?;
        Ok(Self {
            inner,
            period_s,
            next_k: 0,
            next_t_s: 0.0,
            tol_s: 1e-9 * period_s,
            plain_period: (1e-200..=1e200).contains(&period_s),
            last_t: None,
            held: ActuatorDemand::zeros(n_actuators),
            samples: 0,
        })
    }

    /// Number of inner samples taken so far.
    pub fn samples_taken(&self) -> u64 {
        self.samples
    }

    /// Sample period \[s\].
    pub fn period_s(&self) -> f64 {
        self.period_s
    }

    /// True when an update at `t` takes a new inner sample.
    #[inline]
    fn due(&self, t: f64) -> bool {
        // t + 1e-9 T_s >= next_k T_s, both sides formed as they always were.
        t + self.tol_s >= self.next_t_s
    }

    #[inline]
    fn set_next_k(&mut self, k: u64) {
        self.next_k = k;
        self.next_t_s = k as f64 * self.period_s;
    }

    /// After a sample at `t`: the next index `max(floor(x/T_s) + 1, next_k + 1)` with
    /// `x = t + 1e-9 T_s`, the next sample instant strictly after t.
    ///
    /// Usually that is `m = next_k + 1`, and a comparison shows it without the division:
    /// with m < 2^53 and T_s plain, `fl(m T_s)` and `fl(fl(m T_s) c)` (c = 1 − 2^−40) carry a
    /// relative rounding error ≤ 2^−53 each, so `x < fl(fl(m T_s) c)` gives
    /// `x/T_s < m (1 − 2^−41)`, at least 2^11 units in the last place of m below m; so
    /// `fl(x/T_s) < m` and the formula's floor is ≤ m − 1 (a negative x, −∞ included, gives
    /// 0 in the cast, and `max` then m). NaN and +∞ fail the comparison and take the
    /// division (test `sampled_next_index_is_the_documented_formula_for_extreme_periods_and_times`
    /// in `tests/control_quiet.rs`, which also fails for c = 1).
    /// `fl(m T_s)` is then the due test's `m as f64 · T_s` (m exact as a float).
    #[inline]
    fn advance_after(&mut self, t: f64) {
        const C: f64 = 1.0 - 1.0 / (1u64 << 40) as f64;
        const EXACT: f64 = (1u64 << 53) as f64;
        let x = t + self.tol_s;
        // Exact below 2^53; from there on the test below fails whatever the rounding.
        let m_f = (self.next_k + 1) as f64;
        let mt = m_f * self.period_s;
        if self.plain_period && m_f < EXACT && x < mt * C {
            self.next_k += 1;
            self.next_t_s = mt;
        } else {
            // The float-to-integer cast truncates and saturates (NaN and negatives give 0),
            // which for every quotient is `floor() as u64` without a call to `floor`.
            let k = (x / self.period_s) as u64 + 1;
            self.set_next_k(k.max(self.next_k + 1));
        }
    }
}

impl<C: Controller + ?Sized> Controller for Sampled<C> {
    fn name(&self) -> &str {
        self.inner.name()
    }

    fn update(&mut self, t: f64, dt: f64, y: &Measurement) -> ActuatorDemand {
        let mut out = self.held;
        self.update_into(t, dt, y, &mut out);
        out
    }

    #[inline]
    fn update_into(&mut self, t: f64, _dt: f64, y: &Measurement, out: &mut ActuatorDemand) {
        if self.due(t) {
            let h = match self.last_t {
                Some(last) => t - last,
                None => self.period_s,
            };
            // The demand goes to `out` (what the loop reads next) and to the hold, both
            // written from the inner controller's values.
            self.inner.update_into_copy(t, h, y, out, &mut self.held);
            self.last_t = Some(t);
            self.samples += 1;
            self.advance_after(t);
        } else {
            *out = self.held;
        }
    }

    fn reset(&mut self) {
        self.inner.reset();
        self.set_next_k(0);
        self.last_t = None;
        self.held = ActuatorDemand::zeros(self.held.len());
        self.samples = 0;
    }

    fn loops(&self) -> &[LoopSample] {
        self.inner.loops()
    }

    fn signals(&self) -> SignalSet {
        self.inner.signals()
    }

    #[inline]
    fn reads_measurement_at(&self, t: f64) -> bool {
        self.due(t) && self.inner.reads_measurement_at(t)
    }

    fn sample_period_s(&self) -> Option<f64> {
        Some(
            self.inner
                .sample_period_s()
                .map_or(self.period_s, |p| p.max(self.period_s)),
        )
    }

    /// Retunes the inner controller: the change acts at its next sample.
    fn retune_loop(&mut self, index: usize, spec: &PidLoopSpec) -> Result<(), InvalidInput> {
        self.inner.retune_loop(index, spec)
    }

    fn loop_specs(&self) -> &[PidLoopSpec] {
        self.inner.loop_specs()
    }
}

fn default_derivative_filter_s() -> f64 {
    0.05
}

/// Anti-windup choice in files.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AntiWindupConfig {
    /// Conditional integration (default).
    #[default]
    Clamping,
    /// Back-calculation (needs `tracking_time_s`).
    BackCalculation,
    /// None.
    None,
}

/// One PID loop in a scenario file.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PidLoopConfig {
    /// Loop name (default: the first actuator's name).
    #[serde(default)]
    pub name: Option<String>,
    /// Names of the driven actuators (`["tfoil_port", "tfoil_stbd"]`).
    pub actuators: Vec<String>,
    /// Measured signal (one of [`SIGNAL_NAMES`]).
    pub signal: String,
    /// Sensor position for `vertical_*` signals \[m forward of the LCG\].
    #[serde(default)]
    pub x_m: Option<f64>,
    /// Set-point (SI unit of the signal; default 0).
    #[serde(default)]
    pub setpoint: f64,
    /// Proportional gain \[rad per SI unit of the signal\].
    #[serde(default)]
    pub kp: f64,
    /// Integral gain \[rad per SI unit · s\].
    #[serde(default)]
    pub ki: f64,
    /// Derivative gain \[rad per SI unit / s\].
    #[serde(default)]
    pub kd: f64,
    /// Derivative filter time constant \[s\] (default 0.05: cuts the derivative above
    /// ~20 rad/s, well above the encounter band).
    #[serde(default = "default_derivative_filter_s")]
    pub derivative_filter_s: f64,
    /// Anti-windup (`clamping` default, `back_calculation`, `none`).
    #[serde(default)]
    pub anti_windup: AntiWindupConfig,
    /// Tracking time for back-calculation \[s\].
    #[serde(default)]
    pub tracking_time_s: Option<f64>,
    /// Output offset \[deg\] (default 0).
    #[serde(default)]
    pub bias_deg: f64,
    /// Lower output limit \[deg\] (default: the actuators' range below their bias).
    #[serde(default)]
    pub output_min_deg: Option<f64>,
    /// Upper output limit \[deg\] (default: the actuators' range above their bias).
    #[serde(default)]
    pub output_max_deg: Option<f64>,
}

/// Controller as written in a scenario file: `{"type": "passive"}` or
/// `{"type": "pid", "sample_rate_hz": 50, "loops": [...]}`.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum ControllerConfig {
    /// No control: actuators at their bias.
    Passive {},
    /// PID loops.
    Pid {
        /// Controller sample rate \[Hz\] (default: every simulation step).
        #[serde(default)]
        sample_rate_hz: Option<f64>,
        /// The loops.
        loops: Vec<PidLoopConfig>,
    },
}

impl ControllerConfig {
    /// Build the controller for the given actuators. Error paths are relative to the
    /// controller object (`loops[0].signal`).
    pub fn build(&self, actuators: &[ActuatorInfo]) -> Result<Box<dyn Controller>, InvalidInput> {
        let n = actuators.len();
        match self {
            Self::Passive {} => Ok(Box::new(Passive::new(n))),
            Self::Pid { sample_rate_hz, .. } => {
                let specs = self.pid_specs(actuators)?;
                let pid = Pid::new("pid", specs, n)?;
                match sample_rate_hz {
                    None => Ok(Box::new(pid)),
                    Some(f) => {
                        let f = crate::limits::SAMPLE_RATE_HZ.check("sample_rate_hz", *f)?;
                        Ok(Box::new(Sampled::new(Box::new(pid), 1.0 / f, n)?))
                    }
                }
            }
        }
    }
}

impl ControllerConfig {
    /// The validated loop specifications of a PID configuration for the given actuators
    /// (what [`ControllerConfig::build`] builds its [`Pid`] from; error paths
    /// `loops[i].<field>`); empty for a passive controller.
    pub fn pid_specs(&self, actuators: &[ActuatorInfo]) -> Result<Vec<PidLoopSpec>, InvalidInput> {
        match self {
            Self::Passive {} => Ok(Vec::new()),
            Self::Pid { loops, .. } => {
                if loops.is_empty() {
                    return Err(InvalidInput::new("loops", "[]", "at least one loop"));
                }
                loops
                    .iter()
                    .enumerate()
                    .map(|(i, l)| {
                        loop_spec(l, actuators).map_err(|e| e.within(&format!("loops[{i}]")))
                    })
                    .collect()
            }
        }
    }
}

fn loop_spec(l: &PidLoopConfig, actuators: &[ActuatorInfo]) -> Result<PidLoopSpec, InvalidInput> {
    let signal = Signal::parse(&l.signal, l.x_m)?;
    if l.actuators.is_empty() {
        return Err(InvalidInput::new(
            "actuators",
            "[]",
            "at least one actuator name",
        ));
    }
    let names: Vec<&str> = actuators.iter().map(|a| a.name.as_str()).collect();
    let mut targets = Vec::with_capacity(l.actuators.len());
    for (j, name) in l.actuators.iter().enumerate() {
        let field = format!("actuators[{j}]");
        let Some(k) = names.iter().position(|n| n == name) else {
            let expected = if names.is_empty() {
                "an existing actuator (the scenario defines none)".to_string()
            } else {
                format!("one of: {}", names.join(", "))
            };
            return Err(InvalidInput::new(field, format!("\"{name}\""), expected));
        };
        if targets.contains(&k) {
            return Err(InvalidInput::new(
                field,
                format!("\"{name}\""),
                "each actuator once per loop",
            ));
        }
        targets.push(k);
    }
    // Default output limits: the tightest actuator range about its bias.
    let lo = targets
        .iter()
        .map(|&k| actuators[k].limits.min_rad - actuators[k].limits.bias_rad)
        .fold(f64::NEG_INFINITY, f64::max);
    let hi = targets
        .iter()
        .map(|&k| actuators[k].limits.max_rad - actuators[k].limits.bias_rad)
        .fold(f64::INFINITY, f64::min);
    let out_min = match l.output_min_deg {
        Some(v) => crate::error::finite("output_min_deg", v)?.to_radians(),
        None => lo,
    };
    let out_max = match l.output_max_deg {
        Some(v) => crate::error::finite("output_max_deg", v)?.to_radians(),
        None => hi,
    };
    let anti_windup = match (l.anti_windup, l.tracking_time_s) {
        (AntiWindupConfig::Clamping, None) => AntiWindup::Clamping,
        (AntiWindupConfig::None, None) => AntiWindup::None,
        (AntiWindupConfig::BackCalculation, Some(tt)) => AntiWindup::BackCalculation {
            tracking_time_s: crate::error::positive("tracking_time_s", tt)?,
        },
        (AntiWindupConfig::BackCalculation, None) => {
            return Err(InvalidInput::new(
                "tracking_time_s",
                "missing",
                "a tracking time [s] > 0 with anti_windup = back_calculation",
            ))
        }
        (_, Some(tt)) => {
            return Err(InvalidInput::new(
                "tracking_time_s",
                tt,
                "no tracking time unless anti_windup = back_calculation",
            ))
        }
    };
    let spec = PidLoopSpec {
        name: l.name.clone().unwrap_or_else(|| l.actuators[0].clone()),
        signal,
        targets,
        setpoint: l.setpoint,
        kp: l.kp,
        ki: l.ki,
        kd: l.kd,
        derivative_filter_s: l.derivative_filter_s,
        anti_windup,
        bias_rad: l.bias_deg.to_radians(),
        output_min_rad: out_min,
        output_max_rad: out_max,
    };
    // Reuse Pid's checks with paths relative to this loop.
    Pid::new("check", vec![spec.clone()], actuators.len()).map_err(|mut e| {
        e.field = e.field.trim_start_matches("loops[0].").to_string();
        e
    })?;
    Ok(spec)
}
