//! Servo (lag, rate and angle limits) tests (timedomain.md §7 item 11).

use approx::assert_relative_eq;
use ridecontrol::actuators::{Servo, ServoLimits};
use ridecontrol::rng::Rng;

fn limits(min_deg: f64, max_deg: f64, rate_deg_s: f64, tc: f64, bias_deg: f64) -> ServoLimits {
    ServoLimits {
        min_rad: min_deg.to_radians(),
        max_rad: max_deg.to_radians(),
        rate_rad_s: rate_deg_s.to_radians(),
        time_constant_s: tc,
        bias_rad: bias_deg.to_radians(),
    }
}

#[test]
fn servo_never_exceeds_its_limits() {
    for seed in 0..300u64 {
        let mut r = Rng::new(seed);
        let max = r.uniform_in(1.0, 30.0);
        let min = if r.uniform() < 0.5 { -max } else { 0.0 };
        let rate = r.uniform_in(1.0, 100.0);
        let tc = if r.uniform() < 0.3 {
            0.0
        } else {
            r.uniform_in(0.001, 0.5)
        };
        let lim = limits(min, max, rate, tc, 0.5 * (min + max));
        let mut s = Servo::new(lim);
        let dt = r.uniform_in(0.001, 0.05);
        let mut prev = s.angle_rad();
        let mut cmd = 0.0;
        for _ in 0..2000 {
            // Random steps, spikes and noise far beyond the limits.
            if r.uniform() < 0.05 {
                cmd = r.uniform_in(-3.0, 3.0);
            }
            let c = cmd + 0.2 * r.normal();
            s.update(c, dt);
            let a = s.angle_rad();
            assert!(
                a <= lim.max_rad + 1e-9 && a >= lim.min_rad - 1e-9,
                "seed {seed}: angle {a}"
            );
            assert!(
                (a - prev).abs() <= lim.rate_rad_s * dt + 1e-9,
                "seed {seed}: rate"
            );
            assert!(s.rate_rad_s().abs() <= lim.rate_rad_s + 1e-9 / dt);
            if s.at_angle_limit() {
                let at = (a - lim.max_rad).abs() < 1e-12 || (a - lim.min_rad).abs() < 1e-12;
                assert!(at, "seed {seed}: flagged at limit but not on it");
            }
            prev = a;
        }
    }
}

#[test]
fn non_finite_command_holds_the_bias() {
    let mut s = Servo::new(limits(0.0, 15.0, 30.0, 0.0, 7.5));
    s.update(f64::NAN, 0.01);
    assert_relative_eq!(s.angle_rad(), 7.5f64.to_radians(), max_relative = 1e-12);
    s.update(f64::INFINITY, 0.01);
    assert!(s.angle_rad().is_finite());
}

#[test]
fn lag_step_response_reaches_63_percent_at_the_time_constant() {
    let tc = 0.1;
    for dt in [0.001, 0.004, 0.01] {
        let mut s = Servo::new(limits(-15.0, 15.0, 1e6, tc, 0.0));
        let step = 5f64.to_radians();
        let mut n63 = None;
        for n in 1..=2000 {
            s.update(step, dt);
            // Exact discretisation: δ(n h) = δ_c (1 − e^{−n h/T}).
            let exact = step * (1.0 - (-(n as f64) * dt / tc).exp());
            assert_relative_eq!(s.angle_rad(), exact, max_relative = 1e-12);
            if n63.is_none() && s.angle_rad() >= (1.0 - (-1.0f64).exp()) * step {
                n63 = Some(n);
            }
        }
        let t63 = n63.expect("reaches 63 %") as f64 * dt;
        assert!((t63 - tc).abs() <= dt + 1e-12, "dt {dt}: 63 % at {t63}");
    }
}

#[test]
fn rate_limit_caps_a_fast_ramp_and_flags_it() {
    let rate = 20.0;
    let mut s = Servo::new(limits(-15.0, 15.0, rate, 0.0, 0.0));
    let dt = 0.01;
    for n in 1..=50 {
        // Command ramps at 40 °/s, twice the limit.
        s.update((40.0 * n as f64 * dt).to_radians(), dt);
        assert!(s.at_rate_limit());
        assert_relative_eq!(s.rate_rad_s(), rate.to_radians(), max_relative = 1e-9);
        assert_relative_eq!(
            s.angle_rad(),
            (rate * n as f64 * dt).to_radians(),
            max_relative = 1e-9
        );
    }
}

#[test]
fn time_at_the_angle_limit_for_a_sinusoid_matches_arccos() {
    let d_max = 15.0f64;
    for amp in [16.0f64, 20.0, 25.0, 40.0] {
        let mut s = Servo::new(limits(-d_max, d_max, 1e6, 0.0, 0.0));
        let (omega, dt) = (1.3, 0.001);
        let n = (200.0 * std::f64::consts::TAU / omega / dt) as usize;
        let mut at = 0usize;
        for i in 0..n {
            s.update(amp.to_radians() * (omega * i as f64 * dt).sin(), dt);
            if s.at_angle_limit() {
                at += 1;
            }
        }
        let frac = at as f64 / n as f64;
        let expected = 2.0 / std::f64::consts::PI * (d_max / amp).acos();
        assert_relative_eq!(frac, expected, max_relative = 1e-2);
    }
}

#[test]
fn reset_returns_to_the_bias() {
    let mut s = Servo::new(limits(0.0, 15.0, 30.0, 0.1, 7.5));
    for _ in 0..100 {
        s.update(0.3, 0.01);
    }
    s.reset();
    assert_relative_eq!(s.angle_rad(), 7.5f64.to_radians(), max_relative = 1e-12);
    assert!(!s.at_angle_limit() && !s.at_rate_limit());
}

/// `ActuatorSet::update_mean_pair` (servo i stepped, servo j given its state) is bit for bit
/// two `update_mean_one` calls with the same demand, with lag, rate and angle limits acting
/// and non-finite demands; `servos_same_bits` holds after every pair step, and `Servo::same_bits`
/// tells servos apart by any field (here: one step with another demand).
#[test]
fn pair_step_equals_two_single_steps_bit_for_bit() {
    use ridecontrol::actuators::{ActuatorSet, ActuatorsConfig};
    let cfg: ActuatorsConfig = serde_json::from_str(
        r#"{"demihulls": 2,
        "tfoil": {"lt_m": 1.0, "area_m2": 0.02, "aspect_ratio": 3.0, "rate_limit_deg_s": 60.0,
                  "time_constant_s": 0.0213},
        "trimtab": {"x_m": -1.7, "area_m2": 0.02, "aspect_ratio": 4.0}}"#,
    )
    .unwrap();
    let mut paired = ActuatorSet::from_config(&cfg).unwrap();
    let mut single = paired.clone();
    let mut r = Rng::new(42);
    for k in 0..5000u32 {
        for i in [0usize, 2] {
            let d = match k % 97 {
                5 => f64::NAN,
                6 => f64::INFINITY,
                _ => r.uniform_in(-0.5, 0.5),
            };
            let dt = if k % 31 == 0 { 0.005 } else { 0.01 };
            let a = paired.update_mean_pair(i, i + 1, d, dt);
            let b0 = single.update_mean_one(i, d, dt);
            let b1 = single.update_mean_one(i + 1, d, dt);
            assert_eq!(a.to_bits(), b0.to_bits(), "step {k}");
            assert_eq!(a.to_bits(), b1.to_bits(), "step {k}");
            assert!(paired.servos_same_bits(i, i + 1));
            for j in [i, i + 1] {
                assert!(paired.actuators()[j]
                    .servo()
                    .same_bits(single.actuators()[j].servo()));
            }
        }
    }
    single.update_mean_one(1, 0.1, 0.01);
    assert!(!single.servos_same_bits(0, 1));
}
