//! Criterion benchmarks of the per-step observer path (samples and metrics) on the main
//! closed-loop run: `scenarios/wpc_sea_state5_rcs.json` with the fluid-memory plant, 1200 s at
//! dt = 0.01 s (120,000 steps), 200 wave components, two T-foils, two trim tabs, the PID of
//! the file. The `Simulation` and the hook are built outside the timed part (as
//! `wpc_rcs_1200s/FluidMemory/loop_only` in `benches/sim.rs`), so each figure
//! is the 120,000 steps alone. The variants split what the observer path costs:
//!
//! - `no_observer`: `record_every` 0 (no samples, no metrics: the simulation alone);
//! - `step_only`: a sample every step to an observer that reads only the step index
//!   ([`SampleDetail::Step`]: no outputs beyond the hook's);
//! - `motion_null`: an observer that asks for what the metrics read
//!   ([`SampleDetail::Metrics`]: four more tracked outputs, the motion and actuator parts of
//!   the sample) and does nothing with it;
//! - `metrics`: the [`MetricsAccumulator`] (as `loop_only`);
//! - `cli_no_log`: the observer `ridecontrol run --no-log` builds: the metrics teed with a
//!   `dyn` null observer and a step counter (the progress bar).
//!
//! - `accumulator_only`: the accumulator alone on 120,000 recorded samples (no simulation).
//!
//! `cargo bench --bench met`. `MET_PROFILE=<variant>:<runs>` runs one variant that many
//! times outside criterion and prints the minimum and median time of a run (for `perf
//! record`, and for min-of-N comparisons on a shared machine). With
//! `RIDECONTROL_BENCH_CPU_TIME=1` the time is the thread's on-CPU time
//! (`/proc/thread-self/sched`) instead of wall time; beware: that counter advances in
//! scheduler ticks (4 ms here: the times it gives cluster at multiples of 4 ms), too coarse
//! for differences of a few milliseconds in a 35 ms run; compare wall times instead.

mod common;

use criterion::{criterion_group, Criterion, Throughput};
use ridecontrol::metrics::{MetricsAccumulator, MetricsConfig};
use ridecontrol::scenario::run::{prepare_run, PlantChoice, RunSettings};
use ridecontrol::sim::{
    ClosedLoop, NullObserver, Observer, ObserverError, Sample, SampleDetail, Simulation, Tee,
};
use std::hint::black_box;

const STEPS: u64 = 120_000;

/// Reads the step index only.
struct StepOnly(u64);

impl Observer for StepOnly {
    fn record(&mut self, s: &Sample) -> Result<(), ObserverError> {
        self.0 = self.0.wrapping_add(s.step);
        Ok(())
    }
    fn detail(&self) -> SampleDetail {
        SampleDetail::Step
    }
}

/// Asks for the metrics' part of the sample and only touches one field of it.
struct MotionNull(f64);

impl Observer for MotionNull {
    fn record(&mut self, s: &Sample) -> Result<(), ObserverError> {
        self.0 = black_box(s.accel_stern_mps2);
        Ok(())
    }
    fn detail(&self) -> SampleDetail {
        SampleDetail::Metrics
    }
}

/// Counts samples (as the CLI's progress bar does between its updates).
struct Counter(u64);

impl Observer for Counter {
    fn record(&mut self, s: &Sample) -> Result<(), ObserverError> {
        self.0 += 1;
        if self.0.is_multiple_of(2048) {
            black_box(s.step);
        }
        Ok(())
    }
    fn detail(&self) -> SampleDetail {
        SampleDetail::Step
    }
}

fn bench_observers(c: &mut Criterion) {
    let (file, scenario) = common::bundled_scenario("wpc_sea_state5_rcs.json", |_| {});
    let db = ridecontrol::hydro::database(&scenario.hydro_input()).expect("database");
    let mut run = RunSettings::new(&file, &scenario).expect("run settings");
    run.duration_s = STEPS as f64 * run.dt_s;
    run.plant = PlantChoice::FluidMemory;
    let prepared = prepare_run(&db, &run, None, false).expect("prepared run");
    let hook = || common::closed_loop(&db, &run, &prepared.field, &run.controller);
    let metrics = || {
        let mut mcfg = MetricsConfig::new(run.dt_s, run.actuators.infos());
        mcfg.start_time_s = run.ramp_s;
        MetricsAccumulator::new(mcfg)
    };
    let mut group = c.benchmark_group("met_observer_path_1200s");
    group.sample_size(10);
    group.throughput(Throughput::Elements(STEPS));
    // Time `body` over the steps alone: the simulation and the hook are built untimed.
    let mut time =
        |name: &str, record_every: u64, body: &dyn Fn(&mut Simulation, &mut ClosedLoop)| {
            let mut cfg = prepared.sim.clone();
            cfg.record_every = record_every;
            if let Some((only, runs)) = PROFILE.with(|p| p.borrow().clone()) {
                if only == name {
                    let mut times = Vec::new();
                    for _ in 0..runs {
                        let mut sim =
                            Simulation::new(prepared.plant.clone(), &prepared.waves, cfg.clone())
                                .expect("sim");
                        let mut h = hook();
                        let t0 = common::BenchClock::now();
                        body(&mut sim, &mut h);
                        times.push(t0.elapsed().as_secs_f64() * 1e3);
                    }
                    times.sort_by(f64::total_cmp);
                    eprintln!(
                        "{name}: {runs} runs, min {:.3} ms, median {:.3} ms",
                        times[0],
                        times[times.len() / 2]
                    );
                }
                return;
            }
            group.bench_function(name, |b| {
                b.iter_custom(|iters| {
                    let mut total = std::time::Duration::ZERO;
                    for _ in 0..iters {
                        let mut sim =
                            Simulation::new(prepared.plant.clone(), &prepared.waves, cfg.clone())
                                .expect("sim");
                        let mut h = hook();
                        let t0 = common::BenchClock::now();
                        body(&mut sim, &mut h);
                        total += t0.elapsed();
                    }
                    total
                })
            });
        };
    time("no_observer", 0, &|sim, h| {
        black_box(sim.run_with(h, &mut NullObserver).expect("run"));
    });
    time("step_only", 1, &|sim, h| {
        let mut o = StepOnly(0);
        sim.run_with(h, &mut o).expect("run");
        black_box(o.0);
    });
    time("motion_null", 1, &|sim, h| {
        let mut o = MotionNull(0.0);
        sim.run_with(h, &mut o).expect("run");
        black_box(o.0);
    });
    time("metrics", 1, &|sim, h| {
        let mut m = metrics();
        sim.run_with(h, &mut m).expect("run");
        black_box(m.summary());
    });
    time("cli_no_log", 1, &|sim, h| {
        let mut m = metrics();
        let mut null = NullObserver;
        let mut counter = Counter(0);
        {
            let second: &mut dyn Observer = &mut null;
            let mut inner = Tee {
                first: second,
                second: &mut counter,
            };
            let mut tee = Tee {
                first: &mut m,
                second: &mut inner,
            };
            sim.run_with(h, &mut tee).expect("run");
        }
        black_box(m.summary());
    });
    // The accumulator alone on recorded signals (no simulation): 120,000 samples of a
    // random vertical acceleration at three points, heave, pitch and four actuators.
    let mut rng = ridecontrol::rng::Rng::new(7);
    let signal: Vec<[f64; 6]> = (0..STEPS)
        .map(|_| std::array::from_fn(|_| rng.normal()))
        .collect();
    let template = Sample {
        actuators: run
            .actuators
            .infos()
            .iter()
            .map(|a| ridecontrol::sim::ActuatorSample {
                name: a.name.clone(),
                ..Default::default()
            })
            .collect(),
        ..Sample::default()
    };
    let accumulate = |m: &mut MetricsAccumulator| {
        let mut s = template.clone();
        for (k, v) in signal.iter().enumerate() {
            s.step = k as u64;
            s.t_s = k as f64 * run.dt_s;
            s.heave_m = v[0];
            s.pitch_rad = v[1];
            s.accel_bow_mps2 = v[2];
            s.accel_cg_mps2 = v[3];
            s.accel_stern_mps2 = v[4];
            for (i, a) in s.actuators.iter_mut().enumerate() {
                a.command_rad = 0.1 * v[5] + 0.01 * i as f64;
                a.actual_rad = 0.09 * v[5];
                a.at_angle_limit = v[5] > 2.0;
                a.at_rate_limit = v[5] < -2.0;
            }
            m.record(black_box(&s)).expect("record");
        }
        m.finish(None).expect("finish");
    };
    if let Some((only, runs)) = PROFILE.with(|p| p.borrow().clone()) {
        if only == "accumulator_only" {
            for _ in 0..runs {
                let mut m = metrics();
                accumulate(&mut m);
                black_box(m.summary());
            }
        }
    } else {
        group.bench_function("accumulator_only", |b| {
            b.iter_custom(|iters| {
                let mut total = std::time::Duration::ZERO;
                for _ in 0..iters {
                    let mut m = metrics();
                    let t0 = common::BenchClock::now();
                    accumulate(&mut m);
                    total += t0.elapsed();
                    black_box(m.summary());
                }
                total
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench_observers);

/// `MET_PROFILE=<variant>:<runs>` runs one variant that many times without criterion (for
/// `perf record`: a known number of runs); otherwise the criterion benchmarks.
fn main() {
    if let Some(spec) = std::env::var_os("MET_PROFILE") {
        let spec = spec.to_string_lossy().into_owned();
        let (name, runs) = spec.split_once(':').unwrap_or((&spec, "10"));
        let runs: u32 = runs.parse().expect("MET_PROFILE=<variant>:<runs>");
        PROFILE.with(|p| *p.borrow_mut() = Some((name.to_string(), runs)));
        let mut c = Criterion::default();
        bench_observers(&mut c);
        return;
    }
    benches();
    Criterion::default().configure_from_args().final_summary();
}

thread_local! {
    /// The variant and run count of a `MET_PROFILE` run.
    static PROFILE: std::cell::RefCell<Option<(String, u32)>> = const { std::cell::RefCell::new(None) };
}
