//! Discrete PID loops with a filtered derivative and anti-windup.
//!
//! The hot state of every loop (its constants and its integrator, filter and previous
//! measurement) is one compact record in a contiguous vector, and the per-actuator sums
//! follow a flat list of loop indices formed once: no per-step zeroing of the demand or
//! scattered read-modify-write adds into it.

use super::{ActuatorDemand, Controller, Measurement, Signal, SignalSet};
use crate::actuators::MAX_ACTUATORS;
use crate::error::InvalidInput;
use crate::sim::LoopSample;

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
            h_bits: f64::NAN.to_bits(),
            fa: 0.0,
            fb: 0.0,
        }
    }

    fn reset(&mut self) {
        self.integral = 0.0;
        self.derivative = 0.0;
        self.y_prev = 0.0;
        self.started = false;
        self.h_bits = f64::NAN.to_bits();
        self.fa = 0.0;
        self.fb = 0.0;
    }

    /// One sample with step `h` (≥ 0): the output u, and the loop's internals into `out`.
    #[inline(always)]
    fn step(&mut self, h: f64, y: &Measurement, out: &mut LoopSample) -> f64 {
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
        out.measured = meas;
        out.error = e;
        out.p = p;
        out.i = i;
        out.d = d;
        out.output = u;
        u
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
#[derive(Debug, Clone, PartialEq)]
pub struct Pid {
    name: String,
    specs: Vec<PidLoopSpec>,
    hot: Vec<HotLoop>,
    samples: Vec<LoopSample>,
    /// Each loop's output of the current sample (scratch, no allocation per step).
    u: Vec<f64>,
    /// The loops driving actuator k, in loop order (a loop listing k twice appears twice):
    /// `act_loops[act_start[k]..act_start[k + 1]]`.
    act_loops: Vec<u32>,
    act_start: [u32; MAX_ACTUATORS + 1],
    /// Entries of the demand (`n_actuators`, at most [`MAX_ACTUATORS`]).
    n_out: usize,
}

impl Pid {
    /// A PID controller for a set of `n_actuators` actuators.
    pub fn new(
        name: impl Into<String>,
        specs: Vec<PidLoopSpec>,
        n_actuators: usize,
    ) -> Result<Self, InvalidInput> {
        for (i, s) in specs.iter().enumerate() {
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
        }
        if u32::try_from(specs.len()).is_err() {
            return Err(InvalidInput::new(
                "loops",
                specs.len(),
                "fewer than 2^32 loops",
            ));
        }
        let samples = specs
            .iter()
            .map(|s| LoopSample {
                name: s.name.clone(),
                signal: s.signal.name(),
                ..Default::default()
            })
            .collect();
        let n_out = n_actuators.min(MAX_ACTUATORS);
        let mut act_loops = Vec::new();
        let mut act_start = [0u32; MAX_ACTUATORS + 1];
        for k in 0..n_out {
            for (l, s) in specs.iter().enumerate() {
                for _ in s.targets.iter().filter(|&&t| t == k) {
                    act_loops.push(l as u32);
                }
            }
            act_start[k + 1] = act_loops.len() as u32;
        }
        for k in n_out..MAX_ACTUATORS {
            act_start[k + 1] = act_start[k];
        }
        Ok(Self {
            name: name.into(),
            hot: specs.iter().map(HotLoop::new).collect(),
            u: vec![0.0; specs.len()],
            specs,
            samples,
            act_loops,
            act_start,
            n_out,
        })
    }

    /// The loop specifications.
    pub fn specs(&self) -> &[PidLoopSpec] {
        &self.specs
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
        let h = dt.max(0.0);
        for ((l, s), u) in self
            .hot
            .iter_mut()
            .zip(self.samples.iter_mut())
            .zip(self.u.iter_mut())
        {
            *u = l.step(h, y, s);
        }
        let mut angles = [0.0; MAX_ACTUATORS];
        for (k, a) in angles.iter_mut().enumerate().take(self.n_out) {
            let (lo, hi) = (self.act_start[k] as usize, self.act_start[k + 1] as usize);
            let mut d = 0.0;
            for &l in &self.act_loops[lo..hi] {
                d += self.u[l as usize];
            }
            *a = d;
        }
        *demand = ActuatorDemand {
            angles_rad: angles,
            len: self.n_out,
        };
    }

    fn reset(&mut self) {
        for l in &mut self.hot {
            l.reset();
        }
        for s in &mut self.samples {
            let (name, signal) = (std::mem::take(&mut s.name), std::mem::take(&mut s.signal));
            *s = LoopSample {
                name,
                signal,
                ..Default::default()
            };
        }
    }

    fn loops(&self) -> &[LoopSample] {
        &self.samples
    }

    fn signals(&self) -> SignalSet {
        self.specs
            .iter()
            .fold(SignalSet::NONE, |a, s| a.union(SignalSet::of(s.signal)))
    }
}
