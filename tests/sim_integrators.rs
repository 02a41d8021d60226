//! Integrators against closed-form solutions (timedomain.md §7 item 10), expm known answers,
//! step refusal, divergence and determinism.

use approx::assert_relative_eq;
use nalgebra::DMatrix;
use num_complex::Complex64;
use ridecontrol::model::expm::{expm, zoh};
use ridecontrol::model::{Plant, PlantKind};
use ridecontrol::sim::{
    ExactStepper, Method, Rk4Stepper, SimConfig, SimError, Simulation, StepError, Stepper,
    VecObserver, WaveComponent,
};

/// A damped oscillator x'' + 2ζω x' + ω² x = (F3 + F5)/m written as a 2-input plant with
/// outputs [x, x'].
fn oscillator(omega: f64, zeta: f64, m: f64) -> Plant {
    let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -omega * omega, -2.0 * zeta * omega]);
    let b = DMatrix::from_row_slice(2, 2, &[0.0, 0.0, 1.0 / m, 1.0 / m]);
    Plant {
        kind: PlantKind::FluidMemory,
        a,
        b,
        c: DMatrix::identity(2, 2),
        d: DMatrix::zeros(2, 2),
        state_names: vec!["x".into(), "v".into()],
        input_names: vec!["f3".into(), "f5".into()],
        output_names: vec!["x".into(), "v".into()],
        points: vec![],
        speed_mps: 0.0,
        mass_matrix: [[m, 0.0], [0.0, m]],
        restoring: [[m * omega * omega, 0.0], [0.0, 0.0]],
    }
}

/// Closed-form e^{At} for the oscillator: e^{−σt}[cos ω_d t I + sin ω_d t/ω_d (A + σI)].
fn exp_at(omega: f64, zeta: f64, t: f64) -> [[f64; 2]; 2] {
    let s = zeta * omega;
    let wd = omega * (1.0 - zeta * zeta).sqrt();
    let (c, sn) = ((wd * t).cos(), (wd * t).sin() / wd);
    let e = (-s * t).exp();
    let a = [[0.0, 1.0], [-omega * omega, -2.0 * s]];
    [
        [e * (c + sn * (a[0][0] + s)), e * sn * a[0][1]],
        [e * sn * a[1][0], e * (c + sn * (a[1][1] + s))],
    ]
}

/// Exact x(t) for constant input u (summed force) and one sinusoid Re{q e^{iνt}} (summed).
// The closed form's parameters, spelled out as in the formula.
#[allow(clippy::too_many_arguments)]
fn analytic(
    omega: f64,
    zeta: f64,
    m: f64,
    x0: [f64; 2],
    u: f64,
    nu: f64,
    q: Complex64,
    t: f64,
) -> [f64; 2] {
    // Particular solutions: constant x_u = [u/(mω²), 0]; sinusoid X = (iνI − A)⁻¹ B q.
    let xu = [u / (m * omega * omega), 0.0];
    let iw = Complex64::new(0.0, nu);
    let den = iw * iw + 2.0 * zeta * omega * iw + omega * omega;
    let x_amp = q / m / den;
    let xp = |t: f64| {
        let e = Complex64::from_polar(1.0, nu * t);
        [(x_amp * e).re, (x_amp * iw * e).re]
    };
    let xp0 = xp(0.0);
    let h0 = [x0[0] - xu[0] - xp0[0], x0[1] - xu[1] - xp0[1]];
    let e = exp_at(omega, zeta, t);
    let xpt = xp(t);
    [
        e[0][0] * h0[0] + e[0][1] * h0[1] + xu[0] + xpt[0],
        e[1][0] * h0[0] + e[1][1] * h0[1] + xu[1] + xpt[1],
    ]
}

#[test]
fn expm_known_answers_and_inverse_property() {
    // Diagonalisable 2×2 with eigenvalues −1, −3: A = V diag V⁻¹.
    let a = DMatrix::from_row_slice(2, 2, &[-2.0, 1.0, 1.0, -2.0]);
    let e = expm(&a).unwrap();
    let (e1, e3) = ((-1.0f64).exp(), (-3.0f64).exp());
    assert_relative_eq!(e[(0, 0)], 0.5 * (e1 + e3), max_relative = 1e-14);
    assert_relative_eq!(e[(0, 1)], 0.5 * (e1 - e3), max_relative = 1e-14);
    // Large norm (many squarings): e^{At} of the oscillator at t = 50 against closed form.
    let (w, z) = (3.0, 0.05);
    let osc = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -w * w, -2.0 * z * w]);
    let e = expm(&(&osc * 50.0)).unwrap();
    let want = exp_at(w, z, 50.0);
    for i in 0..2 {
        for j in 0..2 {
            assert!((e[(i, j)] - want[i][j]).abs() < 1e-12, "{i}{j}");
        }
    }
    // e^A e^{-A} = I for a random-looking 6×6.
    let m = DMatrix::from_fn(6, 6, |i, j| ((i * 7 + j * 3) % 11) as f64 / 4.0 - 1.2);
    let p = expm(&m).unwrap() * expm(&(-&m)).unwrap();
    assert!((p - DMatrix::identity(6, 6)).amax() < 1e-11);
    // Jordan block: e^{[[λ,1],[0,λ]]} = e^λ [[1,1],[0,1]].
    let j = DMatrix::from_row_slice(2, 2, &[0.7, 1.0, 0.0, 0.7]);
    let e = expm(&j).unwrap();
    assert_relative_eq!(e[(0, 1)], 0.7f64.exp(), max_relative = 1e-14);
    // Non-square is refused.
    assert!(expm(&DMatrix::<f64>::zeros(2, 3)).is_err());
}

#[test]
fn zoh_matches_closed_form_input_integral() {
    let (w, z, m, h) = (2.0, 0.1, 3.0, 0.37);
    let p = oscillator(w, z, m);
    let (phi, gamma) = zoh(&p.a, &p.b, h).unwrap();
    let want = exp_at(w, z, h);
    // Γ = A⁻¹(Φ − I) B.
    let g = p.a.clone().try_inverse().unwrap() * (&phi - DMatrix::identity(2, 2)) * &p.b;
    for i in 0..2 {
        for j in 0..2 {
            assert!((phi[(i, j)] - want[i][j]).abs() < 1e-15);
            assert!((gamma[(i, j)] - g[(i, j)]).abs() < 1e-14);
        }
    }
}

#[test]
fn exact_stepper_matches_analytic_solution_to_1e_10() {
    let (w, z, m) = (1.7, 0.08, 2.0);
    let plant = oscillator(w, z, m);
    let nu = 2.9;
    let q = Complex64::new(1.5, -0.4);
    // Split the sinusoid over the two inputs with a phase, to exercise both columns.
    let wave = WaveComponent {
        omega_e_rad_s: nu,
        f3_n: q * 0.25,
        f5_nm: q * 0.75,
        phase_rad: 0.0,
    };
    let u = [0.6, -0.1];
    let x0 = [0.3, -0.2];
    let h = 0.05;
    let mut s = ExactStepper::new(&plant, h, &[wave], 0.0, &x0).unwrap();
    let mut x = [0.0; 2];
    let mut worst = 0.0f64;
    for k in 1..=2000 {
        s.step(&u);
        s.state(&mut x);
        let want = analytic(w, z, m, x0, u[0] + u[1], nu, q, k as f64 * h);
        let scale = want[0].abs().max(want[1].abs()).max(0.1);
        worst = worst.max((x[0] - want[0]).abs() / scale);
        worst = worst.max((x[1] - want[1]).abs() / scale);
    }
    assert!(worst < 1e-10, "relative error {worst:e}");
    // A zero-frequency component is a constant force: same as u.
    let dc = WaveComponent {
        omega_e_rad_s: 0.0,
        f3_n: Complex64::new(0.5, 0.3),
        f5_nm: Complex64::new(0.0, 0.0),
        phase_rad: 0.0,
    };
    let mut a = ExactStepper::new(&plant, h, &[dc], 0.0, &x0).unwrap();
    let mut b = ExactStepper::new(&plant, h, &[], 0.0, &x0).unwrap();
    let (mut xa, mut xb) = ([0.0; 2], [0.0; 2]);
    for _ in 0..500 {
        a.step(&[0.0, 0.0]);
        b.step(&[0.5, 0.0]);
    }
    a.state(&mut xa);
    b.state(&mut xb);
    assert!((xa[0] - xb[0]).abs() < 1e-12 && (xa[1] - xb[1]).abs() < 1e-12);
}

#[test]
fn ramp_switch_is_continuous_and_matches_rk4() {
    // The exact stepper's three-sinusoid ramp against RK4 with the analytic ramp, fine step.
    let plant = oscillator(1.3, 0.1, 1.0);
    let wave = WaveComponent {
        omega_e_rad_s: 2.1,
        f3_n: Complex64::new(1.0, 0.5),
        f5_nm: Complex64::new(0.0, 0.0),
        phase_rad: 0.4,
    };
    let h = 0.002;
    let mut ex = ExactStepper::new(&plant, h, &[wave], 7.0, &[]).unwrap();
    let mut rk = Rk4Stepper::new(&plant, h, &[wave], 7.0, &[]).unwrap();
    let (mut xe, mut xr) = ([0.0; 2], [0.0; 2]);
    let mut worst = 0.0f64;
    for _ in 0..10_000 {
        ex.step(&[0.0, 0.0]);
        rk.step(&[0.0, 0.0]);
        ex.state(&mut xe);
        rk.state(&mut xr);
        worst = worst.max((xe[0] - xr[0]).abs()).max((xe[1] - xr[1]).abs());
        let (fe, fr) = (ex.wave_force(), rk.wave_force());
        assert!((fe[0] - fr[0]).abs() < 1e-12, "ramped force differs");
    }
    assert!(worst < 1e-10, "exact vs RK4 through the ramp: {worst:e}");
}

#[test]
fn rk4_observed_order_is_four() {
    let (w, z, m) = (1.7, 0.08, 2.0);
    let plant = oscillator(w, z, m);
    let nu = 2.9;
    let q = Complex64::new(1.5, -0.4);
    let wave = WaveComponent {
        omega_e_rad_s: nu,
        f3_n: q,
        f5_nm: Complex64::new(0.0, 0.0),
        phase_rad: 0.0,
    };
    let x0 = [0.3, -0.2];
    let t_end = 10.0;
    let err = |h: f64| {
        let mut s = Rk4Stepper::new(&plant, h, &[wave], 0.0, &x0).unwrap();
        let n = (t_end / h).round() as usize;
        for _ in 0..n {
            s.step(&[0.0, 0.0]);
        }
        let mut x = [0.0; 2];
        s.state(&mut x);
        let want = analytic(w, z, m, x0, 0.0, nu, q, t_end);
        ((x[0] - want[0]).powi(2) + (x[1] - want[1]).powi(2)).sqrt()
    };
    let (e1, e2, e3) = (err(0.1), err(0.05), err(0.025));
    for (a, b) in [(e1, e2), (e2, e3)] {
        let order = (a / b).log2();
        assert!(
            (3.8..=4.2).contains(&order),
            "observed order {order} ({a:e} → {b:e})"
        );
    }
}

#[test]
fn unstable_or_coarse_steps_are_refused_with_the_reason() {
    // Fast mode: ω = 100 rad/s.
    let plant = oscillator(100.0, 0.05, 1.0);
    match Rk4Stepper::new(&plant, 0.03, &[], 0.0, &[]) {
        Err(StepError::Rk4Unstable { amplification, .. }) => assert!(amplification > 1.0),
        other => panic!("expected Rk4Unstable, got {other:?}"),
    }
    match ExactStepper::new(&plant, 0.03, &[], 0.0, &[]) {
        Err(StepError::TooCoarse { h_lambda, .. }) => {
            assert_relative_eq!(h_lambda, 3.0, max_relative = 1e-9)
        }
        other => panic!("expected TooCoarse, got {other:?}"),
    }
    // Inside RK4's region (|λh| = 2.0 on the imaginary axis) but both accepted.
    assert!(Rk4Stepper::new(&plant, 0.02, &[], 0.0, &[]).is_ok());
    // A wave above the step's Nyquist frequency.
    let w = WaveComponent {
        omega_e_rad_s: 400.0,
        f3_n: Complex64::new(1.0, 0.0),
        f5_nm: Complex64::new(0.0, 0.0),
        phase_rad: 0.0,
    };
    assert!(matches!(
        ExactStepper::new(&plant, 0.01, &[w], 0.0, &[]),
        Err(StepError::Aliased { index: 0, .. })
    ));
    let e = ExactStepper::new(&plant, 0.03, &[], 0.0, &[]).unwrap_err();
    assert!(e.to_string().contains("too coarse"), "{e}");
    // An actuator lag of T_a = 0.003 s is too fast for h = 0.01 s.
    assert!(ridecontrol::sim::check_rate(0.01, 1.0 / 0.003).is_err());
    assert!(ridecontrol::sim::check_rate(0.01, 1.0 / 0.05).is_ok());
}

#[test]
fn an_unstable_plant_stops_with_diverged() {
    let mut plant = oscillator(1.0, 0.1, 1.0);
    plant.a[(1, 1)] = 0.5; // negative damping
                           // The driver samples the motion outputs by index: give it the full output layout.
    let p = 8;
    plant.c = DMatrix::from_fn(p, 2, |i, j| if i == j { 1.0 } else { 0.0 });
    plant.d = DMatrix::zeros(p, 2);
    plant.output_names = (0..p).map(|i| format!("y{i}")).collect();
    let cfg = SimConfig {
        dt_s: 0.01,
        duration_s: 500.0,
        initial_state: vec![0.1, 0.0],
        ..SimConfig::default()
    };
    let mut sim = Simulation::new(plant, &[], cfg).unwrap();
    let mut obs = VecObserver::default();
    match sim.run(&mut obs) {
        Err(SimError::Diverged {
            t_s,
            state_norm,
            limit,
        }) => {
            assert!(t_s > 1.0 && t_s < 500.0);
            assert!(state_norm > limit);
        }
        other => panic!("expected Diverged, got {other:?}"),
    }
    assert!(obs.failure.as_deref().unwrap_or("").contains("diverged"));
    let _ = Method::Rk4;
}

mod hook {
    use super::*;
    use ridecontrol::model::synthetic::SyntheticHull;
    use ridecontrol::model::{fluid_memory, FitOptions, MeasurePoint, OUT_HEAVE, OUT_PITCH_RATE};
    use ridecontrol::sim::{LoopHook, Measure};
    use std::f64::consts::PI;

    /// u = gain × (pitch rate, heave): a stand-in for controller + actuators.
    struct Feedback {
        gain: f64,
        constant: [f64; 2],
    }

    impl LoopHook for Feedback {
        fn forces(&mut self, _t: f64, m: &Measure<'_>, u: &mut [f64; 2]) {
            let q = m.output(OUT_PITCH_RATE);
            let z = m.output_by_name("heave_m").unwrap();
            *u = [
                self.constant[0] + self.gain * z,
                self.constant[1] + self.gain * q,
            ];
        }
    }

    fn setup() -> (ridecontrol::model::Plant, Vec<WaveComponent>) {
        let hull = SyntheticHull::default();
        let grid: Vec<f64> = (0..60).map(|i| 0.1 * 1.09f64.powi(i)).collect();
        let db = hull.database(10.0, PI, &[0.5, 0.8], &grid);
        let (plant, _) = fluid_memory(
            &db,
            &FitOptions::default(),
            &[MeasurePoint::new("bow", 18.0)],
        )
        .unwrap();
        let waves = (0..db.len())
            .map(|i| WaveComponent {
                omega_e_rad_s: db.omega_e_rad_s[i],
                f3_n: db.f3[i] * 0.5,
                f5_nm: db.f5[i] * 0.5,
                phase_rad: i as f64,
            })
            .collect();
        (plant, waves)
    }

    #[test]
    fn zero_gain_hook_reproduces_the_open_loop_bit_for_bit() {
        let (plant, waves) = setup();
        let cfg = SimConfig {
            duration_s: 60.0,
            ramp_s: 10.0,
            ..SimConfig::default()
        };
        let mut open = VecObserver::default();
        Simulation::new(plant.clone(), &waves, cfg.clone())
            .unwrap()
            .run(&mut open)
            .unwrap();
        let mut closed = VecObserver::default();
        let mut hook = Feedback {
            gain: 0.0,
            constant: [0.0, 0.0],
        };
        Simulation::new(plant, &waves, cfg)
            .unwrap()
            .run_with(&mut hook, &mut closed)
            .unwrap();
        assert_eq!(open.samples.len(), closed.samples.len());
        for (a, b) in open.samples.iter().zip(&closed.samples) {
            assert_eq!(a.heave_m.to_bits(), b.heave_m.to_bits());
            assert_eq!(a.pitch_acc_rad_s2.to_bits(), b.pitch_acc_rad_s2.to_bits());
        }
    }

    #[test]
    fn constant_hook_force_settles_at_the_static_response() {
        let (plant, _) = setup();
        let f = [2.0e5, -1.0e6];
        let cfg = SimConfig {
            duration_s: 200.0,
            ..SimConfig::default()
        };
        let mut obs = VecObserver::default();
        let mut hook = Feedback {
            gain: 0.0,
            constant: f,
        };
        Simulation::new(plant.clone(), &[], cfg)
            .unwrap()
            .run_with(&mut hook, &mut obs)
            .unwrap();
        let h0 = plant.frequency_response(0.0).unwrap();
        let want = h0[(OUT_HEAVE, 0)].re * f[0] + h0[(OUT_HEAVE, 1)].re * f[1];
        let got = obs.samples.last().unwrap().heave_m;
        assert_relative_eq!(got, want, max_relative = 1e-8);
    }
}

/// Eleven components of distinct frequencies and phases (the tracked/derived-channel tests).
fn eleven_components() -> Vec<WaveComponent> {
    (0..11)
        .map(|i| WaveComponent {
            omega_e_rad_s: 0.5 + 0.3 * i as f64,
            f3_n: Complex64::new(1.0, 0.1 * i as f64),
            f5_nm: Complex64::new(-0.2, 0.5),
            phase_rad: 0.7 * i as f64,
        })
        .collect()
}

/// Tracked outputs (wave parts evaluated with the phasor advance, `C x_h` cached) are bitwise
/// the untracked ones, before, across and after the ramp's bank switch.
#[test]
fn tracked_outputs_equal_untracked_bitwise_through_the_ramp() {
    let plant = oscillator(1.3, 0.1, 1.0);
    let waves = eleven_components();
    let h = 0.01;
    let mut a = ExactStepper::new(&plant, h, &waves, 0.5, &[0.1, 0.0]).unwrap();
    let mut b = a.clone();
    b.track_outputs(&[1, 0]);
    for k in 0..200 {
        let u = [0.1 * (k as f64 * 0.05).sin(), 0.0];
        for j in 0..2 {
            assert_eq!(
                a.output(j, &u).to_bits(),
                b.output(j, &u).to_bits(),
                "step {k}"
            );
        }
        a.step(&u);
        b.step(&u);
    }
}

/// A slowly unstable plant stops as soon as its pitch output leaves the linear model's range
/// (|pitch| > `MAX_PITCH_RAD`, the bound of scenario runs, checked every 10 steps), long before the state norm reaches the
/// divergence limit; a bad bound is refused.
#[test]
fn a_slowly_unstable_plant_stops_when_pitch_leaves_the_model_range() {
    let mut plant = oscillator(1.0, 0.1, 1.0);
    plant.a[(1, 1)] = 0.05; // growth rate about 0.025 1/s
    let p = 8;
    plant.c = DMatrix::from_fn(p, 2, |i, j| if i == j { 1.0 } else { 0.0 });
    plant.d = DMatrix::zeros(p, 2);
    plant.output_names = (0..p).map(|i| format!("y{i}")).collect();
    let cfg = SimConfig {
        dt_s: 0.01,
        duration_s: 600.0,
        initial_state: vec![0.1, 0.0],
        max_pitch_rad: ridecontrol::sim::MAX_PITCH_RAD,
        ..SimConfig::default()
    };
    let mut sim = Simulation::new(plant.clone(), &[], cfg.clone()).unwrap();
    let mut obs = VecObserver::default();
    match sim.run(&mut obs) {
        Err(SimError::PitchBeyondModel {
            t_s,
            pitch_deg,
            limit_deg,
        }) => {
            assert!(pitch_deg.abs() > limit_deg, "{pitch_deg} vs {limit_deg}");
            assert!((limit_deg - 1f64.to_degrees()).abs() < 1e-12);
            // the amplitude 0.1 grows as e^{0.025 t}: it reaches 1 rad near t = 92 s
            assert!(t_s > 60.0 && t_s < 120.0, "{t_s}");
        }
        other => panic!("expected PitchBeyondModel, got {other:?}"),
    }
    assert!(obs.failure.as_deref().unwrap_or("").contains("diverged"));
    for bad in [0.0, -1.0, f64::NAN] {
        let cfg = SimConfig {
            max_pitch_rad: bad,
            ..cfg.clone()
        };
        assert!(matches!(
            Simulation::new(plant.clone(), &[], cfg),
            Err(SimError::Config(_))
        ));
    }
}

/// A derived channel (`Stepper::add_channel`) is the weighted sum of plant outputs plus its
/// own ramped wave channel `R(t) Re Σ c_i e^{iω_i t}`, for both steppers, through the ramp; a
/// tracked derived channel equals the untracked one bit for bit; bad weights or a wrong
/// coefficient count are refused.
#[test]
fn derived_channels_combine_outputs_and_a_ramped_wave_channel() {
    let plant = oscillator(1.3, 0.1, 1.0);
    let waves = eleven_components();
    let c: Vec<Complex64> = (0..11)
        .map(|i| Complex64::from_polar(0.3 + 0.05 * i as f64, 0.4 * i as f64))
        .collect();
    let (h, ramp) = (0.01, 0.5);
    let weights = [(0usize, -1.5), (1usize, 0.25)];
    let ramp_factor = |t: f64| {
        if t < ramp {
            0.5 * (1.0 - (std::f64::consts::PI * t / ramp).cos())
        } else {
            1.0
        }
    };
    let wave_value = |t: f64| {
        ramp_factor(t)
            * waves
                .iter()
                .zip(&c)
                .map(|(w, ci)| (ci * Complex64::from_polar(1.0, w.omega_e_rad_s * t)).re)
                .sum::<f64>()
    };
    let mut exact = ExactStepper::new(&plant, h, &waves, ramp, &[0.1, 0.0]).unwrap();
    let mut rk4 = Rk4Stepper::new(&plant, h, &waves, ramp, &[0.1, 0.0]).unwrap();
    let je = exact.add_channel(&weights, &c).unwrap();
    let jr = rk4.add_channel(&weights, &c).unwrap();
    assert_eq!((je, jr), (2, 2));
    assert_eq!(exact.add_channel(&[(0, -1.0)], &[]).unwrap(), 3);
    let mut tracked = exact.clone();
    tracked.track_outputs(&[je, 3]);
    for k in 0..200 {
        let u = [0.1 * (k as f64 * 0.05).sin(), 0.0];
        let t = exact.time_s();
        for (s, j) in [(&exact as &dyn Stepper, je), (&rk4 as &dyn Stepper, jr)] {
            let want =
                weights[0].1 * s.output(0, &u) + weights[1].1 * s.output(1, &u) + wave_value(t);
            let got = s.output(j, &u);
            assert!(
                (got - want).abs() <= 1e-12 * (1.0 + want.abs()),
                "step {k}: {got} vs {want}"
            );
        }
        assert_eq!(
            exact.output(3, &u).to_bits(),
            (-exact.output(0, &u)).to_bits()
        );
        for j in [je, 3] {
            assert_eq!(
                exact.output(j, &u).to_bits(),
                tracked.output(j, &u).to_bits(),
                "step {k}"
            );
        }
        exact.step(&u);
        rk4.step(&u);
        tracked.step(&u);
    }
    assert!(exact.add_channel(&[(7, 1.0)], &[]).is_err());
    assert!(exact.add_channel(&[(0, f64::NAN)], &[]).is_err());
    assert!(exact.add_channel(&[], &c[..3]).is_err());
    assert!(rk4.add_channel(&[], &c[..3]).is_err());
}
