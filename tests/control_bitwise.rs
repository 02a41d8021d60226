//! The controller's fast paths give bitwise what the plain formulas give: the PID derivative
//! (no divisions when kd = 0, cached filter factors otherwise), the sampled wrapper's sample
//! instants and sample intervals (precomputed due test, floor as a cast), and `update_into`
//! against `update`.

use ridecontrol::control::{
    ActuatorDemand, AntiWindup, Controller, Measurement, Pid, PidLoopSpec, Sampled, Signal,
};
use ridecontrol::rng::Rng;

fn spec(signal: Signal, kp: f64, ki: f64, kd: f64, tf: f64, target: usize) -> PidLoopSpec {
    PidLoopSpec {
        name: format!("l{target}"),
        signal,
        targets: vec![target],
        setpoint: 0.0,
        kp,
        ki,
        kd,
        derivative_filter_s: tf,
        anti_windup: AntiWindup::Clamping,
        bias_rad: 0.0,
        output_min_rad: -0.3,
        output_max_rad: 0.3,
    }
}

/// The PID derivative of one loop as the formula states it, with both divisions every sample
/// (`Pid`'s documented update, the pre-optimisation code).
struct RefDerivative {
    tf: f64,
    kd: f64,
    d: f64,
    y_prev: f64,
    started: bool,
}

impl RefDerivative {
    fn step(&mut self, y: f64, h: f64) -> f64 {
        let h = h.max(0.0);
        if self.started {
            let denom = self.tf + h;
            if denom > 0.0 {
                self.d = self.tf / denom * self.d - self.kd / denom * (y - self.y_prev);
            }
        } else {
            self.started = true;
            self.d = 0.0;
        }
        self.y_prev = y;
        self.d
    }
}

#[test]
fn pid_derivative_is_bitwise_the_formula() {
    // Gains of both zero signs and nonzero, filters 0 and > 0, steps that vary in their last
    // bits (k·dt differences) and exact zeros, measurements with exact repeats (dy = ±0).
    let mut rng = Rng::new(7);
    for &(kd, tf) in &[
        (0.0, 0.05),
        (-0.0, 0.05),
        (0.0, 0.0),
        (-0.0, 0.0),
        (0.02, 0.05),
        (-0.3, 0.0),
        (0.7, 0.01),
    ] {
        let mut pid = Pid::new("p", vec![spec(Signal::Heave, 0.0, 0.0, kd, tf, 0)], 1).unwrap();
        let mut reference = RefDerivative {
            tf,
            kd,
            d: 0.0,
            y_prev: 0.0,
            started: false,
        };
        let mut y = 0.0;
        for k in 0..2000u32 {
            let t = f64::from(k) * 0.01;
            let h = match k % 7 {
                0 => 0.0,
                1 => -0.0,
                _ => t - f64::from(k.saturating_sub(1)) * 0.01,
            };
            // Repeat the measurement now and then (dy = 0), flip its sign, cross zero.
            if k % 5 != 0 {
                y = rng.uniform_in(-1e-3, 1e-3);
            }
            if k % 11 == 0 {
                y = -0.0;
            }
            let m = Measurement {
                heave_m: y,
                ..Default::default()
            };
            pid.update(t, h, &m);
            let want = reference.step(y, h);
            let got = pid.loops()[0].d;
            assert_eq!(
                got.to_bits(),
                want.to_bits(),
                "kd {kd:e} tf {tf} sample {k}: {got:e} vs {want:e}"
            );
        }
    }
}

/// The sampled wrapper's instants as its documentation states them (first call with
/// `t + 1e-9 T_s >= k T_s`, next index `max(floor((t + 1e-9 T_s)/T_s) + 1, k + 1)`).
fn reference_instants(period: f64, times: &[f64]) -> Vec<(usize, f64)> {
    let mut next_k = 0u64;
    let mut last: Option<f64> = None;
    let mut out = Vec::new();
    for (n, &t) in times.iter().enumerate() {
        if t + 1e-9 * period >= next_k as f64 * period {
            let h = last.map_or(period, |l| t - l);
            out.push((n, h));
            last = Some(t);
            let k = ((t + 1e-9 * period) / period).floor() as u64 + 1;
            next_k = k.max(next_k + 1);
        }
    }
    out
}

/// Records the calls' time and dt; demand = call count.
struct Probe {
    calls: std::sync::Arc<std::sync::Mutex<Vec<(f64, f64)>>>,
}

impl Controller for Probe {
    fn name(&self) -> &str {
        "probe"
    }
    fn update(&mut self, t: f64, dt: f64, _y: &Measurement) -> ActuatorDemand {
        let mut c = self.calls.lock().unwrap();
        c.push((t, dt));
        let mut d = ActuatorDemand::zeros(1);
        d.set(0, c.len() as f64);
        d
    }
    fn reset(&mut self) {}
}

#[test]
fn sampled_instants_are_bitwise_the_documented_rule() {
    for &(period, dt) in &[
        (0.01, 0.01),
        (0.02, 0.01),
        (0.03, 0.01),
        (1.0 / 70.0, 0.01),
        (0.0123, 0.005),
        (0.05, 0.003),
    ] {
        // The loop's instants k·dt, and a jittered set (a caller with its own clock).
        let mut rng = Rng::new(3);
        let regular: Vec<f64> = (0..3000).map(|k| k as f64 * dt).collect();
        let mut t = 0.0;
        let jittered: Vec<f64> = (0..3000)
            .map(|_| {
                t += dt * rng.uniform_in(0.2, 1.8);
                t
            })
            .collect();
        for times in [&regular, &jittered] {
            let calls = std::sync::Arc::new(std::sync::Mutex::new(Vec::new()));
            let mut s = Sampled::new(
                Box::new(Probe {
                    calls: calls.clone(),
                }),
                period,
                1,
            )
            .unwrap();
            let mut demand = ActuatorDemand::zeros(1);
            let mut held = Vec::new();
            for (n, &t) in times.iter().enumerate() {
                let m = Measurement::default();
                assert_eq!(
                    s.reads_measurement_at(t),
                    reference_instants(period, &times[..=n])
                        .last()
                        .is_some_and(|&(i, _)| i == n),
                    "T_s {period} dt {dt} call {n}"
                );
                // Alternate the two entry points: they must agree.
                if n % 2 == 0 {
                    s.update_into(t, dt, &m, &mut demand);
                } else {
                    demand = s.update(t, dt, &m);
                }
                held.push(demand.get(0));
            }
            let want = reference_instants(period, times);
            let got = calls.lock().unwrap().clone();
            assert_eq!(got.len(), want.len(), "T_s {period} dt {dt}");
            for (&(t, h), &(n, hw)) in got.iter().zip(&want) {
                assert_eq!(t.to_bits(), times[n].to_bits());
                assert_eq!(h.to_bits(), hw.to_bits(), "T_s {period} dt {dt} at {t}");
            }
            // The hold: the demand after call n is the number of samples taken so far.
            let mut count = 0.0;
            let mut next = want.iter().peekable();
            for (n, &d) in held.iter().enumerate() {
                if next.peek().is_some_and(|&&(i, _)| i == n) {
                    count += 1.0;
                    next.next();
                }
                assert_eq!(d.to_bits(), f64::to_bits(count), "call {n}");
            }
        }
    }
}

#[test]
fn pid_update_into_equals_update() {
    let specs = vec![
        spec(Signal::PitchRate, -0.3, 0.1, 0.02, 0.05, 0),
        spec(Signal::HeaveVelocity, 0.2, 0.0, 0.0, 0.05, 0),
        spec(Signal::Pitch, 0.5, 0.3, 0.0, 0.0, 1),
    ];
    let mut a = Pid::new("a", specs.clone(), 2).unwrap();
    let mut b = Pid::new("b", specs, 2).unwrap();
    let mut rng = Rng::new(11);
    let mut out = ActuatorDemand::zeros(2);
    for k in 0..500 {
        let m = Measurement {
            pitch_rad: rng.uniform_in(-0.1, 0.1),
            pitch_rate_rad_s: rng.uniform_in(-0.5, 0.5),
            heave_vel_mps: rng.uniform_in(-0.5, 0.5),
            ..Default::default()
        };
        let t = k as f64 * 0.01;
        let da = a.update(t, 0.01, &m);
        b.update_into(t, 0.01, &m, &mut out);
        assert_eq!(da, out);
        assert_eq!(a.loops(), b.loops());
    }
}
