//! One simulated instant, as seen by observers.

/// State of one actuator at a sample instant.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ActuatorSample {
    /// Actuator name (`tfoil_port`, `trimtab_stbd`, ...).
    pub name: String,
    /// Commanded angle from the controller \[rad\] (before lag and limits).
    pub command_rad: f64,
    /// Actual (achieved) angle \[rad\].
    pub actual_rad: f64,
    /// Actual angular rate [rad/s].
    pub rate_rad_s: f64,
    /// True while the angle sits at its limit.
    pub at_angle_limit: bool,
    /// True while the rate limit is active.
    pub at_rate_limit: bool,
    /// Effective angle of attack of the lifting surface \[rad\].
    pub alpha_eff_rad: f64,
    /// Vertical force of the actuator on the hull \[N\] (up positive).
    pub force_n: f64,
    /// Pitch moment of the actuator about the origin [N·m] (bow-down positive).
    pub moment_nm: f64,
    /// Wave elevation at the actuator \[m\].
    pub wave_elevation_m: f64,
}

/// State of one control loop at a sample instant.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct LoopSample {
    /// Loop name (normally the actuator it drives).
    pub name: String,
    /// Name of the measured signal (`heave`, `pitch_rate`, ...).
    pub signal: String,
    /// Measured value (SI units of the signal).
    pub measured: f64,
    /// Set-point minus measurement.
    pub error: f64,
    /// Proportional term of the output \[rad\].
    pub p: f64,
    /// Integral term \[rad\].
    pub i: f64,
    /// Derivative term \[rad\].
    pub d: f64,
    /// Controller output (commanded angle) \[rad\].
    pub output: f64,
}

/// Everything recorded at one step. Internal units: SI, radians, pitch **bow-down positive**
/// (observers convert to bow-up for display).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Sample {
    /// Step index (0 at t = 0).
    pub step: u64,
    /// Simulated time \[s\].
    pub t_s: f64,
    /// Heave η3 \[m\], up positive.
    pub heave_m: f64,
    /// Heave velocity [m/s].
    pub heave_vel_mps: f64,
    /// Heave acceleration [m/s²].
    pub heave_acc_mps2: f64,
    /// Pitch η5 \[rad\], bow-down positive.
    pub pitch_rad: f64,
    /// Pitch rate [rad/s], bow-down positive.
    pub pitch_rate_rad_s: f64,
    /// Pitch acceleration [rad/s²], bow-down positive.
    pub pitch_acc_rad_s2: f64,
    /// Vertical acceleration at the bow reference point [m/s²].
    pub accel_bow_mps2: f64,
    /// Vertical acceleration at the CG [m/s²].
    pub accel_cg_mps2: f64,
    /// Vertical acceleration at the stern reference point [m/s²].
    pub accel_stern_mps2: f64,
    /// Wave elevation at the bow reference point \[m\].
    pub wave_bow_m: f64,
    /// Wave elevation at the CG \[m\].
    pub wave_cg_m: f64,
    /// Wave elevation at the stern reference point \[m\].
    pub wave_stern_m: f64,
    /// Wave heave force on the hull \[N\].
    pub wave_force_n: f64,
    /// Wave pitch moment on the hull [N·m] (bow-down positive).
    pub wave_moment_nm: f64,
    /// Radiation (memory) heave force \[N\].
    pub radiation_force_n: f64,
    /// Radiation (memory) pitch moment [N·m].
    pub radiation_moment_nm: f64,
    /// Per-actuator state.
    pub actuators: Vec<ActuatorSample>,
    /// Per-loop controller state.
    pub loops: Vec<LoopSample>,
}

/// Error an observer may raise (e.g. a failed write); it stops the simulation.
#[derive(Debug, thiserror::Error)]
#[error("observer `{observer}` failed: {message}")]
pub struct ObserverError {
    /// Observer name.
    pub observer: String,
    /// What went wrong.
    pub message: String,
}

/// How much of a [`Sample`] an observer reads; the driver fills only that much (the rest keeps
/// its default value), so a metrics-only run does not pay for the full record.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum SampleDetail {
    /// Nothing but `step` and `t_s`.
    Step,
    /// Heave and pitch only (every rate and acceleration left 0), and per actuator the name,
    /// command, actual angle, rate, limit flags and applied effective angle of attack: what a design evaluation whose objectives
    /// are heave and pitch reads (two plant outputs per step; the values are bitwise those of
    /// the richer levels).
    HeavePitch,
    /// Heave, pitch, their accelerations and the vertical accelerations at bow, CG and
    /// stern (not the rates), and per actuator the name, command, actual angle, rate, limit
    /// flags and effective angle: what [`crate::metrics::MetricsAccumulator`] reads (four plant outputs per
    /// step instead of six).
    Metrics,
    /// Also the motions (heave, pitch, their rates and accelerations, the accelerations at
    /// bow, CG and stern) and per actuator the name, command, actual angle, rate, limit
    /// flags and effective angle.
    Motion,
    /// Everything (logs, tests).
    Full,
}

/// Receives samples from a running simulation.
pub trait Observer {
    /// Record one sample.
    fn record(&mut self, sample: &Sample) -> Result<(), ObserverError>;
    /// The part of the sample this observer reads (default: all of it).
    fn detail(&self) -> SampleDetail {
        SampleDetail::Full
    }
    /// Called once after the last sample (also after a failed run, with the reason).
    fn finish(&mut self, _failure: Option<&str>) -> Result<(), ObserverError> {
        Ok(())
    }
}

/// Observer that discards everything.
#[derive(Debug, Default, Clone, Copy)]
pub struct NullObserver;

impl Observer for NullObserver {
    fn record(&mut self, _sample: &Sample) -> Result<(), ObserverError> {
        Ok(())
    }
    fn detail(&self) -> SampleDetail {
        SampleDetail::Step
    }
}

/// Observer that keeps every sample in memory (tests, small runs).
#[derive(Debug, Default, Clone)]
pub struct VecObserver {
    /// The recorded samples.
    pub samples: Vec<Sample>,
    /// Failure reason passed to `finish`, if any.
    pub failure: Option<String>,
}

impl Observer for VecObserver {
    fn record(&mut self, sample: &Sample) -> Result<(), ObserverError> {
        self.samples.push(sample.clone());
        Ok(())
    }

    fn finish(&mut self, failure: Option<&str>) -> Result<(), ObserverError> {
        self.failure = failure.map(str::to_string);
        Ok(())
    }
}
