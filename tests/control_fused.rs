//! The fused PID (one hot record per loop, per-actuator sums over a flat loop list, no
//! per-step zeroing of the demand) gives bit for bit what the per-loop formulation gives: the reference below
//! is the previous `Pid::update_into` (zero the demand, then per loop: signal by kind,
//! derivative, clamp, anti-windup, `demand.add` per target), run side by side over many
//! samples with saturation and every anti-windup scheme active, several loops on one
//! actuator, point signals, signed zeros, varying and zero steps, and non-finite measurements.

use ridecontrol::control::{
    ActuatorDemand, AntiWindup, Controller, ControllerConfig, Measurement, Pid, PidLoopSpec,
    Sampled, Signal,
};
use ridecontrol::rng::Rng;
use ridecontrol::sim::LoopSample;

/// The previous implementation, kept as the reference.
struct RefPid {
    specs: Vec<PidLoopSpec>,
    st: Vec<RefState>,
    samples: Vec<LoopSample>,
    n: usize,
}

#[derive(Clone)]
struct RefState {
    integral: f64,
    derivative: f64,
    y_prev: f64,
    started: bool,
}

impl RefPid {
    fn new(specs: Vec<PidLoopSpec>, n: usize) -> Self {
        let st = vec![
            RefState {
                integral: 0.0,
                derivative: 0.0,
                y_prev: 0.0,
                started: false,
            };
            specs.len()
        ];
        let samples = vec![LoopSample::default(); specs.len()];
        Self {
            specs,
            st,
            samples,
            n,
        }
    }

    fn update(&mut self, dt: f64, y: &Measurement) -> ActuatorDemand {
        let mut demand = ActuatorDemand::zeros(self.n);
        let h = dt.max(0.0);
        for ((spec, st), out) in self
            .specs
            .iter()
            .zip(self.st.iter_mut())
            .zip(self.samples.iter_mut())
        {
            let meas = y.signal(spec.signal);
            let e = spec.setpoint - meas;
            let p = spec.kp * e;
            if st.started {
                let dy = meas - st.y_prev;
                let denom = spec.derivative_filter_s + h;
                if denom > 0.0 {
                    st.derivative =
                        spec.derivative_filter_s / denom * st.derivative - spec.kd / denom * dy;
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
        demand
    }
}

#[allow(clippy::too_many_arguments)]
fn spec(
    signal: Signal,
    targets: &[usize],
    kp: f64,
    ki: f64,
    kd: f64,
    tf: f64,
    aw: AntiWindup,
    lim: (f64, f64),
    bias: f64,
    setpoint: f64,
) -> PidLoopSpec {
    PidLoopSpec {
        name: "l".into(),
        signal,
        targets: targets.to_vec(),
        setpoint,
        kp,
        ki,
        kd,
        derivative_filter_s: tf,
        anti_windup: aw,
        bias_rad: bias,
        output_min_rad: lim.0,
        output_max_rad: lim.1,
    }
}

fn bits(d: &ActuatorDemand) -> Vec<u64> {
    (0..8).map(|i| d.get(i).to_bits()).collect()
}

fn same_samples(a: &[LoopSample], b: &[LoopSample]) -> bool {
    a.iter().zip(b).all(|(x, y)| {
        [x.measured, x.error, x.p, x.i, x.d, x.output]
            .iter()
            .zip([y.measured, y.error, y.p, y.i, y.d, y.output])
            .all(|(p, q)| p.to_bits() == q.to_bits())
    })
}

fn loop_set() -> Vec<PidLoopSpec> {
    let bc = AntiWindup::BackCalculation {
        tracking_time_s: 0.07,
    };
    vec![
        // Strongly saturating PID with each anti-windup on the two T-foils and the tabs.
        spec(
            Signal::PitchRate,
            &[0, 1],
            -3.0,
            2.0,
            0.05,
            0.05,
            AntiWindup::Clamping,
            (-0.26, 0.26),
            0.0,
            0.0,
        ),
        spec(
            Signal::HeaveVelocity,
            &[0, 1],
            0.0,
            0.0,
            0.0,
            0.05,
            AntiWindup::Clamping,
            (-0.26, 0.26),
            0.0,
            0.0,
        ),
        spec(
            Signal::VerticalVelocity { x_m: 1.3 },
            &[2, 3],
            4.0,
            5.0,
            0.0,
            0.0,
            bc,
            (-0.13, 0.13),
            0.01,
            0.02,
        ),
        spec(
            Signal::Pitch,
            &[3, 2],
            -6.0,
            -8.0,
            -0.3,
            0.0,
            AntiWindup::None,
            (-0.1, 0.05),
            -0.02,
            0.0,
        ),
        spec(
            Signal::VerticalAcceleration { x_m: -1.7 },
            &[1],
            0.2,
            1.0,
            0.01,
            0.02,
            AntiWindup::Clamping,
            (-0.05, 0.2),
            0.0,
            -0.1,
        ),
        spec(
            Signal::VerticalDisplacement { x_m: 0.4 },
            &[0, 3, 4],
            -2.0,
            0.5,
            0.0,
            0.05,
            bc,
            (-0.2, 0.2),
            0.0,
            0.0,
        ),
        spec(
            Signal::HeaveAcceleration,
            &[4],
            -0.0,
            0.0,
            -0.0,
            0.0,
            AntiWindup::Clamping,
            (-0.2, 0.2),
            0.0,
            0.0,
        ),
        spec(
            Signal::PitchAcceleration,
            &[1, 4],
            0.05,
            0.3,
            0.0,
            0.01,
            AntiWindup::None,
            (-0.2, 0.2),
            0.0,
            0.0,
        ),
        spec(
            Signal::Heave,
            &[2],
            10.0,
            20.0,
            1.0,
            0.03,
            AntiWindup::Clamping,
            (-0.02, 0.02),
            0.0,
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
    // Signed zeros now and then (e − 0, kp·(−0), sums of zeros).
    if k.is_multiple_of(13) {
        m.heave_vel_mps = -0.0;
        m.pitch_rate_rad_s = 0.0;
    }
    if k.is_multiple_of(17) {
        m.pitch_rad = -0.0;
        m.heave_m = -0.0;
    }
    m
}

#[test]
fn fused_pid_equals_the_per_loop_formulation_bit_for_bit() {
    let mut rng = Rng::new(2026);
    for &n in &[5usize, 8] {
        let specs = loop_set();
        let mut pid = Pid::new("p", specs.clone(), n).unwrap();
        let mut reference = RefPid::new(specs, n);
        let mut out = ActuatorDemand::zeros(n);
        let (mut saturated, mut unsaturated) = (0u32, 0u32);
        for k in 0..20_000u32 {
            // Slow amplitude swings drive the loops in and out of saturation.
            let scale = 0.2 + 3.0 * (f64::from(k) * 2e-3).sin().abs();
            let m = measurement(&mut rng, k, scale);
            let h = match k % 23 {
                0 => 0.0,
                1 => -0.01,
                2 => 0.0125,
                _ => 0.01,
            };
            let want = reference.update(h, &m);
            pid.update_into(m.t_s, h, &m, &mut out);
            assert_eq!(bits(&out), bits(&want), "n {n} sample {k}");
            assert_eq!(out.len(), want.len());
            assert!(
                same_samples(pid.loops(), &reference.samples),
                "n {n} sample {k}"
            );
            for (l, s) in pid.loops().iter().zip(pid.specs()) {
                let at_limit = l.output.to_bits() == s.output_min_rad.to_bits()
                    || l.output.to_bits() == s.output_max_rad.to_bits();
                if at_limit {
                    saturated += 1;
                } else {
                    unsaturated += 1;
                }
            }
        }
        // Both regimes were visited (the anti-windup branches ran).
        assert!(
            saturated > 10_000 && unsaturated > 10_000,
            "{saturated} {unsaturated}"
        );
        // After a reset, the same again from the start.
        pid.reset();
        let mut reference = RefPid::new(loop_set(), n);
        for k in 0..500u32 {
            let m = measurement(&mut rng, k, 2.0);
            let want = reference.update(0.01, &m);
            pid.update_into(m.t_s, 0.01, &m, &mut out);
            assert_eq!(bits(&out), bits(&want), "after reset, sample {k}");
        }
    }
}

#[test]
fn fused_pid_propagates_non_finite_measurements_like_the_reference() {
    let specs = loop_set();
    let mut pid = Pid::new("p", specs.clone(), 5).unwrap();
    let mut reference = RefPid::new(specs, 5);
    let mut rng = Rng::new(5);
    let mut out = ActuatorDemand::zeros(5);
    for k in 0..300u32 {
        let mut m = measurement(&mut rng, k, 1.0);
        match k % 9 {
            3 => m.pitch_rate_rad_s = f64::NAN,
            5 => m.heave_m = f64::INFINITY,
            7 => m.pitch_acc_rad_s2 = f64::NEG_INFINITY,
            _ => {}
        }
        let want = reference.update(0.01, &m);
        pid.update_into(m.t_s, 0.01, &m, &mut out);
        assert_eq!(bits(&out), bits(&want), "sample {k}");
        assert!(same_samples(pid.loops(), &reference.samples), "{k}");
    }
}

#[test]
fn sampled_pid_built_from_a_file_equals_the_dyn_wrapped_one() {
    // `ControllerConfig::build` holds the PID as `Sampled<Pid>` (static inner call); the
    // same PID behind `Sampled<dyn Controller>` must give the same demands at every call,
    // for a period that is not a multiple of the calls' step.
    let specs = loop_set();
    let fast = Sampled::new(Box::new(Pid::new("p", specs.clone(), 5).unwrap()), 0.03, 5).unwrap();
    let inner: Box<dyn Controller> = Box::new(Pid::new("p", specs, 5).unwrap());
    let slow: Sampled = Sampled::new(inner, 0.03, 5).unwrap();
    let (mut fast, mut slow): (Box<dyn Controller>, Box<dyn Controller>) =
        (Box::new(fast), Box::new(slow));
    let mut rng = Rng::new(9);
    let (mut a, mut b) = (ActuatorDemand::zeros(5), ActuatorDemand::zeros(5));
    for k in 0..3000u32 {
        let m = measurement(&mut rng, k, 1.5);
        let t = f64::from(k) * 0.01;
        assert_eq!(fast.reads_measurement_at(t), slow.reads_measurement_at(t));
        fast.update_into(t, 0.01, &m, &mut a);
        slow.update_into(t, 0.01, &m, &mut b);
        assert_eq!(bits(&a), bits(&b), "call {k}");
        assert!(same_samples(fast.loops(), slow.loops()));
    }
    // And the configured controller is such a wrapper (a smoke check of the file path).
    let cfg: ControllerConfig = serde_json::from_str(
        r#"{"type": "pid", "sample_rate_hz": 50, "loops": [
            {"actuators": ["a"], "signal": "pitch_rate", "kp": -0.3, "ki": 0.1}]}"#,
    )
    .unwrap();
    let infos = vec![ridecontrol::actuators::ActuatorInfo {
        name: "a".into(),
        kind: ridecontrol::actuators::ActuatorKind::Tfoil,
        limits: ridecontrol::actuators::ServoLimits {
            min_rad: -0.26,
            max_rad: 0.26,
            rate_rad_s: 1.0,
            time_constant_s: 0.02,
            bias_rad: 0.0,
        },
        x_m: 1.0,
        y_m: 0.0,
    }];
    let c = cfg.build(&infos).unwrap();
    assert_eq!(c.sample_period_s(), Some(1.0 / 50.0));
}
