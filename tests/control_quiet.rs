//! The PID's quiet path and the sampled wrapper's division-free next index change no bit.
//!
//! - Idle loops (no gains, zero bias, 0 within the limits) are left out of the per-actuator
//!   sums and only check their measurement; proportional loops (`ki = kd = 0`, no
//!   back-calculation) skip their integrator and derivative updates; loop samples are formed
//!   from the loop state when asked for. A reference written from the documented update
//!   (every loop, every term, the samples written per step) is run side by side: demand and
//!   sample bits agree at every step, with signed zeros, zero and negative steps, saturation,
//!   and non-finite or overflowing errors and differences (which end the quiet path).
//! - A loop with zero gains but a bias, or with 0 outside its limits, still drives its
//!   actuators.
//! - `Sampled`'s next sample index, formed by a comparison where it can be, is the documented
//!   `max(floor((t + 1e-9 T_s)/T_s) + 1, k + 1)` for ordinary and extreme periods and times.

use ridecontrol::control::{
    ActuatorDemand, AntiWindup, Controller, Measurement, Pid, PidLoopSpec, Sampled, Signal,
};
use ridecontrol::rng::Rng;
use ridecontrol::sim::LoopSample;

/// Every loop updated in full, as [`Pid`]'s documentation states the update.
struct Reference {
    specs: Vec<PidLoopSpec>,
    /// (integral, derivative, previous measurement, started) per loop.
    state: Vec<(f64, f64, f64, bool)>,
    samples: Vec<[f64; 6]>,
    n: usize,
}

impl Reference {
    fn new(specs: &[PidLoopSpec], n: usize) -> Self {
        Self {
            specs: specs.to_vec(),
            state: vec![(0.0, 0.0, 0.0, false); specs.len()],
            samples: vec![[0.0; 6]; specs.len()],
            n,
        }
    }

    fn update(&mut self, dt: f64, y: &Measurement) -> Vec<u64> {
        let h = dt.max(0.0);
        let mut outputs = Vec::new();
        for ((s, st), out) in self
            .specs
            .iter()
            .zip(&mut self.state)
            .zip(&mut self.samples)
        {
            let (integral, derivative, y_prev, started) = st;
            let meas = y.signal(s.signal);
            let e = s.setpoint - meas;
            let p = s.kp * e;
            if *started {
                let denom = s.derivative_filter_s + h;
                if denom > 0.0 {
                    let a = s.derivative_filter_s / denom;
                    let b = s.kd / denom;
                    *derivative = a * *derivative - b * (meas - *y_prev);
                }
            } else {
                *started = true;
                *derivative = 0.0;
            }
            *y_prev = meas;
            let (i, d) = (*integral, *derivative);
            let v = s.bias_rad + p + i + d;
            let u = v.clamp(s.output_min_rad, s.output_max_rad);
            let di = s.ki * h * e;
            *integral = match s.anti_windup {
                AntiWindup::None => i + di,
                AntiWindup::Clamping => {
                    let out =
                        (v > s.output_max_rad && di > 0.0) || (v < s.output_min_rad && di < 0.0);
                    if out {
                        i
                    } else {
                        i + di
                    }
                }
                AntiWindup::BackCalculation { tracking_time_s } => {
                    i + (di + h / tracking_time_s * (u - v))
                }
            };
            *out = [meas, e, p, i, d, u];
            outputs.push(u);
        }
        (0..8)
            .map(|k| {
                let mut sum = 0.0;
                if k < self.n {
                    for (s, &u) in self.specs.iter().zip(&outputs) {
                        for _ in s.targets.iter().filter(|&&t| t == k) {
                            sum += u;
                        }
                    }
                }
                f64::to_bits(sum)
            })
            .collect()
    }
}

fn bits(d: &ActuatorDemand) -> Vec<u64> {
    (0..8).map(|i| d.get(i).to_bits()).collect()
}

fn sample_bits(s: &LoopSample) -> [u64; 6] {
    [s.measured, s.error, s.p, s.i, s.d, s.output].map(f64::to_bits)
}

#[allow(clippy::too_many_arguments)]
fn spec(
    signal: Signal,
    targets: &[usize],
    gains: (f64, f64, f64),
    tf: f64,
    aw: AntiWindup,
    lim: (f64, f64),
    bias: f64,
    setpoint: f64,
) -> PidLoopSpec {
    PidLoopSpec {
        name: format!("{signal:?}"),
        signal,
        targets: targets.to_vec(),
        setpoint,
        kp: gains.0,
        ki: gains.1,
        kd: gains.2,
        derivative_filter_s: tf,
        anti_windup: aw,
        bias_rad: bias,
        output_min_rad: lim.0,
        output_max_rad: lim.1,
    }
}

/// Idle, proportional and full loops over 5 actuators, sharing actuators in every mix.
fn loop_set() -> Vec<PidLoopSpec> {
    let bc = AntiWindup::BackCalculation {
        tracking_time_s: 0.05,
    };
    let cl = AntiWindup::Clamping;
    let zero = (0.0, 0.0, 0.0);
    vec![
        // Idle: zero gains (also −0), bias ±0, 0 at or inside the limits, every scheme.
        spec(
            Signal::HeaveVelocity,
            &[0, 1],
            zero,
            0.05,
            cl,
            (-0.26, 0.26),
            0.0,
            0.0,
        ),
        spec(
            Signal::PitchRate,
            &[0, 1],
            (-0.0, 0.0, -0.0),
            0.0,
            bc,
            (-0.1, 0.1),
            -0.0,
            0.3,
        ),
        spec(
            Signal::Heave,
            &[2],
            zero,
            0.05,
            AntiWindup::None,
            (0.0, 0.2),
            0.0,
            -0.2,
        ),
        spec(Signal::Pitch, &[3], zero, 0.0, cl, (-0.2, -0.0), 0.0, 0.0),
        spec(
            Signal::VerticalAcceleration { x_m: 1.2 },
            &[4, 2],
            zero,
            0.02,
            bc,
            (-0.0, 0.3),
            0.0,
            0.0,
        ),
        // Proportional: P only (saturating), a zero-gain loop with a bias, one with 0 outside
        // its limits, one on a point signal with a set-point.
        spec(
            Signal::PitchRate,
            &[0, 1],
            (-3.0, 0.0, 0.0),
            0.05,
            cl,
            (-0.26, 0.26),
            0.0,
            0.0,
        ),
        spec(
            Signal::PitchRate,
            &[2, 3],
            (3.0, -0.0, 0.0),
            0.05,
            AntiWindup::None,
            (-0.13, 0.13),
            0.01,
            0.0,
        ),
        spec(
            Signal::HeaveVelocity,
            &[3],
            zero,
            0.05,
            cl,
            (-0.2, 0.2),
            0.03,
            0.0,
        ),
        spec(
            Signal::HeaveAcceleration,
            &[4],
            zero,
            0.05,
            cl,
            (0.01, 0.05),
            0.0,
            0.0,
        ),
        spec(
            Signal::VerticalVelocity { x_m: -1.5 },
            &[1, 4],
            (0.7, 0.0, 0.0),
            0.0,
            cl,
            (-0.05, 0.2),
            -0.02,
            0.1,
        ),
        // Full: integral, derivative, back-calculation without gains but a bias (not idle).
        spec(
            Signal::Pitch,
            &[0, 3],
            (-6.0, -8.0, -0.3),
            0.02,
            AntiWindup::None,
            (-0.1, 0.05),
            0.0,
            0.0,
        ),
        spec(
            Signal::PitchAcceleration,
            &[2],
            (0.05, 0.3, 0.01),
            0.01,
            cl,
            (-0.2, 0.2),
            0.0,
            0.0,
        ),
        spec(
            Signal::HeaveVelocity,
            &[4],
            zero,
            0.05,
            bc,
            (-0.2, 0.2),
            0.02,
            0.0,
        ),
    ]
}

fn measurement(rng: &mut Rng, k: u32, scale: f64) -> Measurement {
    let mut m = Measurement {
        t_s: f64::from(k) * 0.01,
        heave_m: scale * rng.uniform_in(-0.2, 0.2),
        heave_vel_mps: scale * rng.uniform_in(-0.5, 0.5),
        heave_acc_mps2: scale * rng.uniform_in(-3.0, 3.0),
        pitch_rad: scale * rng.uniform_in(-0.1, 0.1),
        pitch_rate_rad_s: scale * rng.uniform_in(-0.6, 0.6),
        pitch_acc_rad_s2: scale * rng.uniform_in(-4.0, 4.0),
        ..Default::default()
    };
    // Signed zeros now and then (0·e, sums of zeros, −0 errors).
    if k.is_multiple_of(7) {
        m.heave_vel_mps = -0.0;
        m.pitch_rate_rad_s = 0.0;
        m.pitch_rad = -0.0;
    }
    if k.is_multiple_of(11) {
        m.heave_m = -0.2;
        m.pitch_rate_rad_s = 0.3;
    }
    m
}

fn step_of(k: u32) -> f64 {
    match k % 19 {
        0 => 0.0,
        1 => -0.01,
        2 => 0.0125,
        _ => 0.01,
    }
}

/// Run `pid` and the reference over `measurements`, comparing demand and samples each step
/// (`name` labels the failure).
fn compare(
    name: &str,
    pid: &mut Pid,
    reference: &mut Reference,
    measurements: &[(f64, Measurement)],
) {
    let mut out = ActuatorDemand::zeros(reference.n);
    for (k, (h, m)) in measurements.iter().enumerate() {
        let want = reference.update(*h, m);
        pid.update_into(m.t_s, *h, m, &mut out);
        assert_eq!(bits(&out), want, "{name}: demand at sample {k}");
        for (l, (got, want)) in pid.loops().iter().zip(&reference.samples).enumerate() {
            assert_eq!(
                sample_bits(got),
                want.map(f64::to_bits),
                "{name}: loop {l} sample {k}"
            );
        }
    }
}

#[test]
fn quiet_loops_give_the_full_updates_bits() {
    let mut rng = Rng::new(77);
    for n in [5usize, 8] {
        let specs = loop_set();
        let mut pid = Pid::new("p", specs.clone(), n).unwrap();
        let mut reference = Reference::new(&specs, n);
        let ms: Vec<(f64, Measurement)> = (0..20_000u32)
            .map(|k| {
                let scale = 0.2 + 3.0 * (f64::from(k) * 2e-3).sin().abs();
                (step_of(k), measurement(&mut rng, k, scale))
            })
            .collect();
        compare("", &mut pid, &mut reference, &ms);
        // After a reset, the same from the start (the quiet path is back).
        pid.reset();
        let mut reference = Reference::new(&specs, n);
        compare("", &mut pid, &mut reference, &ms[..2000]);
    }
}

#[test]
fn non_finite_or_overflowing_values_end_the_quiet_path_with_the_same_bits() {
    // Each case: from sample 50 on, one input goes bad in one way; the loops on it (idle,
    // proportional and full ones) must then follow the full update (NaN in an integrator
    // or derivative stays), and so must every other loop.
    type Spoil = fn(&mut Measurement, u32);
    let cases: [(&str, Spoil); 6] = [
        ("nan heave velocity", |m, _| m.heave_vel_mps = f64::NAN),
        ("inf pitch rate", |m, _| m.pitch_rate_rad_s = f64::INFINITY),
        ("-inf heave", |m, _| m.heave_m = f64::NEG_INFINITY),
        // A finite measurement whose error r − y overflows (set-point 0.3 on this loop: no,
        // so the difference overflows instead: ±MAX alternating).
        ("overflowing difference", |m, k| {
            m.pitch_rate_rad_s = if k % 2 == 0 { f64::MAX } else { -f64::MAX }
        }),
        ("overflowing error", |m, _| m.heave_m = -f64::MAX),
        ("nan once", |m, k| {
            if k == 50 {
                m.heave_acc_mps2 = f64::NAN;
            }
        }),
    ];
    let mut specs = loop_set();
    // Make the error of the heave loop overflow for heave = −MAX: set-point MAX.
    specs[2].setpoint = f64::MAX;
    // The whole set, and each loop alone (in the set, another loop may end the quiet path
    // first and hide a loop's own check).
    let sets: Vec<Vec<PidLoopSpec>> = std::iter::once(specs.clone())
        .chain(specs.iter().map(|s| vec![s.clone()]))
        .collect();
    for ((name, spoil), specs) in cases.iter().flat_map(|c| sets.iter().map(move |s| (c, s))) {
        let mut rng = Rng::new(3);
        let mut pid = Pid::new("p", specs.clone(), 5).unwrap();
        let mut reference = Reference::new(specs, 5);
        let ms: Vec<(f64, Measurement)> = (0..400u32)
            .map(|k| {
                let mut m = measurement(&mut rng, k, 1.0);
                if k >= 50 {
                    spoil(&mut m, k);
                }
                (0.01, m)
            })
            .collect();
        compare(name, &mut pid, &mut reference, &ms);
    }
    // An infinite step (0·∞ in the integrators) likewise.
    let mut rng = Rng::new(4);
    let mut pid = Pid::new("p", specs.clone(), 5).unwrap();
    let mut reference = Reference::new(&specs, 5);
    let ms: Vec<(f64, Measurement)> = (0..200u32)
        .map(|k| {
            let h = if k == 30 { f64::INFINITY } else { 0.01 };
            (h, measurement(&mut rng, k, 1.0))
        })
        .collect();
    compare("", &mut pid, &mut reference, &ms);
}

#[test]
fn zero_gain_loops_with_a_bias_or_offset_limits_drive_their_actuators() {
    let cl = AntiWindup::Clamping;
    let zero = (0.0, 0.0, 0.0);
    let specs = vec![
        // Bias 0.02 rad, no gains: 0.02 on actuators 0 and 1.
        spec(
            Signal::Heave,
            &[0, 1],
            zero,
            0.05,
            cl,
            (-0.2, 0.2),
            0.02,
            0.0,
        ),
        // No bias, limits [0.01, 0.05]: the clamp gives 0.01 on actuator 2.
        spec(Signal::Pitch, &[2], zero, 0.05, cl, (0.01, 0.05), 0.0, 0.0),
        // Idle (adds nothing) on actuators 1 and 2.
        spec(
            Signal::PitchRate,
            &[1, 2],
            zero,
            0.05,
            cl,
            (-0.2, 0.2),
            0.0,
            0.0,
        ),
    ];
    let mut pid = Pid::new("p", specs, 3).unwrap();
    let mut rng = Rng::new(8);
    for k in 0..100 {
        let m = measurement(&mut rng, k, 1.0);
        let d = pid.update(m.t_s, 0.01, &m);
        assert_eq!(bits(&d)[..3], [0.02f64, 0.02, 0.01].map(f64::to_bits));
        let outputs: Vec<f64> = pid.loops().iter().map(|l| l.output).collect();
        assert_eq!(outputs, [0.02, 0.01, 0.0]);
        assert_eq!(pid.loops()[2].output.to_bits(), 0.0f64.to_bits());
    }
}

#[test]
fn loop_samples_are_formed_when_asked_for() {
    let specs = loop_set();
    let mut rng = Rng::new(21);
    let mut pid = Pid::new("p", specs.clone(), 5).unwrap();
    let mut reference = Reference::new(&specs, 5);
    // Before any update: names and signals, values zero.
    assert!(pid
        .loops()
        .iter()
        .all(|l| sample_bits(l) == [0; 6] && !l.name.is_empty() && !l.signal.is_empty()));
    let mut out = ActuatorDemand::zeros(5);
    for k in 0..3000u32 {
        let m = measurement(&mut rng, k, 2.0);
        let h = step_of(k);
        let want = reference.update(h, &m);
        pid.update_into(m.t_s, h, &m, &mut out);
        assert_eq!(bits(&out), want, "{k}");
        // Read now and then only (a log every few steps), twice in a row, or from a clone.
        if k % 7 == 3 {
            let a: Vec<[u64; 6]> = pid.loops().iter().map(sample_bits).collect();
            let b: Vec<[u64; 6]> = pid.loops().iter().map(sample_bits).collect();
            let w: Vec<[u64; 6]> = reference
                .samples
                .iter()
                .map(|s| s.map(f64::to_bits))
                .collect();
            assert_eq!(a, w, "{k}");
            assert_eq!(b, w, "{k}");
        }
        if k % 101 == 0 {
            let c = pid.clone();
            assert_eq!(c, pid);
            let cs: Vec<[u64; 6]> = c.loops().iter().map(sample_bits).collect();
            let w: Vec<[u64; 6]> = reference
                .samples
                .iter()
                .map(|s| s.map(f64::to_bits))
                .collect();
            assert_eq!(cs, w, "clone at {k}");
            let names: Vec<&str> = c.loops().iter().map(|l| l.name.as_str()).collect();
            let want: Vec<&str> = specs.iter().map(|s| s.name.as_str()).collect();
            assert_eq!(names, want);
        }
    }
    pid.loops();
    pid.reset();
    assert!(pid.loops().iter().all(|l| sample_bits(l) == [0; 6]));
}

/// A controller that does not override `update_into_copy` (the trait's default).
struct Plain(Pid);

impl Controller for Plain {
    fn name(&self) -> &str {
        "plain"
    }
    fn update(&mut self, t: f64, dt: f64, y: &Measurement) -> ActuatorDemand {
        self.0.update(t, dt, y)
    }
    fn reset(&mut self) {
        self.0.reset();
    }
}

#[test]
fn update_into_copy_writes_the_update_into_demand_twice() {
    let specs = loop_set();
    let mut a = Pid::new("a", specs.clone(), 5).unwrap();
    let mut b = Pid::new("b", specs.clone(), 5).unwrap();
    let mut c = Plain(Pid::new("c", specs, 5).unwrap());
    let mut rng = Rng::new(2);
    let zeros = ActuatorDemand::zeros(5);
    let (mut x, mut y, mut z, mut v, mut w) = (zeros, zeros, zeros, zeros, zeros);
    for k in 0..500u32 {
        let m = measurement(&mut rng, k, 1.5);
        a.update_into(m.t_s, 0.01, &m, &mut x);
        b.update_into_copy(m.t_s, 0.01, &m, &mut y, &mut z);
        c.update_into_copy(m.t_s, 0.01, &m, &mut v, &mut w);
        for d in [&y, &z, &v, &w] {
            assert_eq!(bits(d), bits(&x), "{k}");
            assert_eq!(d.len(), x.len());
        }
    }
}

/// The documented sample instants: first call with `t + 1e-9 T_s >= k T_s`, next index
/// `max(floor((t + 1e-9 T_s)/T_s) + 1, k + 1)`; (call index, h) per sample.
fn documented_instants(period: f64, times: &[f64]) -> Vec<(usize, u64)> {
    let mut next_k = 0u64;
    let mut last: Option<f64> = None;
    let mut out = Vec::new();
    for (n, &t) in times.iter().enumerate() {
        let x = t + 1e-9 * period;
        if x >= next_k as f64 * period {
            let h = last.map_or(period, |l| t - l);
            out.push((n, h.to_bits()));
            last = Some(t);
            let q = x / period;
            // floor, saturating at 0 for NaN and negatives and at u64::MAX (the cast).
            let k = q.floor() as u64;
            next_k = k.wrapping_add(1).max(next_k + 1);
        }
    }
    out
}

/// Records the calls' dt (bits).
struct Probe(std::sync::Arc<std::sync::Mutex<Vec<u64>>>);

impl Controller for Probe {
    fn name(&self) -> &str {
        "probe"
    }
    fn update(&mut self, _t: f64, dt: f64, _y: &Measurement) -> ActuatorDemand {
        self.0.lock().unwrap().push(dt.to_bits());
        ActuatorDemand::zeros(1)
    }
    fn reset(&mut self) {}
}

#[test]
fn sampled_next_index_is_the_documented_formula_for_extreme_periods_and_times() {
    let mut rng = Rng::new(12);
    let periods = [
        0.01,
        1.0 / 3.0,
        1.0 / 70.0,
        1e-9,
        1e-199,
        1e-200,
        1.5e-201,
        1e-300,
        1e199,
        1e200,
        3e200,
        1e300,
    ];
    for &period in &periods {
        // The steps at multiples of the period and just off them, at fractions and
        // multiples of it, near 2^53 periods, negative, non-finite, and jumps.
        let mut times: Vec<f64> = Vec::new();
        for k in 0..200 {
            times.push(k as f64 * period);
        }
        for k in 0..200 {
            let t = (200 + k) as f64 * period;
            times.push(t * (1.0 + rng.uniform_in(-3e-9, 3e-9)));
        }
        for k in 0..200 {
            times.push((400.0 + k as f64 * 0.37) * period);
        }
        // A sample, then calls just below the instant two periods on (the next index is
        // then decided by the last units of the quotient), then one in between.
        for j in 0..40 {
            let m = (700 + 3 * j) as f64;
            times.push((m - 1.0) * period);
            let edge = (m + 1.0) * period - 1e-9 * period;
            let ulps = j % 5;
            times.push(f64::from_bits(edge.to_bits() - ulps));
            times.push((m + 1.5) * period);
        }
        times.push(-period);
        times.push(2.0e3 * period);
        let big = 9_007_199_254_740_000.0 * period;
        for k in 0..40 {
            times.push(big + k as f64 * period);
        }
        times.push(f64::NAN);
        times.push(big * 4.0);
        times.push(f64::NEG_INFINITY);
        times.push(big * 8.0);
        // (No time whose quotient reaches u64::MAX: the index `+ 1` would overflow, a
        // limit of the formula, not of the shortcut.)
        times.retain(|t| t.is_nan() || t.is_infinite() && *t < 0.0 || (t / period).abs() < 1e18);
        let calls = std::sync::Arc::new(std::sync::Mutex::new(Vec::new()));
        let mut s = Sampled::new(Box::new(Probe(calls.clone())), period, 1).unwrap();
        let mut due = Vec::new();
        let mut demand = ActuatorDemand::zeros(1);
        for (n, &t) in times.iter().enumerate() {
            if s.reads_measurement_at(t) {
                due.push(n);
            }
            s.update_into(t, 0.0, &Measurement::default(), &mut demand);
        }
        let want = documented_instants(period, &times);
        let got = calls.lock().unwrap().clone();
        assert_eq!(
            due,
            want.iter().map(|w| w.0).collect::<Vec<_>>(),
            "T_s {period:e}"
        );
        assert_eq!(
            got,
            want.iter().map(|w| w.1).collect::<Vec<_>>(),
            "T_s {period:e}"
        );
    }
}
