//! Live retuning of PID loops (`Pid::retune_loop`, through `Sampled` and the `Controller`
//! trait) and of actuator biases (`ActuatorSet::set_bias`): a retune to the same constants
//! changes no bit; from the same state a retuned loop runs bit for bit like a loop built
//! with the new constants (the quiet P/idle updates and the full update agree); a sampled
//! controller takes the change at its next sample; bad values are refused with the field.

use ridecontrol::actuators::{ActuatorSet, ActuatorsConfig};
use ridecontrol::control::{
    AntiWindup, Controller, Measurement, Pid, PidLoopSpec, Sampled, Signal,
};

fn spec(name: &str, signal: Signal, kp: f64, ki: f64, kd: f64) -> PidLoopSpec {
    PidLoopSpec {
        name: name.into(),
        signal,
        targets: vec![0, 1],
        setpoint: 0.0,
        kp,
        ki,
        kd,
        derivative_filter_s: 0.05,
        anti_windup: AntiWindup::Clamping,
        bias_rad: 0.0,
        output_min_rad: -0.26,
        output_max_rad: 0.26,
    }
}

/// A deterministic measurement sequence (pitch rate and heave velocity).
fn y(k: usize) -> Measurement {
    let t = k as f64 * 0.01;
    Measurement {
        t_s: t,
        heave_vel_mps: 0.3 * (1.7 * t).sin() + 0.05 * (9.1 * t).cos(),
        pitch_rate_rad_s: 0.2 * (2.3 * t).cos() - 0.03 * (11.0 * t).sin(),
        ..Default::default()
    }
}

fn bits(c: &mut dyn Controller, k: usize) -> [u64; 2] {
    let d = c.update(k as f64 * 0.01, 0.01, &y(k));
    [d.get(0).to_bits(), d.get(1).to_bits()]
}

fn loops() -> Vec<PidLoopSpec> {
    vec![
        spec("pitch", Signal::PitchRate, -0.3, 0.0, 0.0),
        spec("heave", Signal::HeaveVelocity, 0.0, 0.0, 0.0),
    ]
}

#[test]
fn retune_to_the_same_constants_changes_no_bit() {
    let mut a = Pid::new("a", loops(), 2).unwrap();
    let mut b = Pid::new("b", loops(), 2).unwrap();
    for k in 0..500 {
        if k % 37 == 5 {
            for (i, s) in loops().iter().enumerate() {
                b.retune_loop(i, s).unwrap();
            }
        }
        assert_eq!(bits(&mut a, k), bits(&mut b, k), "step {k}");
    }
}

#[test]
fn retune_equals_a_controller_built_with_the_new_gains() {
    // Proportional and idle loops keep their integrator and derivative at +0, so from a
    // retune at step k0 on a loop runs as one built with the new gains from a zero
    // integrator: the reference below is the documented update written out (P, I from +0
    // with the clamping rule, D = 0 for kd = 0; the demand the sum 0 + u_pitch + u_heave).
    let mut new = loops();
    new[0].kp = -0.45;
    new[0].ki = 0.2; // now a full loop (integral from +0)
    new[1].kp = 0.1; // idle -> proportional
    let k0 = 200;
    let mut a = Pid::new("a", loops(), 2).unwrap();
    for k in 0..k0 {
        bits(&mut a, k);
    }
    for (i, s) in new.iter().enumerate() {
        a.retune_loop(i, s).unwrap();
    }
    let h = 0.01;
    let (lo, hi) = (-0.26, 0.26);
    let mut integral = 0.0f64;
    for k in k0..k0 + 400 {
        let m = y(k);
        let e0 = 0.0 - m.pitch_rate_rad_s;
        let v0 = 0.0 + new[0].kp * e0 + integral + 0.0;
        let u0 = v0.clamp(lo, hi);
        let di = new[0].ki * h * e0;
        let pushing_out = (v0 > hi && di > 0.0) || (v0 < lo && di < 0.0);
        if !pushing_out {
            integral += di;
        }
        let e1 = 0.0 - m.heave_vel_mps;
        let u1 = (0.0 + new[1].kp * e1 + 0.0 + 0.0).clamp(lo, hi);
        let want = 0.0 + u0 + u1;
        let got = bits(&mut a, k);
        assert_eq!(got, [want.to_bits(), want.to_bits()], "step {k}");
    }
    // The loop samples follow the new constants.
    let l = &a.loops()[0];
    assert_eq!(l.p.to_bits(), (new[0].kp * l.error).to_bits());
    // A retune that cannot be applied is refused with the field.
    let mut bad = new[0].clone();
    bad.kp = f64::NAN;
    let e = a.retune_loop(0, &bad).unwrap_err();
    assert_eq!(e.field, "loops[0].kp");
    let mut other = new[0].clone();
    other.signal = Signal::Pitch;
    assert!(a.retune_loop(0, &other).is_err());
    assert!(a.retune_loop(5, &new[0]).is_err());
}

#[test]
fn a_sampled_controller_takes_the_change_at_its_next_sample() {
    let inner = Pid::new("p", loops(), 2).unwrap();
    let mut c = Sampled::new(Box::new(inner), 0.02, 2).unwrap();
    let d0 = c.update(0.0, 0.01, &y(0));
    let mut new = loops();
    new[0].kp = 0.0;
    c.retune_loop(0, &new[0]).unwrap();
    // Between samples: the held demand.
    let d1 = c.update(0.01, 0.01, &y(1));
    assert_eq!(d1.get(0).to_bits(), d0.get(0).to_bits());
    // At the next sample: the new gain (kp = 0, the other loop idle: exactly 0).
    let d2 = c.update(0.02, 0.01, &y(2));
    assert_eq!(d2.get(0), 0.0);
    assert_eq!(c.loop_specs()[0].kp, 0.0);
}

#[test]
fn actuator_bias_is_checked_against_the_angle_range() {
    let cfg: ActuatorsConfig = serde_json::from_str(
        r#"{"demihulls": 2, "trimtab": {"x_m": -1.7, "area_per_foil_m2": 0.02, "aspect_ratio": 4.0}}"#,
    )
    .unwrap();
    let mut set = ActuatorSet::from_config(&cfg).unwrap();
    assert!(set.set_bias(0, 10f64.to_radians()).is_ok());
    assert_eq!(
        set.actuators()[0].servo().limits().bias_rad,
        10f64.to_radians()
    );
    let e = set.set_bias(1, (-1f64).to_radians()).unwrap_err();
    assert_eq!(e.field, "bias_deg");
    assert!(set.set_bias(9, 0.0).is_err());
    // A servo at rest moves towards the new neutral angle.
    let mut m = [0.0; 2];
    set.update_mean(&[0.0, 0.0], 0.01, &mut m);
    assert!(set.actuators()[0].servo().angle_rad() > 7.5f64.to_radians());
    assert_eq!(set.actuators()[1].servo().angle_rad(), 7.5f64.to_radians());
}
