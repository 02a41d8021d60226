//! Discrete PID loops with a filtered derivative and anti-windup.

use super::{ActuatorDemand, Controller, Measurement, Signal, SignalSet};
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

#[derive(Debug, Clone, PartialEq)]
struct LoopState {
    integral: f64,
    derivative: f64,
    y_prev: f64,
    started: bool,
    /// The step `h` the filter factors below were formed for (bits; NaN bits: none yet).
    h_bits: u64,
    /// `T_f/(T_f + h)` and `kd/(T_f + h)` for that `h` (the same divisions, done once per
    /// distinct `h` instead of per sample).
    a: f64,
    b: f64,
}

impl LoopState {
    fn new() -> Self {
        Self {
            integral: 0.0,
            derivative: 0.0,
            y_prev: 0.0,
            started: false,
            h_bits: f64::NAN.to_bits(),
            a: 0.0,
            b: 0.0,
        }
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
#[derive(Debug, Clone, PartialEq)]
pub struct Pid {
    name: String,
    specs: Vec<PidLoopSpec>,
    states: Vec<LoopState>,
    samples: Vec<LoopSample>,
    n_actuators: usize,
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
        let samples = specs
            .iter()
            .map(|s| LoopSample {
                name: s.name.clone(),
                signal: s.signal.name(),
                ..Default::default()
            })
            .collect();
        Ok(Self {
            name: name.into(),
            states: vec![LoopState::new(); specs.len()],
            specs,
            samples,
            n_actuators,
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
        let mut demand = ActuatorDemand::zeros(self.n_actuators);
        self.update_into(t, dt, y, &mut demand);
        demand
    }

    fn update_into(&mut self, _t: f64, dt: f64, y: &Measurement, demand: &mut ActuatorDemand) {
        *demand = ActuatorDemand::zeros(self.n_actuators);
        let h = dt.max(0.0);
        for ((spec, st), out) in self
            .specs
            .iter()
            .zip(self.states.iter_mut())
            .zip(self.samples.iter_mut())
        {
            let meas = y.signal(spec.signal);
            let e = spec.setpoint - meas;
            let p = spec.kp * e;
            if st.started {
                let dy = meas - st.y_prev;
                let denom = spec.derivative_filter_s + h;
                if denom > 0.0 {
                    if spec.kd == 0.0 && st.derivative == 0.0 && dy.is_finite() {
                        // No derivative gain and a zero filter state: the general update
                        // (T_f/(T_f+h))·D − (kd/(T_f+h))·dy is D − kd·dy bit for bit (both
                        // products are zeros with the signs of D and of kd·dy), without the
                        // two divisions.
                        st.derivative -= spec.kd * dy;
                    } else {
                        if h.to_bits() != st.h_bits {
                            st.h_bits = h.to_bits();
                            st.a = spec.derivative_filter_s / denom;
                            st.b = spec.kd / denom;
                        }
                        st.derivative = st.a * st.derivative - st.b * dy;
                    }
                }
            } else {
                st.started = true;
                st.derivative = 0.0;
            }
            st.y_prev = meas;
            let i = st.integral;
            let d = st.derivative;
            let v = spec.bias_rad + p + i + d;
            let u = v.clamp(spec.output_min_rad, spec.output_max_rad);
            let di = spec.ki * h * e;
            match spec.anti_windup {
                AntiWindup::None => st.integral += di,
                AntiWindup::Clamping => {
                    let pushing_out = (v > spec.output_max_rad && di > 0.0)
                        || (v < spec.output_min_rad && di < 0.0);
                    if !pushing_out {
                        st.integral += di;
                    }
                }
                AntiWindup::BackCalculation { tracking_time_s } => {
                    st.integral += di + h / tracking_time_s * (u - v);
                }
            }
            for &k in &spec.targets {
                demand.add(k, u);
            }
            out.measured = meas;
            out.error = e;
            out.p = p;
            out.i = i;
            out.d = d;
            out.output = u;
        }
    }

    fn reset(&mut self) {
        for s in &mut self.states {
            *s = LoopState::new();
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
