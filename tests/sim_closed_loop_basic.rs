//! Closed-loop tests on the synthetic model-scale WPC database (`design::synthetic`), with the
//! constant-coefficient plant (4 states, fast): fixed-foil pitch damping, zero gains = passive
//! bit for bit, linear PID against the frequency-domain closed loop, limits, determinism and
//! dt-halving with saturation.

use nalgebra::DMatrix;
use num_complex::Complex64;
use ridecontrol::actuators::{ActuatorSet, ActuatorsConfig};
use ridecontrol::control::{ControllerConfig, Passive};
use ridecontrol::design::synthetic::model_wpc_database;
use ridecontrol::hydro::HydroDatabase;
use ridecontrol::metrics::{Metrics, MetricsAccumulator, MetricsConfig};
use ridecontrol::model::{OUT_HEAVE, OUT_PITCH};
use ridecontrol::scenario::run::{prepare_run, PlantChoice, RunSettings};
use ridecontrol::sim::{
    plant_with_lift_terms, ClosedLoop, Method, SimConfig, Simulation, VecObserver,
};
use ridecontrol::waves::{Sea, SeaConfig};

const ACT: &str = r#"{"demihulls": 2,
  "tfoil": {"lt_m": 1.0, "area_m2": 0.02, "aspect_ratio": 3.0, "rate_limit_deg_s": 141.0,
            "time_constant_s": 0.0213},
  "trimtab": {"x_m": -1.745, "area_m2": 0.02, "aspect_ratio": 4.0, "rate_limit_deg_s": 141.0,
              "time_constant_s": 0.0213}}"#;

fn pid(kf: f64, kt: f64, kh: f64) -> ControllerConfig {
    serde_json::from_str(&format!(
        r#"{{"type": "pid", "loops": [
        {{"name": "tfoil_pitch", "actuators": ["tfoil_port", "tfoil_stbd"], "signal": "pitch_rate", "kp": {kf}}},
        {{"name": "tfoil_heave", "actuators": ["tfoil_port", "tfoil_stbd"], "signal": "heave_velocity", "kp": {kh}}},
        {{"name": "trimtab_pitch", "actuators": ["trimtab_port", "trimtab_stbd"], "signal": "pitch_rate", "kp": {kt}}}]}}"#
    ))
    .unwrap()
}

fn db() -> HydroDatabase {
    model_wpc_database(0.5)
}

fn settings(sea: &str, controller: ControllerConfig, dt: f64, duration: f64) -> RunSettings {
    let sea_cfg: SeaConfig = serde_json::from_str(sea).unwrap();
    let act: ActuatorsConfig = serde_json::from_str(ACT).unwrap();
    RunSettings {
        sea: Sea::from_config(&sea_cfg, Some(3.9), 9.81).unwrap(),
        actuators: ActuatorSet::from_config(&act).unwrap(),
        controller,
        duration_s: duration,
        dt_s: dt,
        seed: 3,
        plant: PlantChoice::ConstantCoefficient,
        method: Method::Exact,
        ramp_s: 10.0,
        bow_x_m: 2.155,
        stern_x_m: -1.745,
        log_every: 1,
    }
}

const SEA: &str = r#"{"type": "pierson_moskowitz", "hs_m": 0.1134, "components": 200,
                     "omega_max_rad_s": 10.0}"#;

fn run(run: &RunSettings) -> (Metrics, VecObserver) {
    let p = prepare_run(&db(), run, None, true).unwrap();
    let mut hook = p.hook;
    let mut sim = Simulation::new(p.plant, &p.waves, p.sim).unwrap();
    let mut m = MetricsConfig::new(run.dt_s, run.actuators.infos());
    m.start_time_s = run.ramp_s;
    let mut acc = MetricsAccumulator::new(m);
    let mut obs = VecObserver::default();
    {
        let mut tee = ridecontrol::sim::Tee {
            first: &mut acc,
            second: &mut obs,
        };
        sim.run_with(&mut hook, &mut tee).unwrap();
    }
    (acc.summary(), obs)
}

/// A fixed T-foil pair adds the predicted pitch damping `l_T² K/U` (K = ½ρU²A C_Lα per foil):
/// the simulated decay of the 4-state plant with the foils matches, sample by sample, the
/// analytic solution of the system built independently from (M + A_f, B + B_f, C + C_f), and
/// the pitch damping ratio from the simulated log decrement matches the predicted one.
#[test]
fn fixed_tfoil_adds_the_predicted_pitch_damping() {
    let db = db();
    let r = settings(SEA, ControllerConfig::Passive {}, 0.005, 30.0);
    // Foils only (the tab's linear terms are control derivatives only).
    let act: ActuatorsConfig =
        serde_json::from_str(r#"{"tfoil": {"lt_m": 1.0, "area_m2": 0.02, "aspect_ratio": 3.0}}"#)
            .unwrap();
    let acts = ActuatorSet::from_config(&act).unwrap();
    let field = r.sea.realise(1, db.speed_mps);
    let (hull, _, _) = {
        let mut rr = settings(SEA, ControllerConfig::Passive {}, 0.005, 30.0);
        rr.actuators = ActuatorSet::empty();
        ridecontrol::scenario::run::build_plants(&db, &rr, &field).unwrap()
    };
    let terms = acts.linear_terms(db.rho_kg_m3, db.speed_mps);
    let u = db.speed_mps;
    let k_one = 0.5 * db.rho_kg_m3 * u * u * 0.02 * ridecontrol::actuators::lift_slope_eq9(3.0);
    approx::assert_relative_eq!(terms.b55, 2.0 * k_one / u, max_relative = 1e-12);
    let plant = plant_with_lift_terms(&hull, &terms).unwrap();
    // Independent prediction: 2-DOF system with the foil terms added by hand.
    let m0 = hull.mass_matrix;
    let mm = nalgebra::Matrix2::new(
        m0[0][0] + terms.a33,
        m0[0][1] + terms.a35,
        m0[1][0] + terms.a35,
        m0[1][1] + terms.a55,
    );
    // Hull damping and stiffness rows from the hull plant: F = M·acc rows.
    let minv = mm.try_inverse().unwrap();
    let mut a_pred = DMatrix::zeros(4, 4);
    a_pred[(0, 2)] = 1.0;
    a_pred[(1, 3)] = 1.0;
    let mut f = DMatrix::zeros(2, 4);
    for j in 0..4 {
        for i in 0..2 {
            f[(i, j)] = m0[i][0] * hull.a[(2, j)] + m0[i][1] * hull.a[(3, j)];
        }
    }
    f[(1, 3)] -= 2.0 * k_one / u; // pitch damping l_T² K/U per foil, l_T = 1
    f[(0, 2)] -= 2.0 * k_one / u;
    f[(0, 3)] += 2.0 * k_one / u;
    f[(1, 2)] += 2.0 * k_one / u;
    f[(0, 1)] -= 2.0 * k_one;
    f[(1, 1)] += 2.0 * k_one;
    for j in 0..4 {
        for i in 0..2 {
            a_pred[(2 + i, j)] = minv[(i, 0)] * f[(0, j)] + minv[(i, 1)] * f[(1, j)];
        }
    }
    // Decay test: start on the predicted pitch mode alone, x0 = Re(v) with v its
    // eigenvector, so the simulated pitch is 0.02 e^{σt} cos(ω_d t) and the ratio of
    // successive maxima gives the damping ratio directly.
    let eig = a_pred.complex_eigenvalues();
    let vec_of = |l: Complex64| {
        let c = |i: usize, j: usize| Complex64::new(a_pred[(i, j)], 0.0);
        let v0 = -(c(2, 1) + c(2, 3) * l) / (c(2, 0) + c(2, 2) * l - l * l);
        [v0, Complex64::new(1.0, 0.0), v0 * l, l]
    };
    let lp = *eig
        .iter()
        .filter(|l| l.im > 0.0)
        .min_by(|a, b| vec_of(**a)[0].norm().total_cmp(&vec_of(**b)[0].norm()))
        .unwrap();
    let v = vec_of(lp);
    let x0: Vec<f64> = v.iter().map(|c| 0.02 * c.re).collect();
    let cfg = SimConfig {
        dt_s: 0.005,
        duration_s: 8.0,
        initial_state: x0.clone(),
        ..SimConfig::default()
    };
    let mut hook = ClosedLoop::new(
        acts.clone(),
        Box::new(Passive::new(acts.len())),
        db.rho_kg_m3,
        u,
        0.005,
        0.0,
        None,
        None,
    )
    .unwrap();
    let mut sim = Simulation::new(plant, &[], cfg).unwrap();
    let mut obs = VecObserver::default();
    sim.run_with(&mut hook, &mut obs).unwrap();
    let mut max_err: f64 = 0.0;
    for s in obs.samples.iter().step_by(50) {
        let e = ridecontrol::model::expm::expm(&(&a_pred * s.t_s)).unwrap();
        let x = e * nalgebra::DVector::from_vec(x0.clone());
        max_err = max_err.max((x[1] - s.pitch_rad).abs());
    }
    assert!(max_err < 1e-9 * 0.02, "max pitch error {max_err}");
    let p: Vec<(f64, f64)> = obs.samples.iter().map(|s| (s.t_s, s.pitch_rad)).collect();
    let peaks: Vec<(f64, f64)> = p
        .windows(3)
        .filter(|w| w[1].1 > w[0].1 && w[1].1 >= w[2].1 && w[1].1 > 0.0)
        .map(|w| w[1])
        .collect();
    assert!(peaks.len() >= 3, "{} peaks", peaks.len());
    let cycles = (peaks.len() - 1).min(3);
    let delta = (peaks[0].1 / peaks[cycles].1).ln() / cycles as f64;
    let zeta_sim = delta / (4.0 * std::f64::consts::PI.powi(2) + delta * delta).sqrt();
    let zeta_pred = -lp.re / lp.norm();
    approx::assert_relative_eq!(zeta_sim, zeta_pred, max_relative = 0.02);
    let wd = lp.im;
    // And the foils do add damping relative to the naked hull.
    let eig0 = hull.a.complex_eigenvalues();
    let l0 = eig0
        .iter()
        .filter(|v| v.im > 0.0)
        .min_by(|a, b| (a.im - wd).abs().total_cmp(&(b.im - wd).abs()))
        .unwrap();
    assert!(zeta_pred > -l0.re / l0.norm());
}

/// Zero PID gains reproduce the passive run bit for bit (motions, actuators, metrics).
#[test]
fn zero_gains_reproduce_the_passive_run_bit_for_bit() {
    let (m0, o0) = run(&settings(SEA, ControllerConfig::Passive {}, 0.01, 60.0));
    let (m1, o1) = run(&settings(SEA, pid(0.0, 0.0, 0.0), 0.01, 60.0));
    assert_eq!(o0.samples.len(), o1.samples.len());
    for (a, b) in o0.samples.iter().zip(&o1.samples) {
        assert_eq!(a.heave_m.to_bits(), b.heave_m.to_bits());
        assert_eq!(a.pitch_rad.to_bits(), b.pitch_rad.to_bits());
        assert_eq!(a.accel_bow_mps2.to_bits(), b.accel_bow_mps2.to_bits());
        assert_eq!(a.actuators, b.actuators);
    }
    assert_eq!(m0, m1);
}

/// Same settings and seed: identical metrics and samples.
#[test]
fn same_seed_same_result() {
    let r = settings(SEA, pid(-0.3, 0.3, 0.0), 0.01, 60.0);
    let (m0, o0) = run(&r);
    let (m1, o1) = run(&r);
    assert_eq!(m0, m1);
    assert_eq!(o0.samples, o1.samples);
}

/// With strong gains the actuators saturate, yet never exceed their angle and rate limits.
#[test]
fn actuators_never_exceed_their_limits() {
    let r = settings(SEA, pid(-5.0, 5.0, 3.0), 0.01, 120.0);
    let (m, o) = run(&r);
    assert!(
        m.tfoil_limit_fraction > 0.01 || m.tfoil_rate_limit_fraction > 0.01,
        "{m:?}"
    );
    for s in &o.samples {
        for (a, info) in s.actuators.iter().zip(r.actuators.infos()) {
            let l = info.limits;
            assert!(a.actual_rad <= l.max_rad + 1e-12 && a.actual_rad >= l.min_rad - 1e-12);
            assert!(a.rate_rad_s.abs() <= l.rate_rad_s * (1.0 + 1e-9));
        }
    }
}

/// Linear PID (proportional pitch-rate and heave-velocity feedback, no saturation): the
/// time-domain RMS of heave and pitch matches the frequency-domain closed loop on the same
/// components, `σ² = Σ|y_i|²/2`, within 2 %. The frequency-domain model: plant (with the
/// fixed foils' terms) P(jω); control force u = B_δ δ̄; servo as the simulator applies it
/// (the exact discrete lag δ_{k+1} = e δ_k + (1−e) c_k, G(z) = (1−e) z⁻¹/(1 − e z⁻¹), and
/// the force from the step-mean angle δ̄_k = (1−m) c_k + m δ_k, m = (T_a/h)(1 − e), i.e.
/// δ̄ = [(1−m) + m G(z)] c) and the zero-order hold of the force (1 − e^{−jωh})/(jωh);
/// measurement y_sig = S y; command c = −K y_sig.
#[test]
#[allow(clippy::needless_range_loop)]
fn linear_pid_matches_the_frequency_domain_closed_loop_rms() {
    let (kf, kt, kh) = (-0.3, 0.3, 0.2);
    let dt = 0.01;
    let mut r = settings(SEA, pid(kf, kt, kh), dt, 1800.0);
    r.ramp_s = 20.0;
    let (m, o) = run(&r);
    assert!(m.tfoil_limit_fraction <= 0.0 && m.trimtab_limit_fraction <= 0.0);
    assert!(m.tfoil_rate_limit_fraction <= 0.0 && m.trimtab_rate_limit_fraction <= 0.0);
    let db = db();
    let p = prepare_run(&db, &r, None, false).unwrap();
    let acts = r.actuators.actuators();
    let na = acts.len();
    // Gains per actuator on [pitch_rate, heave_velocity].
    let kmat: Vec<[f64; 2]> = acts
        .iter()
        .map(|a| match a.name() {
            n if n.starts_with("tfoil") => [kf, kh],
            _ => [kt, 0.0],
        })
        .collect();
    let bd: Vec<[f64; 2]> = acts
        .iter()
        .map(|a| {
            let t = a.linear_terms(db.rho_kg_m3, db.speed_mps);
            [t.f3_per_rad, t.f5_per_rad]
        })
        .collect();
    let tc = acts[0].servo().limits().time_constant_s;
    let e = (-dt / tc).exp();
    let mm = tc / dt * (1.0 - e);
    let (mut s_heave, mut s_pitch) = (0.0, 0.0);
    for w in &p.waves {
        let om = w.omega_e_rad_s;
        let h = p.plant.frequency_response(om).unwrap();
        let q = w.amplitudes();
        let z = Complex64::from_polar(1.0, om * dt);
        let g = (1.0 - e) / z / (Complex64::new(1.0, 0.0) - e / z);
        let g = g * mm + (1.0 - mm);
        let zoh = if om.abs() > 0.0 {
            (Complex64::new(1.0, 0.0) - Complex64::from_polar(1.0, -om * dt))
                / Complex64::new(0.0, om * dt)
        } else {
            Complex64::new(1.0, 0.0)
        };
        // u = L y_sig with L = Σ_a bd_a (zoh g) (−k_a).
        let mut l = [[Complex64::default(); 2]; 2];
        for a in 0..na {
            for i in 0..2 {
                for j in 0..2 {
                    l[i][j] -= bd[a][i] * kmat[a][j] * g * zoh;
                }
            }
        }
        // y_sig = S H (q + L y_sig), S rows: pitch rate, heave velocity.
        let rows = [
            ridecontrol::model::OUT_PITCH_RATE,
            ridecontrol::model::OUT_HEAVE_VEL,
        ];
        let sh = |r: usize, c: usize| h[(rows[r], c)];
        let mut mat = nalgebra::Matrix2::<Complex64>::identity();
        let mut rhs = nalgebra::Vector2::<Complex64>::zeros();
        for i in 0..2 {
            for j in 0..2 {
                let mut v = Complex64::default();
                for k in 0..2 {
                    v += sh(i, k) * l[k][j];
                }
                mat[(i, j)] -= v;
            }
            rhs[i] = sh(i, 0) * q[0] + sh(i, 1) * q[1];
        }
        let ysig = mat.lu().solve(&rhs).unwrap();
        let uu = [
            l[0][0] * ysig[0] + l[0][1] * ysig[1],
            l[1][0] * ysig[0] + l[1][1] * ysig[1],
        ];
        let y = |row: usize| h[(row, 0)] * (q[0] + uu[0]) + h[(row, 1)] * (q[1] + uu[1]);
        s_heave += y(OUT_HEAVE).norm_sqr() / 2.0;
        s_pitch += y(OUT_PITCH).norm_sqr() / 2.0;
    }
    let fd_heave = s_heave.sqrt();
    let fd_pitch = s_pitch.sqrt().to_degrees();
    // Time-domain RMS over the record after the ramp.
    let post: Vec<_> = o.samples.iter().filter(|s| s.t_s >= r.ramp_s).collect();
    let td_heave = (post.iter().map(|s| s.heave_m.powi(2)).sum::<f64>() / post.len() as f64).sqrt();
    approx::assert_relative_eq!(m.heave_rms_m, td_heave, max_relative = 1e-9);
    approx::assert_relative_eq!(m.heave_rms_m, fd_heave, max_relative = 0.02);
    approx::assert_relative_eq!(m.pitch_rms_deg, fd_pitch, max_relative = 0.02);
}

/// With saturation active, halving dt changes every metric by ≤ 0.5 % (timedomain.md §7).
///
/// The T-foils rate-limit about 10 % of the time (pitch-rate gain 1 s, 3.3 × the shipped one,
/// in a sea three times higher than sea state 5). Measured, dt 0.01 → 0.005: heave 0.04 %,
/// pitch 0.31 %, bow acceleration 0.40 %, CG 0.08 %, stern 0.14 %, ISO MSI 0.23 %. The
/// rate-limit fractions (not optimiser metrics) change by 0.4 % (T-foil) and 0.9 % (tab): a
/// count of flagged steps whose episode boundaries are resolved to one step, first order in dt
/// by definition. History: with the force taken from the servo angle at t_k
/// (reached with the command of t_{k−1}, about 1.5 steps of delay: first order in dt) the
/// shipped gains already changed the stern acceleration by 0.57 %; the servo is now advanced
/// within the step with the exact lag solution and the force uses its step-mean angle
/// ([`ridecontrol::actuators::Servo::update_mean`]). The O'Hanlon MSI is left out: at 0.1 %
/// it sits on the far tail of Φ, where a 0.3 % change of ā moves it by ~1 % relative
/// (0.001 percentage points).
#[test]
fn saturated_run_converges_in_dt() {
    // The shipped gains in a sea three times higher than sea state 5: the foils saturate.
    let g = pid(-1.0, 1.0, 0.0);
    let big = SEA.replace("0.1134", "0.34");
    let (a, _) = run(&settings(&big, g.clone(), 0.01, 600.0));
    let (b, _) = run(&settings(&big, g, 0.005, 600.0));
    eprintln!("dt 0.01: {a:?}\ndt 0.005: {b:?}");
    assert!(
        a.tfoil_limit_fraction > 0.01 || a.tfoil_rate_limit_fraction > 0.01,
        "no saturation"
    );
    let pairs = [
        ("heave_rms_m", a.heave_rms_m, b.heave_rms_m),
        ("pitch_rms_deg", a.pitch_rms_deg, b.pitch_rms_deg),
        (
            "accel_bow_rms_mps2",
            a.accel_bow_rms_mps2,
            b.accel_bow_rms_mps2,
        ),
        (
            "accel_cg_rms_mps2",
            a.accel_cg_rms_mps2,
            b.accel_cg_rms_mps2,
        ),
        (
            "accel_stern_rms_mps2",
            a.accel_stern_rms_mps2,
            b.accel_stern_rms_mps2,
        ),
        ("msi_iso_percent", a.msi_iso_percent, b.msi_iso_percent),
        (
            "tfoil_limit_fraction",
            a.tfoil_limit_fraction,
            b.tfoil_limit_fraction,
        ),
        (
            "trimtab_limit_fraction",
            a.trimtab_limit_fraction,
            b.trimtab_limit_fraction,
        ),
        (
            "tfoil_peak_command_deg",
            a.tfoil_peak_command_deg,
            b.tfoil_peak_command_deg,
        ),
        (
            "tfoil_excess_rms_deg",
            a.tfoil_excess_rms_deg,
            b.tfoil_excess_rms_deg,
        ),
    ];
    for (n, x, y) in pairs {
        if x.abs() < 1e-300 && y.abs() < 1e-300 {
            continue;
        }
        assert!(
            ((x - y) / y).abs() <= 0.005,
            "{n}: dt 0.01 {x}, dt 0.005 {y}"
        );
    }
}

/// A plant made unstable (negative pitch damping added as a "surface" term) diverges: the run
/// stops with `SimError::Diverged` (time and state norm) or, the pitch bound of scenario runs
/// coming first, `SimError::PitchBeyondModel`, and an MCAP log observing it is
/// finished with the failure recorded and closes cleanly with status `failed`.
#[test]
fn divergence_stops_the_run_and_the_log_records_the_failure() {
    let db = db();
    let r = settings(SEA, ControllerConfig::Passive {}, 0.01, 60.0);
    let p = prepare_run(&db, &r, None, true).unwrap();
    let terms = ridecontrol::actuators::LinearLiftTerms {
        b55: -50.0 * p.plant.mass_matrix[1][1],
        ..Default::default()
    };
    let plant = plant_with_lift_terms(&p.plant, &terms).unwrap();
    assert!(plant.max_pole_real() > 0.0);
    let mut hook = p.hook;
    let mut sim = Simulation::new(plant, &p.waves, p.sim).unwrap();
    let mut info = ridecontrol::log::synthetic::run_info(60.0, 0.01, 3);
    info.loops.clear();
    let scene = ridecontrol::log::synthetic::scene();
    let mut log = ridecontrol::log::McapLogger::new(
        std::io::Cursor::new(Vec::new()),
        &info,
        &scene,
        ridecontrol::log::LogOptions {
            log_every: 10,
            ..Default::default()
        },
    )
    .unwrap();
    let err = sim.run_with(&mut hook, &mut log).unwrap_err();
    match &err {
        ridecontrol::sim::SimError::Diverged {
            t_s, state_norm, ..
        } => {
            assert!(*t_s > 0.0 && *t_s < 60.0 && state_norm.is_finite());
        }
        // the scenario path bounds the pitch too (MAX_PITCH_RAD): whichever limit comes first
        ridecontrol::sim::SimError::PitchBeyondModel {
            t_s,
            pitch_deg,
            limit_deg,
        } => {
            assert!(*t_s > 0.0 && *t_s < 60.0 && pitch_deg.abs() > *limit_deg);
        }
        e => panic!("expected divergence, got {e}"),
    }
    assert!(log.failure().unwrap().contains("diverged"));
    let closed = log.close(&Default::default()).unwrap();
    assert!(closed.failure.unwrap().contains("diverged"));
    let bytes = closed.sink.into_inner();
    let text = String::from_utf8_lossy(&bytes);
    assert!(text.contains("failed"));
}

/// What the observer reads does not change the run: the metrics of a metrics-only run
/// (`SampleDetail::Metrics`: four plant outputs per step, the controller's signals evaluated
/// only at its 50 Hz sample instants) equal bit for bit those of a fully recorded run, with
/// and without the foils' orbital velocity (then each foil position's induced angle of
/// attack is one derived plant channel).
#[test]
fn metrics_only_and_fully_recorded_runs_are_the_same_run() {
    for orbital in [false, true] {
        let mut r = settings(SEA, pid(-0.3, 0.3, 0.1), 0.01, 40.0);
        if let ControllerConfig::Pid { sample_rate_hz, .. } = &mut r.controller {
            *sample_rate_hz = Some(50.0);
        }
        if orbital {
            let act: ActuatorsConfig = serde_json::from_str(&ACT.replace(
                r#""aspect_ratio": 3.0,"#,
                r#""aspect_ratio": 3.0, "depth_m": 0.15, "include_orbital_velocity": true,"#,
            ))
            .unwrap();
            r.actuators = ActuatorSet::from_config(&act).unwrap();
        }
        let (full, obs) = run(&r);
        assert!(obs.samples.len() > 1000);
        let p = prepare_run(&db(), &r, None, false).unwrap();
        let mut hook = p.hook;
        let mut sim = Simulation::new(p.plant, &p.waves, p.sim).unwrap();
        let mut m = MetricsConfig::new(r.dt_s, r.actuators.infos());
        m.start_time_s = r.ramp_s;
        let mut acc = MetricsAccumulator::new(m);
        sim.run_with(&mut hook, &mut acc).unwrap();
        assert_eq!(acc.summary(), full, "orbital {orbital}");
        assert!(full.heave_rms_m > 0.0 && full.tfoil_peak_command_deg > 0.0);
    }
}

/// The port/starboard twins' shared step (`ClosedLoop::set_share_twins`, on by default)
/// changes no bit of any recorded sample against stepping every actuator on its own: with a
/// symmetric controller (twins stay together), with loops that differ per side and saturate
/// (the foils part at once, the tabs part when the starboard-only loop first acts), with rate
/// and angle limits active, at 50 Hz sampling, and with the orbital velocity (derived
/// channels).
#[test]
fn twin_sharing_changes_no_bit() {
    let asym: ControllerConfig = serde_json::from_str(
        r#"{"type": "pid", "loops": [
        {"actuators": ["tfoil_port"], "signal": "pitch_rate", "kp": -3.0, "ki": -2.0,
         "kd": -0.05},
        {"actuators": ["tfoil_stbd", "tfoil_port"], "signal": "vertical_velocity", "x_m": 1.0,
         "kp": 4.0, "ki": 1.0, "anti_windup": "back_calculation", "tracking_time_s": 0.05},
        {"actuators": ["trimtab_port", "trimtab_stbd"], "signal": "pitch", "kp": 8.0,
         "ki": 3.0},
        {"actuators": ["trimtab_stbd"], "signal": "heave_acceleration", "kp": 0.05}]}"#,
    )
    .unwrap();
    let mut cases = vec![
        ("symmetric", pid(-6.0, 20.0, 0.5), false),
        ("asymmetric", asym.clone(), false),
        ("orbital", pid(-6.0, 20.0, 0.5), true),
    ];
    let mut slow = pid(-0.3, 0.3, 0.1);
    if let ControllerConfig::Pid { sample_rate_hz, .. } = &mut slow {
        *sample_rate_hz = Some(50.0);
    }
    cases.push(("50 Hz", slow, false));
    let mut limits_seen = (0usize, 0usize);
    for (name, ctl, orbital) in cases {
        let mut r = settings(SEA, ctl, 0.01, 30.0);
        if orbital {
            let act: ActuatorsConfig = serde_json::from_str(&ACT.replace(
                r#""aspect_ratio": 3.0,"#,
                r#""aspect_ratio": 3.0, "depth_m": 0.15, "include_orbital_velocity": true,"#,
            ))
            .unwrap();
            r.actuators = ActuatorSet::from_config(&act).unwrap();
        }
        let mut records = Vec::new();
        for share in [true, false] {
            let p = prepare_run(&db(), &r, None, true).unwrap();
            let mut hook = p.hook;
            hook.set_share_twins(share);
            let mut sim = Simulation::new(p.plant, &p.waves, p.sim).unwrap();
            let mut obs = VecObserver::default();
            sim.run_with(&mut hook, &mut obs).unwrap();
            // Every number of every sample, as bits (Debug prints floats exactly).
            records.push(format!("{:?}", obs.samples));
            let last = hook.actuators().actuators();
            records.push(format!(
                "{:?}",
                last.iter().map(|a| a.servo()).collect::<Vec<_>>()
            ));
            for s in &obs.samples {
                for a in &s.actuators {
                    limits_seen.0 += usize::from(a.at_angle_limit);
                    limits_seen.1 += usize::from(a.at_rate_limit);
                }
            }
        }
        assert_eq!(records[0], records[2], "{name}: samples");
        assert_eq!(records[1], records[3], "{name}: final servo states");
    }
    assert!(limits_seen.0 > 0 && limits_seen.1 > 0, "{limits_seen:?}");
}
