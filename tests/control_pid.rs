//! Controller tests: PID known answers, anti-windup, zero-order hold, signals, configuration.

use approx::assert_relative_eq;
use ridecontrol::actuators::{ActuatorSet, ActuatorsConfig};
use ridecontrol::control::{
    ActuatorDemand, AntiWindup, Controller, ControllerConfig, Measurement, Pid, PidLoopSpec,
    Sampled, Signal, SignalSet,
};

fn spec(kp: f64, ki: f64, kd: f64, tf: f64, aw: AntiWindup, lim: f64) -> PidLoopSpec {
    PidLoopSpec {
        name: "l".into(),
        signal: Signal::Heave,
        targets: vec![0],
        setpoint: 0.0,
        kp,
        ki,
        kd,
        derivative_filter_s: tf,
        anti_windup: aw,
        bias_rad: 0.0,
        output_min_rad: -lim,
        output_max_rad: lim,
    }
}

fn heave(y: f64) -> Measurement {
    Measurement {
        heave_m: y,
        ..Default::default()
    }
}

#[test]
fn p_only_is_gain_times_error_with_bias_and_limits() {
    let mut s = spec(2.0, 0.0, 0.0, 0.0, AntiWindup::Clamping, 0.2);
    s.bias_rad = 0.01;
    s.setpoint = 0.05;
    let mut pid = Pid::new("p", vec![s], 1).unwrap();
    let d = pid.update(0.0, 0.01, &heave(0.02));
    assert_relative_eq!(d.get(0), 0.01 + 2.0 * (0.05 - 0.02), max_relative = 1e-14);
    let l = &pid.loops()[0];
    assert_relative_eq!(l.error, 0.03, max_relative = 1e-12);
    assert_relative_eq!(l.p, 0.06, max_relative = 1e-12);
    assert_relative_eq!(l.output, l.p + l.i + l.d + 0.01, max_relative = 1e-14);
    assert_eq!(l.signal, "heave");
    // Saturates at the output limit.
    let d = pid.update(0.01, 0.01, &heave(-1.0));
    assert_relative_eq!(d.get(0), 0.2, max_relative = 1e-14);
}

#[test]
fn integral_of_a_constant_error_is_a_ramp() {
    let (ki, h, e) = (0.5, 0.01, 0.1);
    let mut pid = Pid::new(
        "i",
        vec![spec(0.0, ki, 0.0, 0.0, AntiWindup::Clamping, 10.0)],
        1,
    )
    .unwrap();
    for n in 0..500 {
        let d = pid.update(n as f64 * h, h, &heave(-e));
        assert_relative_eq!(
            d.get(0),
            n as f64 * ki * h * e,
            max_relative = 1e-9,
            epsilon = 1e-15
        );
    }
}

#[test]
fn derivative_of_a_ramp_through_the_filter() {
    let (kd, tf, h, c) = (0.3, 0.05, 0.01, 2.0);
    let mut pid = Pid::new(
        "d",
        vec![spec(0.0, 0.0, kd, tf, AntiWindup::Clamping, 10.0)],
        1,
    )
    .unwrap();
    let a = tf / (tf + h);
    for n in 0..300 {
        let t = n as f64 * h;
        let d = pid.update(t, h, &heave(c * t));
        // D_n = −kd c (1 − a^n): the backward-Euler filter's exact discrete answer…
        let expected = -kd * c * (1.0 - a.powi(n));
        assert_relative_eq!(d.get(0), expected, max_relative = 1e-9, epsilon = 1e-15);
        // …close to the continuous −kd c (1 − e^{−t/T_f}) (one-step backward-Euler error).
        if n > 0 {
            let cont = -kd * c * (1.0 - (-t / tf).exp());
            assert!((d.get(0) - cont).abs() < kd * c * h / tf);
        }
    }
    // Unfiltered: the exact slope from the second sample on.
    let mut pid = Pid::new(
        "d0",
        vec![spec(0.0, 0.0, kd, 0.0, AntiWindup::Clamping, 10.0)],
        1,
    )
    .unwrap();
    pid.update(0.0, h, &heave(0.0));
    let d = pid.update(h, h, &heave(c * h));
    assert_relative_eq!(d.get(0), -kd * c, max_relative = 1e-12);
}

/// Time for the output to leave its upper limit after the error reverses.
fn recovery_time(aw: AntiWindup) -> f64 {
    let (ki, h, lim) = (1.0, 0.01, 0.1);
    let mut pid = Pid::new("aw", vec![spec(0.0, ki, 0.0, 0.0, aw, lim)], 1).unwrap();
    let mut t = 0.0;
    for _ in 0..500 {
        pid.update(t, h, &heave(-1.0)); // e = +1 for 5 s: saturates high
        t += h;
    }
    let t_rev = t;
    loop {
        let d = pid.update(t, h, &heave(1.0));
        if d.get(0) < lim - 1e-12 {
            return t - t_rev;
        }
        t += h;
        assert!(t - t_rev < 60.0, "never recovered");
    }
}

#[test]
fn anti_windup_recovers_from_saturation() {
    let h = 0.01;
    let clamp = recovery_time(AntiWindup::Clamping);
    let back = recovery_time(AntiWindup::BackCalculation {
        tracking_time_s: 0.2,
    });
    let none = recovery_time(AntiWindup::None);
    assert!(clamp <= 2.0 * h + 1e-9, "clamping took {clamp}");
    // Back-calculation holds I at u_max + ki T_t: recovery ≈ T_t.
    assert!(
        back <= 0.2 + 2.0 * h && back >= 0.1,
        "back-calculation took {back}"
    );
    // Without protection the integrator wound up to ki·5 s = 5 ≫ 0.1.
    assert!(none > 4.5, "no anti-windup took {none}");
}

/// Records the times and dt it was sampled at.
struct Probe {
    calls: std::sync::Arc<std::sync::Mutex<Vec<(f64, f64)>>>,
}

impl Controller for Probe {
    fn name(&self) -> &str {
        "probe"
    }
    fn update(&mut self, t: f64, dt: f64, _y: &Measurement) -> ActuatorDemand {
        self.calls.lock().unwrap().push((t, dt));
        let mut d = ActuatorDemand::zeros(1);
        d.set(0, t);
        d
    }
    fn reset(&mut self) {}
}

#[test]
fn zero_order_hold_samples_at_its_own_rate() {
    let calls = std::sync::Arc::new(std::sync::Mutex::new(Vec::new()));
    let probe = Probe {
        calls: calls.clone(),
    };
    let mut c: Box<dyn Controller> = Box::new(Sampled::new(Box::new(probe), 0.02, 1).unwrap());
    let dt = 0.005;
    let mut held = Vec::new();
    for n in 0..200 {
        let t = n as f64 * dt;
        held.push(c.update(t, dt, &Measurement::default()).get(0));
    }
    let calls = calls.lock().unwrap();
    assert_eq!(calls.len(), 50);
    for (k, &(t, h)) in calls.iter().enumerate() {
        assert_relative_eq!(t, k as f64 * 0.02, epsilon = 1e-12);
        assert_relative_eq!(h, 0.02, epsilon = 1e-12);
    }
    // Held between samples: the output changes only every 4 steps.
    for (n, h) in held.iter().enumerate() {
        assert_relative_eq!(*h, (n / 4) as f64 * 0.02, epsilon = 1e-12);
    }
}

#[test]
fn zero_order_hold_with_a_non_multiple_period() {
    let calls = std::sync::Arc::new(std::sync::Mutex::new(Vec::new()));
    let probe = Probe {
        calls: calls.clone(),
    };
    let mut c = Sampled::new(Box::new(probe), 0.013, 1).unwrap();
    let dt = 0.005;
    for n in 0..2000 {
        c.update(n as f64 * dt, dt, &Measurement::default());
    }
    let calls = calls.lock().unwrap();
    // Sample k at the first step with t ≥ k·0.013.
    for (k, &(t, _)) in calls.iter().enumerate() {
        let due = k as f64 * 0.013;
        assert!(t >= due - 1e-12 && t < due + dt, "sample {k} at {t}");
    }
    assert_eq!(calls.len(), (1999.0 * dt / 0.013) as usize + 1);
}

#[test]
fn signals_at_a_point_use_the_pitch_convention() {
    let y = Measurement {
        heave_m: 0.1,
        heave_vel_mps: 0.2,
        heave_acc_mps2: 0.3,
        pitch_rad: 0.01,
        pitch_rate_rad_s: 0.02,
        pitch_acc_rad_s2: 0.03,
        ..Default::default()
    };
    // Bow down positive: a point forward of the origin moves down with positive pitch.
    assert_relative_eq!(
        y.signal(Signal::VerticalDisplacement { x_m: 10.0 }),
        0.1 - 0.1,
        epsilon = 1e-15
    );
    assert_relative_eq!(
        y.signal(Signal::VerticalVelocity { x_m: 10.0 }),
        0.2 - 0.2,
        epsilon = 1e-15
    );
    assert_relative_eq!(
        y.signal(Signal::VerticalAcceleration { x_m: -5.0 }),
        0.3 + 0.15,
        max_relative = 1e-14
    );
    assert_relative_eq!(y.signal(Signal::PitchRate), 0.02);
}

fn actuators() -> ActuatorSet {
    let c: ActuatorsConfig = serde_json::from_str(
        r#"{"tfoil": {"lt_m": 1.2, "area_m2": 0.04, "aspect_ratio": 3},
            "trimtab": {"x_m": -1.9, "area_m2": 0.03, "span_m": 0.3}}"#,
    )
    .unwrap();
    ActuatorSet::from_config(&c).unwrap()
}

fn build(json: &str) -> Result<Box<dyn Controller>, String> {
    let c: ControllerConfig = serde_json::from_str(json).map_err(|e| format!("parse: {e}"))?;
    c.build(&actuators().infos()).map_err(|e| e.field)
}

#[test]
fn config_builds_pid_and_passive() {
    let mut p = build(r#"{"type": "passive"}"#).unwrap();
    assert_eq!(
        p.update(0.0, 0.01, &Measurement::default()).as_slice(),
        &[0.0; 4]
    );
    let mut c = build(
        r#"{"type": "pid", "sample_rate_hz": 100, "loops": [
            {"actuators": ["tfoil_port", "tfoil_stbd"], "signal": "pitch_rate", "kp": -0.5},
            {"actuators": ["tfoil_port"], "signal": "vertical_velocity", "x_m": 1.2, "kp": 0.1},
            {"actuators": ["trimtab_port", "trimtab_stbd"], "signal": "heave", "kp": 1.0}
        ]}"#,
    )
    .unwrap();
    let y = Measurement {
        pitch_rate_rad_s: 0.1,
        heave_vel_mps: 0.05,
        heave_m: 0.01,
        ..Default::default()
    };
    let d = c.update(0.0, 0.01, &y);
    // Loops add per actuator; outputs are deviations from the bias.
    let l0 = 0.5 * 0.1;
    let l1 = -0.1 * (0.05 - 1.2 * 0.1);
    assert_relative_eq!(d.get(0), l0 + l1, max_relative = 1e-12);
    assert_relative_eq!(d.get(1), l0, max_relative = 1e-12);
    assert_relative_eq!(d.get(2), -0.01, max_relative = 1e-12);
    let loops = c.loops();
    assert_eq!(loops.len(), 3);
    assert_eq!(loops[0].name, "tfoil_port");
    assert_eq!(loops[1].signal, "vertical_velocity@x=1.2m");
    // The trim tab's default output limits are its range about the 7.5° bias: ±7.5°.
    let d = c.update(
        0.01,
        0.01,
        &Measurement {
            heave_m: -10.0,
            ..Default::default()
        },
    );
    assert_relative_eq!(d.get(2), 7.5f64.to_radians(), max_relative = 1e-12);
    // Reset clears the hold and the loops.
    c.reset();
    assert_relative_eq!(c.loops()[0].output, 0.0);
}

#[test]
fn config_errors_name_the_field() {
    let cases = [
        (
            r#"{"type": "pid", "loops": [{"actuators": ["tfoil_port"], "signal": "roll"}]}"#,
            "loops[0].signal",
        ),
        (
            r#"{"type": "pid", "loops": [{"actuators": ["tfoil_centre"], "signal": "heave"}]}"#,
            "loops[0].actuators[0]",
        ),
        (
            r#"{"type": "pid", "loops": [{"actuators": ["tfoil_port", "tfoil_port"], "signal": "heave"}]}"#,
            "loops[0].actuators[1]",
        ),
        (
            r#"{"type": "pid", "loops": [{"actuators": [], "signal": "heave"}]}"#,
            "loops[0].actuators",
        ),
        (
            r#"{"type": "pid", "loops": [{"actuators": ["tfoil_port"], "signal": "vertical_velocity"}]}"#,
            "loops[0].x_m",
        ),
        (
            r#"{"type": "pid", "loops": [{"actuators": ["tfoil_port"], "signal": "pitch", "x_m": 1}]}"#,
            "loops[0].x_m",
        ),
        (
            r#"{"type": "pid", "loops": [{"actuators": ["tfoil_port"], "signal": "pitch", "anti_windup": "back_calculation"}]}"#,
            "loops[0].tracking_time_s",
        ),
        (
            r#"{"type": "pid", "loops": [{"actuators": ["tfoil_port"], "signal": "pitch", "derivative_filter_s": -1}]}"#,
            "loops[0].derivative_filter_s",
        ),
        (
            r#"{"type": "pid", "loops": [{"actuators": ["tfoil_port"], "signal": "pitch", "output_min_deg": 5, "output_max_deg": 1}]}"#,
            "loops[0].output_min_deg",
        ),
        (
            r#"{"type": "pid", "sample_rate_hz": 0, "loops": [{"actuators": ["tfoil_port"], "signal": "pitch"}]}"#,
            "sample_rate_hz",
        ),
        (r#"{"type": "pid", "loops": []}"#, "loops"),
    ];
    for (json, field) in cases {
        assert_eq!(build(json).err().unwrap(), field, "{json}");
    }
    for json in [
        r#"{"type": "passive", "gain": 1}"#,
        r#"{"type": "lqr"}"#,
        r#"{"type": "pid", "loops": [{"actuators": ["tfoil_port"], "signal": "pitch", "kq": 1}]}"#,
    ] {
        assert!(build(json).err().unwrap().starts_with("parse"), "{json}");
    }
}

#[test]
fn unknown_actuator_error_lists_the_choices() {
    let c: ControllerConfig = serde_json::from_str(
        r#"{"type": "pid", "loops": [{"actuators": ["tfoil"], "signal": "heave"}]}"#,
    )
    .unwrap();
    let e = c.build(&actuators().infos()).err().unwrap();
    assert!(
        e.expected.contains("tfoil_port") && e.expected.contains("trimtab_stbd"),
        "{e}"
    );
}

/// A controller says what it measures and when: the PID the union of its loops' signals
/// (point signals two each), the passive one nothing; a sampled controller reads its
/// measurement exactly at the instants it samples (every 4th step here) and reports its
/// period.
#[test]
fn controllers_declare_their_signals_and_sample_instants() {
    let mut a = spec(1.0, 0.0, 0.0, 0.0, AntiWindup::None, 1.0);
    a.signal = Signal::PitchRate;
    let mut b = a.clone();
    b.signal = Signal::VerticalAcceleration { x_m: 2.0 };
    let pid = Pid::new("p", vec![a, b], 1).unwrap();
    let want = SignalSet::PITCH_RATE.union(SignalSet::ACCELERATIONS);
    assert_eq!(pid.signals(), want);
    assert!(!pid.signals().contains(SignalSet::HEAVE));
    assert_eq!(pid.sample_period_s(), None);
    assert!(ridecontrol::control::Passive::new(2).signals().is_empty());
    assert_eq!(
        SignalSet::of(Signal::VerticalVelocity { x_m: 1.0 }),
        SignalSet::HEAVE_VELOCITY.union(SignalSet::PITCH_RATE)
    );
    assert!(!SignalSet::ALL
        .without(SignalSet::ACCELERATIONS)
        .contains(SignalSet::ACCELERATIONS));
    let calls = std::sync::Arc::new(std::sync::Mutex::new(Vec::new()));
    let mut c = Sampled::new(
        Box::new(Probe {
            calls: calls.clone(),
        }),
        0.02,
        1,
    )
    .unwrap();
    assert_eq!(c.sample_period_s(), Some(0.02));
    let dt = 0.005;
    for n in 0..40 {
        let t = n as f64 * dt;
        let reads = c.reads_measurement_at(t);
        let before = calls.lock().unwrap().len();
        c.update(t, dt, &Measurement::default());
        let sampled = calls.lock().unwrap().len() > before;
        assert_eq!(reads, sampled, "step {n}");
        assert_eq!(reads, n % 4 == 0, "step {n}");
    }
}
