//! The modal (real block-diagonal) form of the exact stepper's linear algebra: the
//! decomposition itself on the project's plants, and the modal stepper against the dense one.

use nalgebra::DMatrix;
use num_complex::Complex64;
use ridecontrol::model::expm::{expm, real_modal};
use ridecontrol::model::synthetic::SyntheticHull;
use ridecontrol::model::{
    constant_coefficient, fluid_memory, FitOptions, FrozenFrequency, MeasurePoint, Plant, PlantKind,
};
use ridecontrol::rng::Rng;
use ridecontrol::sim::{ExactStepper, Stepper, WaveComponent};
use std::f64::consts::PI;

#[allow(dead_code)]
#[path = "../src/sim/kernel.rs"]
mod kernel;

fn grid(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| (lo.ln() + (hi / lo).ln() * i as f64 / (n - 1) as f64).exp())
        .collect()
}

/// The synthetic-hull plants of `benches/sim.rs` (fluid memory, constant coefficient).
fn synthetic_plants() -> (Plant, Plant) {
    let hull = SyntheticHull::default();
    let db = hull.database(10.0, PI, &grid(0.35, 1.45, 30), &grid(0.1, 15.0, 120));
    let pts = [
        MeasurePoint::new("bow", 18.0),
        MeasurePoint::new("cg", 0.0),
        MeasurePoint::new("stern", -17.0),
    ];
    let (fm, _) = fluid_memory(&db, &FitOptions::default(), &pts).expect("fit");
    let cc = constant_coefficient(&db, &FrozenFrequency::Given(1.5), &pts).expect("plant");
    (fm, cc)
}

/// The run plants (with the surfaces' linear terms) of a scenario file.
fn scenario_plant(
    name: &str,
    choice: ridecontrol::scenario::run::PlantChoice,
) -> Option<ridecontrol::scenario::run::PreparedRun> {
    use ridecontrol::scenario::run::{prepare_run, RunSettings};
    use ridecontrol::scenario::{Scenario, ScenarioFile};
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
    let file: ScenarioFile =
        serde_json::from_str(&std::fs::read_to_string(dir.join(name)).ok()?).ok()?;
    let hull: Option<ridecontrol::hull::HullFile> = file.hull_file().map(|h| {
        serde_json::from_str(&std::fs::read_to_string(dir.join(h)).expect("hull")).expect("hull")
    });
    let scenario = Scenario::new(&file, hull.as_ref()).ok()?;
    let db = ridecontrol::hydro::database(&scenario.hydro_input()).ok()?;
    let mut run = RunSettings::new(&file, &scenario).ok()?;
    run.plant = choice;
    prepare_run(&db, &run, None, false).ok()
}

fn describe(label: &str, a: &DMatrix<f64>) {
    match real_modal(a) {
        Some(m) => {
            let minsep = {
                let mut s = f64::INFINITY;
                for i in 0..m.lambda.len() {
                    for j in 0..i {
                        s = s.min((m.lambda[i] - m.lambda[j]).norm());
                    }
                }
                s
            };
            eprintln!(
                "{label}: n = {}, pairs = {}, cond1(V) = {:.3e}, residual = {:.2e}, min |λi−λj| = {minsep:.3e}, max|λ| = {:.3e}",
                a.nrows(),
                m.pairs,
                m.cond1,
                m.residual,
                m.lambda.iter().map(|l| l.norm()).fold(0.0, f64::max)
            );
        }
        None => eprintln!("{label}: no modal form"),
    }
}

/// The conditioning of the modal basis on the project's plants (a report, run with
/// `--ignored --nocapture`).
#[test]
#[ignore]
fn report_modal_conditioning_of_the_project_plants() {
    use ridecontrol::scenario::run::PlantChoice;
    let (fm, cc) = synthetic_plants();
    describe("synthetic FM", &fm.a);
    describe("synthetic CC", &cc.a);
    for name in [
        "wpc_sea_state5_rcs.json",
        "wpc_sea_state5_naked.json",
        "wpc_fn04_head.json",
        "wpc_fn05_head.json",
        "wpc_regular_fn04_rcs.json",
        "wpc_regular_fn05_rcs.json",
        "paper_case_irregular.json",
        "paper_case1.json",
        "paper_case2.json",
        "wigley3.json",
    ] {
        for choice in [PlantChoice::FluidMemory, PlantChoice::ConstantCoefficient] {
            match scenario_plant(name, choice) {
                Some(p) => {
                    describe(&format!("{name} {choice:?} (run plant)"), &p.plant.a);
                    describe(&format!("{name} {choice:?} (hull plant)"), &p.hull_plant.a);
                }
                None => eprintln!("{name} {choice:?}: not built"),
            }
        }
    }
}

/// A plant with the given A, B = [e_last, e_last] scaled, C = I (all states as outputs), D = 0.
fn plant_of(a: DMatrix<f64>) -> Plant {
    let n = a.nrows();
    let b = DMatrix::from_fn(n, 2, |i, j| {
        if i + 1 == n {
            1.0
        } else {
            0.1 * (j + 1) as f64
        }
    });
    Plant {
        kind: PlantKind::FluidMemory,
        a,
        b,
        c: DMatrix::identity(n, n),
        d: DMatrix::zeros(n, 2),
        state_names: (0..n).map(|i| format!("x{i}")).collect(),
        input_names: vec!["f3".into(), "f5".into()],
        output_names: (0..n).map(|i| format!("x{i}")).collect(),
        points: vec![],
        speed_mps: 0.0,
        mass_matrix: [[1.0, 0.0], [0.0, 1.0]],
        restoring: [[0.0, 0.0], [0.0, 0.0]],
    }
}

fn waves(n: usize, seed: u64, scale: f64) -> Vec<WaveComponent> {
    let mut rng = Rng::new(seed);
    (0..n)
        .map(|i| WaveComponent {
            omega_e_rad_s: 0.3 + 2.0 * (i as f64 + rng.uniform()) / n as f64,
            f3_n: Complex64::new(rng.normal(), rng.normal()) * scale,
            f5_nm: Complex64::new(rng.normal(), rng.normal()) * scale * 10.0,
            phase_rad: rng.uniform_in(0.0, 2.0 * PI),
        })
        .collect()
}

/// Run the modal and the dense stepper side by side for `steps` with the same feedback
/// u = −g (y_0, y_1) (so Γ is exercised) and every output tracked in one and untracked in
/// the other; returns per output max_k |y_modal − y_dense| / max_k |y_dense|, and the same
/// for the full state and the wave force.
fn modal_vs_dense(
    plant: &Plant,
    waves: &[WaveComponent],
    h: f64,
    ramp_s: f64,
    steps: usize,
    gain: [f64; 2],
    x0: &[f64],
) -> (Vec<f64>, f64, f64) {
    let mut m = ExactStepper::new(plant, h, waves, ramp_s, x0).expect("modal");
    let mut d = ExactStepper::new_dense(plant, h, waves, ramp_s, x0).expect("dense");
    assert!(m.is_modal(), "the plant should have a modal form");
    assert!(!d.is_modal());
    let p = plant.n_outputs();
    let n = plant.n_states();
    let tracked: Vec<usize> = (0..p.min(8)).collect();
    m.track_outputs(&tracked);
    let (mut diff, mut peak) = (vec![0.0f64; p], vec![0.0f64; p]);
    let (mut xd, mut xm) = (vec![0.0; n], vec![0.0; n]);
    let (mut sd, mut sp, mut fd, mut fp) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    let mut u = [0.0, 0.0];
    for k in 0..steps {
        for j in 0..p {
            let (a, b) = (m.output(j, &u), d.output(j, &u));
            diff[j] = diff[j].max((a - b).abs());
            peak[j] = peak[j].max(b.abs());
        }
        if k % 97 == 0 {
            m.state(&mut xm);
            d.state(&mut xd);
            for (a, b) in xm.iter().zip(&xd) {
                sd = sd.max((a - b).abs());
                sp = sp.max(b.abs());
            }
            let (a, b) = (m.wave_force(), d.wave_force());
            for c in 0..2 {
                fd = fd.max((a[c] - b[c]).abs());
                fp = fp.max(b[c].abs());
            }
        }
        u = [
            -gain[0] * d.output(0, &[0.0, 0.0]),
            -gain[1] * d.output(1, &[0.0, 0.0]),
        ];
        m.step(&u);
        d.step(&u);
    }
    let rel: Vec<f64> = diff
        .iter()
        .zip(&peak)
        .map(|(a, b)| a / b.max(1e-300))
        .collect();
    (rel, sd / sp.max(1e-300), fd / fp.max(1e-300))
}

#[test]
fn real_modal_known_answers_and_residual() {
    // Two oscillators and a real mode: eigenvalues −0.1 ± 2i, −0.5 ± 0.3i, −3.
    let a = DMatrix::from_row_slice(
        5,
        5,
        &[
            0.0, 1.0, 0.0, 0.0, 0.0, //
            -4.01, -0.2, 0.3, 0.0, 0.0, //
            0.0, 0.0, 0.0, 1.0, 0.0, //
            0.0, 0.0, -0.34, -1.0, 0.7, //
            0.0, 0.0, 0.0, 0.0, -3.0,
        ],
    );
    let m = real_modal(&a).expect("modal form");
    assert_eq!(m.pairs, 2);
    assert_eq!(m.lambda.len(), 3);
    let mut want = vec![
        Complex64::new(-0.1, 2.0),
        Complex64::new(-0.5, 0.3),
        Complex64::new(-3.0, 0.0),
    ];
    let mut got = m.lambda.clone();
    let key = |c: &Complex64| (c.re * 1e6).round() as i64;
    want[..2].sort_by_key(key);
    got[..2].sort_by_key(key);
    for (g, w) in got.iter().zip(&want) {
        assert!((g - w).norm() < 1e-12, "{g} vs {w}");
    }
    // A V = V Λ, V V⁻¹ = I, ‖V‖₂ ≤ 1 (via the 1-∞ bound).
    let r = &a * &m.v - &m.v * m.lambda_matrix();
    assert!(r.abs().max() < 1e-14, "residual {:e}", r.abs().max());
    assert!(m.residual < 1e-14);
    let id = &m.v * &m.v_inv;
    assert!((id - DMatrix::<f64>::identity(5, 5)).abs().max() < 1e-13);
    let n1 = m.v.column_iter().map(|c| c.abs().sum()).fold(0.0, f64::max);
    let ninf = m.v.row_iter().map(|c| c.abs().sum()).fold(0.0, f64::max);
    assert!((n1 * ninf).sqrt() <= 1.0 + 1e-14);
    assert!(m.cond1 >= 1.0 && m.cond1 < 1e3);
    // Pair columns: Re v ⟂ Im v.
    for k in 0..m.pairs {
        let d = m.v.column(2 * k).dot(&m.v.column(2 * k + 1));
        assert!(d.abs() < 1e-14, "pair {k}: Re v · Im v = {d:e}");
    }
}

#[test]
fn defective_and_rigid_body_plants_fall_back_to_the_dense_form() {
    // A Jordan block (double eigenvalue −1, one eigenvector): V is singular in exact
    // arithmetic, so cond(V) is huge or the form is refused.
    let jordan = DMatrix::from_row_slice(3, 3, &[-1.0, 1.0, 0.0, 0.0, -1.0, 0.5, 0.0, 0.0, -2.0]);
    if let Some(m) = real_modal(&jordan) {
        assert!(
            m.cond1 > ExactStepper::MAX_MODAL_COND,
            "Jordan block: cond1 {:e}",
            m.cond1
        );
    }
    // A free (no restoring, undamped) rigid-body heave mode: a double zero eigenvalue with a
    // Jordan chain, plus a damped pitch oscillator.
    let rigid = DMatrix::from_row_slice(
        4,
        4,
        &[
            0.0, 0.0, 1.0, 0.0, //
            0.0, 0.0, 0.0, 1.0, //
            0.0, 0.0, 0.0, 0.0, //
            0.0, -2.0, 0.0, -0.4,
        ],
    );
    if let Some(m) = real_modal(&rigid) {
        assert!(
            m.cond1 > ExactStepper::MAX_MODAL_COND,
            "rigid body: cond1 {:e}",
            m.cond1
        );
    }
    let w = waves(7, 5, 1.0);
    for a in [jordan, rigid] {
        let plant = plant_of(a.clone());
        let n = plant.n_states();
        let x0: Vec<f64> = (0..n).map(|i| 0.1 * (i + 1) as f64).collect();
        let mut s = ExactStepper::new(&plant, 0.01, &w, 1.0, &x0).expect("stepper");
        assert!(!s.is_modal(), "a defective A must use the dense form");
        let mut d = ExactStepper::new_dense(&plant, 0.01, &w, 1.0, &x0).expect("dense");
        for _ in 0..300 {
            s.step(&[0.3, -0.1]);
            d.step(&[0.3, -0.1]);
        }
        for j in 0..n {
            assert_eq!(
                s.output(j, &[0.0, 0.0]).to_bits(),
                d.output(j, &[0.0, 0.0]).to_bits()
            );
        }
    }
}

#[test]
fn repeated_but_diagonalisable_eigenvalues_keep_the_modal_form() {
    // Two identical decoupled oscillators and two equal real modes: repeated eigenvalues
    // with independent eigenvectors (as the port/starboard or identical kernel fits give).
    let mut a = DMatrix::zeros(6, 6);
    for o in [0, 2] {
        a[(o, o + 1)] = 1.0;
        a[(o + 1, o)] = -2.25;
        a[(o + 1, o + 1)] = -0.3;
    }
    a[(4, 4)] = -0.7;
    a[(5, 5)] = -0.7;
    let m = real_modal(&a).expect("modal form");
    assert!(m.cond1 < 1e2, "cond1 {:e}", m.cond1);
    assert!(m.residual < 1e-14);
    let plant = plant_of(a);
    let (rel, xs, _) = modal_vs_dense(&plant, &waves(9, 2, 1.0), 0.01, 2.0, 3000, [0.2, 0.1], &[]);
    for r in rel.iter().chain([&xs]) {
        assert!(*r < 1e-12, "modal vs dense {r:e}");
    }
}

/// The modal stepper reproduces the dense one on the synthetic fluid-memory plant of the
/// benches (14 states) and its constant-coefficient plant, 1200 s, 200 components, ramp,
/// output feedback on two outputs: the transformation's error, outputs relative to their
/// peak, is below 1e-10 (cond(V) u ≈ 5e-14 per step accumulates to ~1e-12 observed).
#[test]
fn modal_form_matches_the_dense_form_over_a_1200_s_run() {
    let (fm, cc) = synthetic_plants();
    let w = {
        let hull = SyntheticHull::default();
        let mut rng = Rng::new(1);
        (0..200)
            .map(|i| {
                let om = 0.3 + 1.2 * (i as f64 + rng.uniform()) / 200.0;
                let we = om + om * om * 10.0 / hull.g_m_s2;
                let (f3, f5) = hull.excitation(om, PI);
                WaveComponent {
                    omega_e_rad_s: we,
                    f3_n: f3 * 0.02,
                    f5_nm: f5 * 0.02,
                    phase_rad: rng.uniform_in(0.0, 2.0 * PI),
                }
            })
            .collect::<Vec<_>>()
    };
    for (name, plant, gain) in [("fm", &fm, [1.0e5, 1.0e6]), ("cc", &cc, [1.0e5, 1.0e6])] {
        let (rel, xs, fs) = modal_vs_dense(plant, &w, 0.01, 20.0, 120_000, gain, &[]);
        let worst = rel.iter().cloned().fold(0.0, f64::max);
        eprintln!(
            "{name}: outputs {worst:.2e} (per output {:?}), state {xs:.2e}, force {fs:.2e}",
            rel.iter().map(|r| format!("{r:.1e}")).collect::<Vec<_>>()
        );
        assert!(worst < 1e-10 && xs < 1e-10, "{name}: {worst:e} {xs:e}");
        assert!(
            fs < 1e-13,
            "the wave force does not depend on the basis: {fs:e}"
        );
    }
}

/// The same on the main run's plant (WPC fluid memory with the surfaces' terms, 30 states) and
/// its 200-component sea, 1200 s (`--ignored`: builds the strip-theory database).
#[test]
#[ignore]
fn modal_form_matches_the_dense_form_on_the_wpc_plant() {
    use ridecontrol::scenario::run::PlantChoice;
    for choice in [PlantChoice::FluidMemory, PlantChoice::ConstantCoefficient] {
        let run = scenario_plant("wpc_sea_state5_rcs.json", choice).expect("run");
        let plant = &run.plant;
        let m = real_modal(&plant.a).expect("modal");
        let (rel, xs, fs) = modal_vs_dense(
            plant,
            &run.waves,
            run.sim.dt_s,
            run.sim.ramp_s,
            120_000,
            [5.0, 5.0],
            &[],
        );
        let worst = rel.iter().cloned().fold(0.0, f64::max);
        eprintln!(
            "WPC {choice:?}: n = {}, cond1 {:.2e}: outputs {worst:.2e} (per output {:?}), state {xs:.2e}, force {fs:.2e}",
            plant.n_states(),
            m.cond1,
            rel.iter().map(|r| format!("{r:.1e}")).collect::<Vec<_>>()
        );
        assert!(worst < 1e-10 && xs < 1e-10);
    }
}

/// The particular-solution bound and x0 handling agree with the dense form; the modal
/// divergence norm bounds ‖x_h‖ from above and `diverged` decides exactly.
#[test]
fn modal_bound_initial_state_and_divergence_norm() {
    let (fm, _) = synthetic_plants();
    let w = waves(30, 3, 1.0e4);
    let n = fm.n_states();
    let x0: Vec<f64> = (0..n).map(|i| 0.01 * (i as f64 - 4.0)).collect();
    let mut m = ExactStepper::new(&fm, 0.01, &w, 5.0, &x0).unwrap();
    let mut d = ExactStepper::new_dense(&fm, 0.01, &w, 5.0, &x0).unwrap();
    assert!(m.is_modal());
    approx::assert_relative_eq!(
        m.particular_bound(),
        d.particular_bound(),
        max_relative = 1e-10
    );
    let (mut xm, mut xd) = (vec![0.0; n], vec![0.0; n]);
    m.state(&mut xm);
    d.state(&mut xd);
    for (a, b) in xm.iter().zip(&x0) {
        approx::assert_abs_diff_eq!(a, b, epsilon = 1e-12);
    }
    for _ in 0..1000 {
        m.step(&[1e4, -2e5]);
        d.step(&[1e4, -2e5]);
        let (nm, nd) = (m.divergence_norm(), d.divergence_norm());
        assert!(nm >= nd * (1.0 - 1e-9), "modal bound {nm} below ‖x_h‖ {nd}");
        for limit in [0.5 * nd, 0.999 * nd, 1.001 * nd, 2.0 * nd] {
            assert_eq!(
                m.diverged(limit),
                d.diverged(limit),
                "limit {limit} vs ‖x_h‖ {nd}"
            );
        }
    }
    assert!(!m.diverged(f64::INFINITY));
}

/// The modal kernel: the same bits on every instruction set, the fused tracked rows and norm
/// equal `modal_dot`, and the update is e^{Λh} z + Γ_z u.
#[test]
fn modal_kernel_bits_on_every_isa_and_known_answer() {
    let mut rng = Rng::new(9);
    let isas: Vec<kernel::Isa> = kernel::Isa::ALL
        .iter()
        .copied()
        .filter(|&i| kernel::supported(i))
        .collect();
    for n in [1usize, 2, 3, 5, 8, 14, 30, 31, 97] {
        let np = kernel::padded(n);
        for m in 0..=8 {
            let mut coef = vec![0.0; 4 * np];
            for v in coef.iter_mut().take(4 * np) {
                *v = rng.normal();
            }
            // Padding rows are zero, as the stepper builds them.
            for k in 0..4 {
                for i in n..np {
                    coef[k * np + i] = 0.0;
                }
            }
            let z0: Vec<f64> = (0..np)
                .map(|i| if i < n { rng.normal() } else { 0.0 })
                .collect();
            let c: Vec<f64> = (0..m * np)
                .map(|i| if i % np < n { rng.normal() } else { 0.0 })
                .collect();
            let u = [rng.normal(), rng.normal() * 10.0];
            let mut results = Vec::new();
            for &isa in &isas {
                let mut z = z0.clone();
                let mut cx = vec![0.0; m];
                let nn = kernel::modal_step_on(isa, &coef, &mut z, u, &c, &mut cx);
                for j in 0..m {
                    let d = kernel::modal_dot_on(isa, &c[j * np..(j + 1) * np], &z);
                    assert_eq!(d.to_bits(), cx[j].to_bits(), "{isa:?} n {n} m {m} row {j}");
                }
                assert_eq!(kernel::modal_dot_on(isa, &z, &z).to_bits(), nn.to_bits());
                results.push((z, cx, nn));
            }
            for r in &results[1..] {
                assert_eq!(
                    r.0.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
                    results[0].0.iter().map(|v| v.to_bits()).collect::<Vec<_>>()
                );
                assert_eq!(r.2.to_bits(), results[0].2.to_bits());
            }
            // Known answer.
            let (z, _, _) = &results[0];
            for i in 0..np {
                let want = coef[i] * z0[i]
                    + coef[np + i] * z0[i ^ 1]
                    + coef[2 * np + i] * u[0]
                    + coef[3 * np + i] * u[1];
                approx::assert_abs_diff_eq!(z[i], want, epsilon = 1e-13 * (1.0 + want.abs()));
            }
        }
    }
}

/// The modal Φ_z, Γ_z are the exact discretisation: V Φ_z V⁻¹ = e^{Ah} and the
/// zero-order-hold response to a held input matches Van Loan's Γ through the stepper.
#[test]
fn modal_discretisation_equals_the_matrix_exponential() {
    let (fm, cc) = synthetic_plants();
    for plant in [&fm, &cc] {
        let h = 0.01;
        let n = plant.n_states();
        let phi = expm(&(&plant.a * h)).unwrap();
        // Step the homogeneous part from each basis vector (no waves) and compare columns.
        for col in 0..n {
            let mut x0 = vec![0.0; n];
            x0[col] = 1.0;
            let mut s = ExactStepper::new(plant, h, &[], 0.0, &x0).unwrap();
            assert!(s.is_modal());
            s.step(&[0.0, 0.0]);
            let mut x = vec![0.0; n];
            s.state(&mut x);
            for row in 0..n {
                approx::assert_abs_diff_eq!(x[row], phi[(row, col)], epsilon = 1e-12);
            }
        }
        let mut s = ExactStepper::new(plant, h, &[], 0.0, &[]).unwrap();
        let mut d = ExactStepper::new_dense(plant, h, &[], 0.0, &[]).unwrap();
        s.step(&[1.0e5, 2.0e6]);
        d.step(&[1.0e5, 2.0e6]);
        let (mut xs, mut xd) = (vec![0.0; n], vec![0.0; n]);
        s.state(&mut xs);
        d.state(&mut xd);
        let scale = xd.iter().map(|v| v.abs()).fold(0.0, f64::max);
        for (a, b) in xs.iter().zip(&xd) {
            approx::assert_abs_diff_eq!(a, b, epsilon = 1e-12 * scale);
        }
    }
}

/// The modal dot products follow the documented 8-lane order, written out here: lane
/// i mod 8 accumulates `fma(c_i, z_i, acc)` in increasing i, the lanes combined as
/// ((0+1)+(2+3))+((4+5)+(6+7)), on every instruction set; and the test discriminates (the
/// 4-lane order used before differs on the same data).
#[test]
fn modal_dot_follows_the_documented_eight_lane_order() {
    let mut rng = Rng::new(21);
    let mut differs = false;
    for n in [8usize, 16, 30, 97] {
        let np = kernel::padded(n);
        let pad = |v: f64, i: usize| if i < n { v } else { 0.0 };
        let c: Vec<f64> = (0..np)
            .map(|i| pad(rng.normal() * 10f64.powf(rng.uniform_in(-3.0, 3.0)), i))
            .collect();
        let z: Vec<f64> = (0..np).map(|i| pad(rng.normal(), i)).collect();
        let mut acc = [0.0f64; 8];
        for i in 0..np {
            acc[i % 8] = c[i].mul_add(z[i], acc[i % 8]);
        }
        let want =
            ((acc[0] + acc[1]) + (acc[2] + acc[3])) + ((acc[4] + acc[5]) + (acc[6] + acc[7]));
        let mut acc4 = [0.0f64; 4];
        for i in 0..np {
            acc4[i % 4] = c[i].mul_add(z[i], acc4[i % 4]);
        }
        let four = (acc4[0] + acc4[1]) + (acc4[2] + acc4[3]);
        differs |= four.to_bits() != want.to_bits();
        for isa in kernel::Isa::ALL
            .into_iter()
            .filter(|&i| kernel::supported(i))
        {
            let got = kernel::modal_dot_on(isa, &c, &z);
            assert_eq!(got.to_bits(), want.to_bits(), "{isa:?} n {n}");
        }
    }
    assert!(differs, "the data should tell the two orders apart");
}
