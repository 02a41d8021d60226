//! Discrete PID loops with a filtered derivative and anti-windup.
//!
//! The hot state of every loop (its constants and its integrator, filter and previous
//! measurement) is one compact record in a contiguous vector, and the per-actuator sums
//! follow a flat list of loop indices formed once: no per-step zeroing of the demand or
//! scattered read-modify-write adds into it.
//!
//! What a step leaves out (none of it changes a bit):
//!
//! - **Idle loops** (all gains 0, zero bias, 0 within the output limits: a loop kept in a
//!   scenario for later tuning) give exactly `+0.0` while their error and measurement
//!   difference stay finite, and adding `+0.0` to a per-actuator sum that starts at `+0.0`
//!   changes no bit; so such a loop only checks its measurement and keeps it as its previous
//!   one, and the sums skip it (see [`Pid`] for the argument).
//! - **Proportional loops** (`ki = kd = 0`, no back-calculation) keep their integrator and
//!   derivative at +0 under the same condition, so their update is P, bias and clamp.
//! - **Loop samples** ([`Controller::loops`], for logs) are not written per step: each loop
//!   keeps the integral its output used, and the samples are formed from the loop state when
//!   they are asked for (measured value = the previous measurement, the same operations for
//!   error, P and output), once per update.
//!
//! A non-finite error, difference or step sends every loop back to the full update until a
//! reset.

use super::{ActuatorDemand, Controller, Measurement, Signal, SignalSet};
use crate::actuators::MAX_ACTUATORS;
use crate::error::InvalidInput;
use crate::sim::LoopSample;
use std::cell::{Cell, OnceCell};

/// How a loop stops its integrator winding up while the output is limited.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum AntiWindup {
    /// No protection (for comparison only).
    None,
    /// Conditional integration: the integrator holds while the unlimited output lies beyond a
    /// limit and the error would drive it further out (default).
    Clamping,
    /// Back-calculation with tracking time T_t \[s\]: `I += ki h e + (h/T_t)(u − v)`
    /// (Åström & Hägglund 2006, §3.5; a common choice is `T_t = sqrt(T_i T_d)`).
    BackCalculation {
        /// Tracking time constant T_t \[s\] (> 0).
        tracking_time_s: f64,
    },
}

/// One PID loop: a measured signal, gains, and the actuators its output drives.
#[derive(Debug, Clone, PartialEq)]
pub struct PidLoopSpec {
    /// Loop name (logged).
    pub name: String,
    /// Measured signal.
    pub signal: Signal,
    /// Indices of the driven actuators (in the actuator set's order).
    pub targets: Vec<usize>,
    /// Set-point r (SI unit of the signal).
    pub setpoint: f64,
    /// Proportional gain \[rad of actuator per SI unit of the signal\].
    pub kp: f64,
    /// Integral gain \[rad per (SI unit · s)\].
    pub ki: f64,
    /// Derivative gain \[rad per (SI unit / s)\].
    pub kd: f64,
    /// Derivative filter time constant T_f \[s\] (0 = unfiltered backward difference).
    pub derivative_filter_s: f64,
    /// Anti-windup scheme.
    pub anti_windup: AntiWindup,
    /// Constant output offset \[rad\] added to P + I + D.
    pub bias_rad: f64,
    /// Lower output limit \[rad\] (deviation from the actuator bias).
    pub output_min_rad: f64,
    /// Upper output limit \[rad\].
    pub output_max_rad: f64,
}

/// [`AntiWindup`] in the hot record (back-calculation keeps T_t: `h/T_t` stays a division,
/// as the formula is written).
#[derive(Debug, Clone, Copy, PartialEq)]
enum Aw {
    None,
    Clamping,
    Back(f64),
}

/// How a loop is updated while the controller is quiet (see [`Pid`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    /// All gains 0, bias ±0, 0 within the output limits: output `+0.0`, out of the sums.
    Idle,
    /// `ki = kd = 0` and no back-calculation: integrator and derivative stay +0, the output
    /// is `clamp(b + P + 0 + 0)`.
    Proportional,
    /// The full update.
    Full,
}

impl Kind {
    fn of(s: &PidLoopSpec) -> Self {
        let no_i_d = s.ki == 0.0 && s.kd == 0.0;
        let zero_within = s.output_min_rad <= 0.0 && s.output_max_rad >= 0.0;
        if no_i_d && s.kp == 0.0 && s.bias_rad == 0.0 && zero_within {
            Self::Idle
        } else if no_i_d && !matches!(s.anti_windup, AntiWindup::BackCalculation { .. }) {
            Self::Proportional
        } else {
            Self::Full
        }
    }
}

/// One loop's constants and state, together (the hot record).
#[derive(Debug, Clone, PartialEq)]
struct HotLoop {
    signal: Signal,
    setpoint: f64,
    kp: f64,
    ki: f64,
    kd: f64,
    tf: f64,
    bias: f64,
    lo: f64,
    hi: f64,
    aw: Aw,
    // State.
    integral: f64,
    derivative: f64,
    y_prev: f64,
    started: bool,
    /// The integral the last sample's output used (its loop sample's `i`).
    i_prev: f64,
    /// How the loop is updated while the controller is quiet.
    kind: Kind,
    /// The step `h` the filter factors below were formed for (bits; NaN bits: none yet).
    h_bits: u64,
    /// `T_f/(T_f + h)` and `kd/(T_f + h)` for that `h` (the same divisions, done once per
    /// distinct `h` instead of per sample).
    fa: f64,
    fb: f64,
}

impl HotLoop {
    fn new(s: &PidLoopSpec) -> Self {
        Self {
            signal: s.signal,
            setpoint: s.setpoint,
            kp: s.kp,
            ki: s.ki,
            kd: s.kd,
            tf: s.derivative_filter_s,
            bias: s.bias_rad,
            lo: s.output_min_rad,
            hi: s.output_max_rad,
            aw: match s.anti_windup {
                AntiWindup::None => Aw::None,
                AntiWindup::Clamping => Aw::Clamping,
                AntiWindup::BackCalculation { tracking_time_s } => Aw::Back(tracking_time_s),
            },
            integral: 0.0,
            derivative: 0.0,
            y_prev: 0.0,
            started: false,
            i_prev: 0.0,
            kind: Kind::of(s),
            h_bits: f64::NAN.to_bits(),
            fa: 0.0,
            fb: 0.0,
        }
    }

    /// Take the constants of `s` (same signal and targets), keeping the state. The loop goes
    /// on with the full update unless its integrator, derivative and last sample's integral
    /// are all +0, the state the quiet updates keep (then its kind follows the new gains).
    /// The filter factors are formed anew at the next sample.
    fn retune(&mut self, s: &PidLoopSpec) {
        let fresh = Self::new(s);
        self.setpoint = fresh.setpoint;
        self.kp = fresh.kp;
        self.ki = fresh.ki;
        self.kd = fresh.kd;
        self.tf = fresh.tf;
        self.bias = fresh.bias;
        self.lo = fresh.lo;
        self.hi = fresh.hi;
        self.aw = fresh.aw;
        self.h_bits = f64::NAN.to_bits();
        self.fa = 0.0;
        self.fb = 0.0;
        let zero_state = self.integral.to_bits() == 0
            && self.derivative.to_bits() == 0
            && self.i_prev.to_bits() == 0;
        self.kind = if zero_state { fresh.kind } else { Kind::Full };
    }

    fn reset(&mut self) {
        self.integral = 0.0;
        self.derivative = 0.0;
        self.y_prev = 0.0;
        self.started = false;
        self.i_prev = 0.0;
        self.h_bits = f64::NAN.to_bits();
        self.fa = 0.0;
        self.fb = 0.0;
    }

    /// One sample with step `h` (≥ 0): the output u (the loop sample follows from the state,
    /// [`HotLoop::sample_into`]).
    #[inline(always)]
    fn step(&mut self, h: f64, y: &Measurement) -> f64 {
        // A match on the signal kind (a predicted branch): the measurement goes straight from
        // its field into the loop, no copy on the way.
        let meas = y.signal(self.signal);
        let e = self.setpoint - meas;
        let p = self.kp * e;
        if self.started {
            let dy = meas - self.y_prev;
            let denom = self.tf + h;
            if denom > 0.0 {
                if self.kd == 0.0 && self.derivative == 0.0 && dy.is_finite() {
                    // No derivative gain and a zero filter state: the general update
                    // (T_f/(T_f+h))·D − (kd/(T_f+h))·dy is D − kd·dy bit for bit (both
                    // products are zeros with the signs of D and of kd·dy), without the
                    // two divisions.
                    self.derivative -= self.kd * dy;
                } else {
                    if h.to_bits() != self.h_bits {
                        self.h_bits = h.to_bits();
                        self.fa = self.tf / denom;
                        self.fb = self.kd / denom;
                    }
                    self.derivative = self.fa * self.derivative - self.fb * dy;
                }
            }
        } else {
            self.started = true;
            self.derivative = 0.0;
        }
        self.y_prev = meas;
        let i = self.integral;
        let d = self.derivative;
        let v = self.bias + p + i + d;
        let u = v.clamp(self.lo, self.hi);
        let di = self.ki * h * e;
        self.integral = match self.aw {
            Aw::None => i + di,
            Aw::Clamping => {
                let pushing_out = (v > self.hi && di > 0.0) || (v < self.lo && di < 0.0);
                if pushing_out {
                    i
                } else {
                    i + di
                }
            }
            Aw::Back(tt) => i + (di + h / tt * (u - v)),
        };
        self.i_prev = i;
        u
    }

    /// The first part of a quiet sample (an idle or proportional loop, see [`Pid`]): when
    /// the error and the measurement difference are finite, the loop keeps the measurement
    /// as its previous one (all the full update changes besides the output) and the error
    /// is returned; None (nothing changed) otherwise.
    #[inline(always)]
    fn quiet_error(&mut self, y: &Measurement) -> Option<f64> {
        let meas = y.signal(self.signal);
        let e = self.setpoint - meas;
        let dy = meas - self.y_prev;
        if e.is_finite() && (dy.is_finite() || !self.started) {
            self.y_prev = meas;
            self.started = true;
            Some(e)
        } else {
            None
        }
    }

    /// The output of a proportional loop from its error (integrator and derivative +0):
    /// the full update's `clamp(b + P + I + D)` with `I = D = +0`.
    #[inline(always)]
    fn proportional_output(&self, e: f64) -> f64 {
        let v = self.bias + self.kp * e + 0.0 + 0.0;
        v.clamp(self.lo, self.hi)
    }

    /// The loop sample of the last update, from the state: the measurement is `y_prev`, and
    /// error, P and output are formed with the operations [`HotLoop::step`] used (so with
    /// its bits); before the first update all zero.
    fn sample_into(&self, out: &mut LoopSample) {
        if !self.started {
            (out.measured, out.error, out.p, out.i, out.d, out.output) =
                (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
            return;
        }
        let meas = self.y_prev;
        let e = self.setpoint - meas;
        let p = self.kp * e;
        let (i, d) = (self.i_prev, self.derivative);
        let v = self.bias + p + i + d;
        out.measured = meas;
        out.error = e;
        out.p = p;
        out.i = i;
        out.d = d;
        out.output = v.clamp(self.lo, self.hi);
    }
}

/// A set of PID loops whose outputs add per actuator.
///
/// Per sample, with h the time since the previous sample, e = r − y (Åström & Hägglund 2006,
/// §3.7 "computer implementation", backward differences):
///
/// - `P = kp e`
/// - `D_k = T_f/(T_f + h) D_{k−1} − kd/(T_f + h) (y_k − y_{k−1})`: derivative of the
///   *measurement* (no set-point kick) through the first-order filter `1/(T_f s + 1)`; D = 0
///   at the first sample;
/// - `v = bias + P + I + D`, `u = clamp(v, u_min, u_max)`;
/// - then the integrator for the next sample: `I += ki h e` (+ the anti-windup term).
///
/// So a constant error e gives `I_n = n ki h e` at sample n (n = 0 first), and a ramp
/// `y = c t` gives `D_n = −kd c (1 − a^n)`, `a = T_f/(T_f + h)`.
///
/// The demand of actuator k is `0 + u_a + u_b + …` over the loops driving it, in loop order
/// (the order the outputs were always added in), actuators beyond [`MAX_ACTUATORS`] or
/// driven by no loop get 0.
///
/// ## Quiet loops
///
/// While every step h and every error e and measurement difference `y_k − y_{k−1}` so far
/// were finite (the controller is *quiet*), a loop with `ki = kd = 0` keeps its integrator
/// and derivative at +0: the integrator takes `0·h·e` = ±0 (clamping: the test `di > 0` /
/// `di < 0` is false for ±0), so it stays +0 from its start at +0; the derivative is 0 at
/// the first sample and then `D − 0·(y_k − y_{k−1})` = +0 − (±0) = +0 (the branch without
/// divisions). Without back-calculation its output is then `clamp(b + P + 0 + 0)` and its
/// update only that (a *proportional* loop). With `kp = 0` too, bias ±0 and
/// `u_min ≤ 0 ≤ u_max` the output is `+0.0` (P = 0·e = ±0, `v = ((b + P) + I) + D` = +0,
/// the clamp keeps it; with back-calculation the extra term is `h/T_t · (+0 − +0)` = +0),
/// an *idle* loop. A per-actuator sum `0 + u_a + …` is never −0 (it starts at +0, and a sum
/// is −0 only when both terms are −0), and `x + (+0.0)` is `x` for every other x
/// (infinities and NaN included), so the sums leave idle loops out, and their update only
/// checks e and the difference and keeps the measurement. `tests/control_quiet.rs` pins
/// both against the full update. The first non-finite value sends every loop back to the
/// full update until [`Controller::reset`].
pub struct Pid {
    name: String,
    specs: Vec<PidLoopSpec>,
    hot: Vec<HotLoop>,
    /// The loop samples of the last update, formed from the loop state by the first
    /// [`Controller::loops`] after it (empty until then).
    samples: OnceCell<Vec<LoopSample>>,
    /// The sample vector (names and signals set) while `samples` is empty.
    spare: Cell<Vec<LoopSample>>,
    /// Each loop's output of the current sample (scratch, no allocation per step; an idle
    /// loop's entry stays +0.0 while the controller is quiet).
    u: Vec<f64>,
    /// True while the controller is quiet (see the type docs).
    quiet: bool,
    /// The loops driving actuator k, in loop order (a loop listing k twice appears twice):
    /// `act_loops[act_start[k]..act_start[k + 1]]`.
    act_loops: Vec<u32>,
    act_start: [u32; MAX_ACTUATORS + 1],
    /// The same without the idle loops (the sums while the controller is quiet).
    busy_loops: Vec<u32>,
    busy_start: [u32; MAX_ACTUATORS + 1],
    /// Entries of the demand (`n_actuators`, at most [`MAX_ACTUATORS`]).
    n_out: usize,
}

/// The loop samples with their names and signals, values zero.
fn named_samples(specs: &[PidLoopSpec]) -> Vec<LoopSample> {
    specs
        .iter()
        .map(|s| LoopSample {
            name: s.name.clone(),
            signal: s.signal.name(),
            ..Default::default()
        })
        .collect()
}

/// The loops driving each of the first `n_out` actuators, in loop order, among the loops
/// `keep` accepts: (flat list, start of actuator k's part).
fn actuator_lists(
    specs: &[PidLoopSpec],
    n_out: usize,
    keep: impl Fn(usize) -> bool,
) -> (Vec<u32>, [u32; MAX_ACTUATORS + 1]) {
    let mut list = Vec::new();
    let mut start = [0u32; MAX_ACTUATORS + 1];
    for k in 0..n_out {
        for (l, s) in specs.iter().enumerate().filter(|&(l, _)| keep(l)) {
            for _ in s.targets.iter().filter(|&&t| t == k) {
                list.push(l as u32);
            }
        }
        start[k + 1] = list.len() as u32;
    }
    for k in n_out..MAX_ACTUATORS {
        start[k + 1] = start[k];
    }
    (list, start)
}

/// The checks [`Pid::new`] makes on loop `i` (field paths `loops[i].*`).
fn check_spec(i: usize, s: &PidLoopSpec, n_actuators: usize) -> Result<(), InvalidInput> {
    let f = |field: &str| format!("loops[{i}].{field}");
    for (field, v) in [
        ("setpoint", s.setpoint),
        ("kp", s.kp),
        ("ki", s.ki),
        ("kd", s.kd),
        ("bias_deg", s.bias_rad),
    ] {
        crate::error::finite(&f(field), v)?;
    }
    if !(s.derivative_filter_s.is_finite() && s.derivative_filter_s >= 0.0) {
        return Err(InvalidInput::new(
            f("derivative_filter_s"),
            s.derivative_filter_s,
            "a number ≥ 0",
        ));
    }
    let ordered = s.output_min_rad.is_finite()
        && s.output_max_rad.is_finite()
        && s.output_min_rad < s.output_max_rad;
    if !ordered {
        return Err(InvalidInput::new(
            f("output_min_deg"),
            s.output_min_rad.to_degrees(),
            format!("< output_max_deg ({})", s.output_max_rad.to_degrees()),
        ));
    }
    if let AntiWindup::BackCalculation { tracking_time_s } = s.anti_windup {
        crate::error::positive(&f("tracking_time_s"), tracking_time_s)?;
    }
    if s.targets.is_empty() {
        return Err(InvalidInput::new(
            f("actuators"),
            "[]",
            "at least one actuator",
        ));
    }
    if let Some(&t) = s.targets.iter().find(|&&t| t >= n_actuators) {
        return Err(InvalidInput::new(
            f("actuators"),
            t,
            format!("an actuator index < {n_actuators}"),
        ));
    }
    Ok(())
}

impl Pid {
    /// A PID controller for a set of `n_actuators` actuators.
    pub fn new(
        name: impl Into<String>,
        specs: Vec<PidLoopSpec>,
        n_actuators: usize,
    ) -> Result<Self, InvalidInput> {
        for (i, s) in specs.iter().enumerate() {
            check_spec(i, s, n_actuators)?;
        }
        if u32::try_from(specs.len()).is_err() {
            return Err(InvalidInput::new(
                "loops",
                specs.len(),
                "fewer than 2^32 loops",
            ));
        }
        let n_out = n_actuators.min(MAX_ACTUATORS);
        let hot: Vec<HotLoop> = specs.iter().map(HotLoop::new).collect();
        let (act_loops, act_start) = actuator_lists(&specs, n_out, |_| true);
        let (busy_loops, busy_start) = actuator_lists(&specs, n_out, |l| hot[l].kind != Kind::Idle);
        Ok(Self {
            name: name.into(),
            u: vec![0.0; specs.len()],
            samples: OnceCell::new(),
            spare: Cell::new(named_samples(&specs)),
            specs,
            hot,
            quiet: true,
            act_loops,
            act_start,
            busy_loops,
            busy_start,
            n_out,
        })
    }

    /// One sample of every loop with step `dt`: the demand.
    #[inline(always)]
    fn step_all(&mut self, dt: f64, y: &Measurement) -> ActuatorDemand {
        let h = dt.max(0.0);
        // The samples of the previous update (if they were formed) are stale now.
        if let Some(s) = self.samples.take() {
            *self.spare.get_mut() = s;
        }
        if self.quiet && h.is_finite() {
            // A loop that finds a non-finite error or difference takes the full update (its
            // state is exact so far), and so does every loop from the next sample on (each
            // loop's update reads only its own state and the measurement). An idle loop's
            // output entry stays +0.0.
            for (l, u) in self.hot.iter_mut().zip(self.u.iter_mut()) {
                match l.kind {
                    Kind::Idle => {
                        if l.quiet_error(y).is_none() {
                            self.quiet = false;
                            *u = l.step(h, y);
                        }
                    }
                    Kind::Proportional => {
                        *u = match l.quiet_error(y) {
                            Some(e) => l.proportional_output(e),
                            None => {
                                self.quiet = false;
                                l.step(h, y)
                            }
                        }
                    }
                    Kind::Full => *u = l.step(h, y),
                }
            }
        } else {
            self.quiet = false;
            for (l, u) in self.hot.iter_mut().zip(self.u.iter_mut()) {
                *u = l.step(h, y);
            }
        }
        let (list, start) = if self.quiet {
            (&self.busy_loops, &self.busy_start)
        } else {
            (&self.act_loops, &self.act_start)
        };
        let mut angles = [0.0; MAX_ACTUATORS];
        for (k, a) in angles.iter_mut().enumerate().take(self.n_out) {
            let (lo, hi) = (start[k] as usize, start[k + 1] as usize);
            let mut d = 0.0;
            for &l in &list[lo..hi] {
                d += self.u[l as usize];
            }
            *a = d;
        }
        ActuatorDemand {
            angles_rad: angles,
            len: self.n_out,
        }
    }

    /// The loop specifications.
    pub fn specs(&self) -> &[PidLoopSpec] {
        &self.specs
    }

    /// Change the constants of loop `index` during a run: gains, set-point, bias, derivative
    /// filter, anti-windup and output limits from `spec` (checked as [`Pid::new`] checks
    /// them); the loop keeps its name, integrator, filter and previous measurement, and the
    /// new constants act from the next sample. The signal and the driven actuators cannot
    /// change. The samples of the last update ([`Controller::loops`]) stay those it was
    /// formed with.
    ///
    /// A controller that is never retuned runs exactly as before (nothing here is on the
    /// per-step path); after a retune the loop takes the full update (or the quiet one its
    /// new gains allow when its state is the +0 the quiet updates keep, which is the same
    /// bits: see the type docs), so a retuned run equals, bit for bit, a run whose loop had
    /// those constants from the same state on (test `retune_equals_a_controller_built_with_the_new_gains`).
    pub fn retune_loop(&mut self, index: usize, spec: &PidLoopSpec) -> Result<(), InvalidInput> {
        let n = self.specs.len();
        let Some(old) = self.specs.get(index) else {
            return Err(InvalidInput::new(
                "loops",
                index,
                format!("a loop index < {n}"),
            ));
        };
        if spec.signal != old.signal || spec.targets != old.targets {
            return Err(InvalidInput::new(
                format!("loops[{index}]"),
                format!(
                    "signal {} on actuators {:?}",
                    spec.signal.name(),
                    spec.targets
                ),
                format!(
                    "the running loop's signal {} and actuators {:?} (only constants change \
                     during a run)",
                    old.signal.name(),
                    old.targets
                ),
            ));
        }
        // The targets are the running loop's (checked when it was built).
        check_spec(index, spec, usize::MAX)?;
        // Form the samples of the last update with the constants it used.
        let _ = self.loops();
        self.hot[index].retune(spec);
        if self.hot[index].kind == Kind::Idle {
            // An idle loop's output entry is +0.0 (the sums may read it once the controller
            // leaves the quiet path in the middle of a sample).
            self.u[index] = 0.0;
        }
        let name = std::mem::take(&mut self.specs[index].name);
        self.specs[index] = PidLoopSpec {
            name,
            ..spec.clone()
        };
        let hot = &self.hot;
        let (busy_loops, busy_start) =
            actuator_lists(&self.specs, self.n_out, |l| hot[l].kind != Kind::Idle);
        self.busy_loops = busy_loops;
        self.busy_start = busy_start;
        Ok(())
    }
}

impl Clone for Pid {
    fn clone(&self) -> Self {
        // The samples follow from the loop state, so the clone forms its own.
        Self {
            name: self.name.clone(),
            specs: self.specs.clone(),
            hot: self.hot.clone(),
            samples: OnceCell::new(),
            spare: Cell::new(named_samples(&self.specs)),
            u: self.u.clone(),
            quiet: self.quiet,
            act_loops: self.act_loops.clone(),
            act_start: self.act_start,
            busy_loops: self.busy_loops.clone(),
            busy_start: self.busy_start,
            n_out: self.n_out,
        }
    }
}

impl PartialEq for Pid {
    /// Same name, loops, loop states and demand size (the samples follow from the states).
    fn eq(&self, other: &Self) -> bool {
        self.name == other.name
            && self.specs == other.specs
            && self.hot == other.hot
            && self.u == other.u
            && self.quiet == other.quiet
            && self.n_out == other.n_out
    }
}

impl std::fmt::Debug for Pid {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Pid")
            .field("name", &self.name)
            .field("specs", &self.specs)
            .field("hot", &self.hot)
            .field("quiet", &self.quiet)
            .field("n_out", &self.n_out)
            .finish_non_exhaustive()
    }
}

impl Controller for Pid {
    fn name(&self) -> &str {
        &self.name
    }

    fn update(&mut self, t: f64, dt: f64, y: &Measurement) -> ActuatorDemand {
        let mut demand = ActuatorDemand::zeros(self.n_out);
        self.update_into(t, dt, y, &mut demand);
        demand
    }

    #[inline]
    fn update_into(&mut self, _t: f64, dt: f64, y: &Measurement, demand: &mut ActuatorDemand) {
        *demand = self.step_all(dt, y);
    }

    #[inline(always)]
    fn update_into_copy(
        &mut self,
        _t: f64,
        dt: f64,
        y: &Measurement,
        out: &mut ActuatorDemand,
        copy: &mut ActuatorDemand,
    ) {
        let d = self.step_all(dt, y);
        *out = d;
        *copy = d;
    }

    fn reset(&mut self) {
        for l in &mut self.hot {
            l.reset();
        }
        self.u.fill(0.0);
        self.quiet = true;
        if let Some(s) = self.samples.take() {
            *self.spare.get_mut() = s;
        }
    }

    fn loops(&self) -> &[LoopSample] {
        self.samples.get_or_init(|| {
            let mut v = self.spare.take();
            for (l, s) in self.hot.iter().zip(v.iter_mut()) {
                l.sample_into(s);
            }
            v
        })
    }

    fn signals(&self) -> SignalSet {
        self.specs
            .iter()
            .fold(SignalSet::NONE, |a, s| a.union(SignalSet::of(s.signal)))
    }

    fn retune_loop(&mut self, index: usize, spec: &PidLoopSpec) -> Result<(), InvalidInput> {
        Pid::retune_loop(self, index, spec)
    }

    fn loop_specs(&self) -> &[PidLoopSpec] {
        &self.specs
    }
}
