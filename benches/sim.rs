//! Criterion benchmarks for the `sim` stage: a 1200 s run at dt = 0.01 s (120,000 steps) with
//! 200 wave components on the fluid-memory and the constant-coefficient plant of the analytic
//! hull, uncontrolled, NullObserver.
//!
//! `cargo bench --bench sim`; ns/step = reported time / 120,000 (criterion also prints the
//! throughput in steps/s). Two variants per plant: `record_every = 0` (logging off: the loop
//! steps and checks divergence only) and `record_every = 1` (a full `Sample` with every output
//! evaluated each step, handed to the NullObserver).

mod common;

use criterion::{criterion_group, criterion_main, BatchSize, Criterion, Throughput};
use ridecontrol::model::synthetic::SyntheticHull;
use ridecontrol::model::{
    constant_coefficient, fluid_memory, FitOptions, FrozenFrequency, MeasurePoint, Plant,
};
use ridecontrol::rng::Rng;
use ridecontrol::sim::{NullObserver, SimConfig, Simulation, WaveComponent};
use std::f64::consts::PI;

const STEPS: u64 = 120_000;
const COMPONENTS: usize = 200;

fn grid(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| (lo.ln() + (hi / lo).ln() * i as f64 / (n - 1) as f64).exp())
        .collect()
}

fn setup() -> (Plant, Plant, Vec<WaveComponent>) {
    let hull = SyntheticHull::default();
    let u = 10.0;
    let db = hull.database(u, PI, &grid(0.35, 1.45, 30), &grid(0.1, 15.0, 120));
    let pts = [
        MeasurePoint::new("bow", 18.0),
        MeasurePoint::new("cg", 0.0),
        MeasurePoint::new("stern", -17.0),
    ];
    let (fm, rep) = fluid_memory(&db, &FitOptions::default(), &pts).expect("fit");
    eprintln!("fluid-memory plant: {} states", rep.n_states);
    let cc = constant_coefficient(&db, &FrozenFrequency::Given(1.5), &pts).expect("plant");
    let g = hull.g_m_s2;
    let mut rng = Rng::new(1);
    let waves = (0..COMPONENTS)
        .map(|i| {
            let w = 0.3 + 1.2 * (i as f64 + rng.uniform()) / COMPONENTS as f64;
            let we = w + w * w * u / g;
            let (f3, f5) = hull.excitation(w, PI);
            let a = 0.02;
            WaveComponent {
                omega_e_rad_s: we,
                f3_n: f3 * a,
                f5_nm: f5 * a,
                phase_rad: rng.uniform_in(0.0, 2.0 * PI),
            }
        })
        .collect();
    (fm, cc, waves)
}

fn bench(c: &mut Criterion) {
    let (fm, cc, waves) = setup();
    let mut group = c.benchmark_group("sim_1200s_200_components");
    group.sample_size(10);
    group.throughput(Throughput::Elements(STEPS));
    for (name, plant) in [("fluid_memory", &fm), ("constant_coefficient", &cc)] {
        for record_every in [0u64, 1] {
            let cfg = SimConfig {
                dt_s: 0.01,
                duration_s: STEPS as f64 * 0.01,
                ramp_s: 20.0,
                record_every,
                ..SimConfig::default()
            };
            let id = format!("{name}/record_every_{record_every}");
            group.bench_function(id, |b| {
                b.iter_batched(
                    || Simulation::new(plant.clone(), &waves, cfg.clone()).expect("sim"),
                    |mut sim| sim.run(&mut NullObserver).expect("run"),
                    BatchSize::LargeInput,
                )
            });
        }
    }
    group.finish();
}

/// The full closed loop: the same plants and sea with two T-foils and two trim
/// tabs (their linear terms in the plant), a PID at 50 Hz on pitch rate and heave velocity,
/// servos with lag and limits; `null` = record_every 0 (no samples), `metrics` = every step
/// into a `MetricsAccumulator` (logging off, as `ridecontrol run --no-log`). Tracked stepper
/// channels per step: `null` 3 (pitch, heave velocity, pitch rate for the foils' induced
/// angle; the controller reads the last two at its sample instants), `metrics` 6 (plus
/// heave and the two accelerations, `SampleDetail::Metrics`).
fn bench_closed_loop(c: &mut Criterion) {
    use ridecontrol::actuators::{ActuatorSet, ActuatorsConfig};
    use ridecontrol::control::ControllerConfig;
    use ridecontrol::metrics::{MetricsAccumulator, MetricsConfig};
    use ridecontrol::sim::{plant_with_lift_terms, ClosedLoop};
    let (fm, cc, waves) = setup();
    let act: ActuatorsConfig = serde_json::from_str(
        r#"{"tfoil": {"lt_m": 12.0, "area_m2": 2.0, "aspect_ratio": 3.0},
            "trimtab": {"x_m": -17.0, "area_m2": 2.0, "aspect_ratio": 4.0}}"#,
    )
    .expect("actuators");
    let acts = ActuatorSet::from_config(&act).expect("actuators");
    let ctrl: ControllerConfig = serde_json::from_str(
        r#"{"type": "pid", "sample_rate_hz": 50, "loops": [
          {"actuators": ["tfoil_port", "tfoil_stbd"], "signal": "pitch_rate", "kp": -0.5},
          {"name": "tfoil_heave", "actuators": ["tfoil_port", "tfoil_stbd"], "signal": "heave_velocity", "kp": 0.2, "ki": 0.05},
          {"actuators": ["trimtab_port", "trimtab_stbd"], "signal": "pitch_rate", "kp": 0.5, "kd": 0.02}]}"#,
    )
    .expect("controller");
    let (rho, u) = (1025.0, 10.0);
    let terms = acts.linear_terms(rho, u);
    let mut group = c.benchmark_group("closed_loop_1200s_200_components");
    group.sample_size(10);
    group.throughput(Throughput::Elements(STEPS));
    for (name, plant) in [("fluid_memory", &fm), ("constant_coefficient", &cc)] {
        let plant = plant_with_lift_terms(plant, &terms).expect("foil terms");
        for (obs, record_every) in [("null", 0u64), ("metrics", 1)] {
            let cfg = SimConfig {
                dt_s: 0.01,
                duration_s: STEPS as f64 * 0.01,
                ramp_s: 20.0,
                record_every,
                ..SimConfig::default()
            };
            let id = format!("{name}/{obs}");
            group.bench_function(id, |b| {
                b.iter_batched(
                    || {
                        let mut hook = ClosedLoop::new(
                            acts.clone(),
                            ctrl.build(&acts.infos()).expect("controller"),
                            rho,
                            u,
                            0.01,
                            20.0,
                            None,
                            None,
                        )
                        .expect("hook");
                        hook.set_measure_accelerations(false);
                        let sim = Simulation::new(plant.clone(), &waves, cfg.clone()).expect("sim");
                        let m = MetricsAccumulator::new(MetricsConfig::new(0.01, acts.infos()));
                        (hook, sim, m)
                    },
                    |(mut hook, mut sim, mut m)| sim.run_with(&mut hook, &mut m).expect("run"),
                    BatchSize::LargeInput,
                )
            });
        }
    }
    group.finish();
}

/// Exactly the main closed-loop run, as `ridecontrol run --no-log` runs it: the paper's
/// irregular scenario (`scenarios/wpc_sea_state5_rcs.json`, the run sections of `paper_case_irregular.json`: model-scale WPC at 3.7 m/s, P-M
/// sea state 5, 200 components, two T-foils and two trim tabs, the PID of the file, servo lag,
/// rate and angle limits) for 1200 s at dt = 0.01 s (120,000 steps), the metrics accumulator
/// as the only observer (logging off). The strip-theory database of the scenario is built once
/// at set-up (about 3 s, not timed), and so are the plant, waves and controller (the fit is
/// not timed); each iteration
/// builds the `Simulation` (stepper: matrix exponential, wave-bank solves) and runs it. Both
/// plant choices; `<plant>/loop_only` builds the `Simulation` outside the timed part (the
/// 120,000 steps alone); `<plant>/no_observer` runs it with nothing observed (no samples,
/// no metrics: the simulation alone).
fn bench_main_run(c: &mut Criterion) {
    use ridecontrol::metrics::{MetricsAccumulator, MetricsConfig};
    use ridecontrol::scenario::run::{prepare_run, PlantChoice, RunSettings};
    let (file, scenario) = common::bundled_scenario("wpc_sea_state5_rcs.json", |_| {});
    let db = ridecontrol::hydro::database(&scenario.hydro_input()).expect("database");
    let mut group = c.benchmark_group("wpc_rcs_1200s");
    group.sample_size(10);
    group.throughput(Throughput::Elements(STEPS));
    for plant in [PlantChoice::FluidMemory, PlantChoice::ConstantCoefficient] {
        let mut run = RunSettings::new(&file, &scenario).expect("run settings");
        run.duration_s = STEPS as f64 * run.dt_s;
        run.plant = plant;
        let prepared = match prepare_run(&db, &run, None, false) {
            Ok(p) => p,
            Err(e) => {
                // A plant that cannot be built (a refused fit) is skipped; the
                // synthetic-hull group above times that plant.
                eprintln!("{plant:?}: skipped, the plant cannot be built: {e}");
                continue;
            }
        };
        eprintln!(
            "{plant:?}: {} states, {} wave components",
            prepared.plant.n_states(),
            prepared.waves.len()
        );
        let id = format!("{plant:?}");
        let hook = || common::closed_loop(&db, &run, &prepared.field, &run.controller);
        group.bench_function(id.clone(), |b| {
            b.iter_batched(
                hook,
                |mut hook| {
                    let mut sim = Simulation::new(
                        prepared.plant.clone(),
                        &prepared.waves,
                        prepared.sim.clone(),
                    )
                    .expect("sim");
                    let mut mcfg = MetricsConfig::new(run.dt_s, run.actuators.infos());
                    mcfg.start_time_s = run.ramp_s;
                    let mut m = MetricsAccumulator::new(mcfg);
                    sim.run_with(&mut hook, &mut m).expect("run");
                    m.summary()
                },
                BatchSize::LargeInput,
            )
        });
        // The loop alone: the same run with the `Simulation` (stepper set-up) built outside
        // the timed part, so the figure is the 120,000 steps only. With
        // `RIDECONTROL_BENCH_CPU_TIME=1` the time is the thread's on-CPU time (Linux
        // `/proc/thread-self/sched`) instead of wall time: steadier on a shared machine.
        group.bench_function(format!("{id}/loop_only"), |b| {
            b.iter_custom(|iters| {
                let mut total = std::time::Duration::ZERO;
                for _ in 0..iters {
                    let mut sim = Simulation::new(
                        prepared.plant.clone(),
                        &prepared.waves,
                        prepared.sim.clone(),
                    )
                    .expect("sim");
                    let mut hook = hook();
                    let mut mcfg = MetricsConfig::new(run.dt_s, run.actuators.infos());
                    mcfg.start_time_s = run.ramp_s;
                    let mut m = MetricsAccumulator::new(mcfg);
                    let t0 = common::BenchClock::now();
                    sim.run_with(&mut hook, &mut m).expect("run");
                    total += t0.elapsed();
                    std::hint::black_box(m.summary());
                }
                total
            })
        });
        // The same loop with nothing observed (record_every 0: no samples, no metrics), as
        // the `closed_loop` group's `null`: the simulation alone, logging off.
        let mut quiet = prepared.sim.clone();
        quiet.record_every = 0;
        group.bench_function(format!("{id}/no_observer"), |b| {
            b.iter_batched(
                hook,
                |mut hook| {
                    let mut sim =
                        Simulation::new(prepared.plant.clone(), &prepared.waves, quiet.clone())
                            .expect("sim");
                    sim.run_with(&mut hook, &mut NullObserver).expect("run")
                },
                BatchSize::LargeInput,
            )
        });
    }
    group.finish();
}

criterion_group!(benches, bench, bench_closed_loop, bench_main_run);
criterion_main!(benches);
